// The loader against the test FMUs built from C sources (tests/fmi/fmus, contract in SPEC.md), in Model Exchange
// and Co-Simulation, checked against closed forms; and each bad FMU's error (its class and file named).
// A test whose FMU was not built is skipped.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dobcsim/fmi/fmu.hpp"

#ifndef DOBCSIM_TEST_FMU_DIR
#error "DOBCSIM_TEST_FMU_DIR: the folder of the test FMUs"
#endif

namespace {

namespace fs = std::filesystem;
using namespace dobcsim::fmi;

fs::path fmu_path(const std::string& name) { return fs::path(DOBCSIM_TEST_FMU_DIR) / (name + ".fmu"); }

#define REQUIRE_FMU(name)                                                                  \
  do {                                                                                     \
    if (!fs::exists(fmu_path(name))) GTEST_SKIP() << fmu_path(name) << " was not built";   \
  } while (0)

struct Log {
  std::vector<std::string> messages;
  int warnings = 0;
  LogSink sink() {
    return [this](Status s, std::string_view category, std::string_view message) {
      messages.push_back(std::string(to_string(s)) + " [" + std::string(category) + "] " + std::string(message));
      if (s == Status::Warning) ++warnings;
    };
  }
};

void set(Instance& inst, const std::string& name, std::vector<double> values) {
  inst.set_float64(inst.bind(name), values);
}
double get1(Instance& inst, const std::string& name) { return inst.get_float64(inst.bind(name)).at(0); }

// Initialization to Continuous-Time Mode (ME) or Step Mode (CS) at t = 0.
void start(Instance& inst) {
  inst.enter_initialization(0.0);
  inst.exit_initialization();
  if (inst.kind() == Kind::ModelExchange) {
    const EventUpdate e = inst.handle_event();
    EXPECT_FALSE(e.terminate);
    inst.enter_continuous_time_mode();
  }
}

// Classical RK4 through the FMU's derivatives (ME), from the instance's current states, to t_end.
std::vector<double> integrate(Instance& inst, double t0, double t_end, double h) {
  const std::size_t n = inst.number_of_continuous_states();
  std::vector<double> x(n), k1(n), k2(n), k3(n), k4(n), tmp(n);
  inst.get_continuous_states(x);
  auto f = [&](double t, const std::vector<double>& state, std::vector<double>& dx) {
    inst.set_time(t);
    inst.set_continuous_states(state);
    inst.get_derivatives(dx);
  };
  const int steps = static_cast<int>(std::lround((t_end - t0) / h));
  for (int i = 0; i < steps; ++i) {
    const double t = t0 + i * h;
    f(t, x, k1);
    for (std::size_t j = 0; j < n; ++j) tmp[j] = x[j] + 0.5 * h * k1[j];
    f(t + 0.5 * h, tmp, k2);
    for (std::size_t j = 0; j < n; ++j) tmp[j] = x[j] + 0.5 * h * k2[j];
    f(t + 0.5 * h, tmp, k3);
    for (std::size_t j = 0; j < n; ++j) tmp[j] = x[j] + h * k3[j];
    f(t + h, tmp, k4);
    for (std::size_t j = 0; j < n; ++j) x[j] += h / 6.0 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    inst.set_time(t + h);
    inst.set_continuous_states(x);
    (void)inst.completed_integrator_step();
  }
  return x;
}

// --- StateSpace (FMI 3.0, structural parameters) ---------------------------------------------------------------

// x' = -x + u, y = x: x(t) = u + (x0 - u) e^-t.
void set_first_order(Instance& inst, double x0, double u) {
  set(inst, "A", {-1.0});
  set(inst, "B", {1.0});
  set(inst, "C", {1.0});
  set(inst, "D", {0.0});
  set(inst, "x0", {x0});
  set(inst, "u", {u});
}

TEST(StateSpace, ModelExchange1x1ExactExponential) {
  REQUIRE_FMU("StateSpace");
  Fmu fmu = Fmu::open(fmu_path("StateSpace"));
  EXPECT_EQ(fmu.kind(), Kind::ModelExchange);  // the default where offered
  EXPECT_EQ(fmu.description().version, FmiVersion::Fmi3);
  Log log;
  InstanceOptions options;
  options.log = log.sink();
  Instance inst = fmu.instantiate(options);
  const Binding a = inst.bind("A");
  EXPECT_EQ(a.shape(), (std::vector<std::uint64_t>{1, 1}));
  EXPECT_EQ(a.causality(), Causality::Parameter);
  set_first_order(inst, 2.0, 0.5);
  start(inst);
  ASSERT_EQ(inst.number_of_continuous_states(), 1u);
  std::array<double, 1> x{}, dx{};
  inst.get_continuous_states(x);
  EXPECT_DOUBLE_EQ(x[0], 2.0);
  inst.get_derivatives(dx);
  EXPECT_DOUBLE_EQ(dx[0], -2.0 + 0.5);
  const std::vector<double> x1 = integrate(inst, 0.0, 1.0, 1e-3);
  EXPECT_NEAR(x1[0], 0.5 + 1.5 * std::exp(-1.0), 1e-12);
  EXPECT_NEAR(get1(inst, "y"), x1[0], 1e-15);
  EXPECT_DOUBLE_EQ(inst.time().value(), 1.0);
}

TEST(StateSpace, CoSimulation1x1ExactExponential) {
  REQUIRE_FMU("StateSpace");
  Fmu fmu = Fmu::open(fmu_path("StateSpace"), Kind::CoSimulation);
  Instance inst = fmu.instantiate();
  set_first_order(inst, 2.0, 0.5);
  start(inst);
  EXPECT_EQ(inst.state(), InstanceState::Step);
  const Binding y = inst.bind("y");
  for (int i = 0; i < 10; ++i) {
    const DoStepResult r = inst.do_step(0.1 * i, 0.1);
    EXPECT_FALSE(r.terminate);
    EXPECT_NEAR(r.last_successful_time, 0.1 * (i + 1), 1e-15);
    EXPECT_NEAR(inst.get_float64(y)[0], 0.5 + 1.5 * std::exp(-0.1 * (i + 1)), 1e-10);
  }
}

// n = 4, m = 1, r = 1: A upper triangular (row-major: A[0][1] = 0.5), B = 0, C = [1 1 1 1], x0 = [1 2 3 4].
// x2 = 2e^-2t, x1 = 2e^-t - e^-2t, x3 = 3e^-3t, x4 = 4e^-4t.
double y4(double t) {
  return 2 * std::exp(-t) - std::exp(-2 * t) + 2 * std::exp(-2 * t) + 3 * std::exp(-3 * t) + 4 * std::exp(-4 * t);
}
void configure4(Instance& inst) {
  const Binding stale = inst.bind("A");
  inst.enter_configuration_mode();
  EXPECT_EQ(inst.state(), InstanceState::Configuration);
  inst.set_uint64(inst.bind("n"), std::array<std::uint64_t, 1>{4});
  inst.set_uint64(inst.bind("m"), std::array<std::uint64_t, 1>{1});
  inst.set_uint64(inst.bind("r"), std::array<std::uint64_t, 1>{1});
  EXPECT_THROW(set(inst, "u", {0.0}), UsageError);  // only structural parameters in Configuration Mode
  inst.exit_configuration_mode();
  EXPECT_THROW(inst.set_float64(stale, std::vector<double>(1, 0.0)), UsageError);  // bound for n = 1
  const Binding a = inst.bind("A");
  EXPECT_EQ(a.shape(), (std::vector<std::uint64_t>{4, 4}));
  EXPECT_EQ(a.size(), 16u);
  EXPECT_EQ(a.value_references().size(), 1u);  // one array variable, one call of 16 values
  EXPECT_EQ(inst.bind("B").shape(), (std::vector<std::uint64_t>{4, 1}));
  EXPECT_EQ(inst.bind("C").shape(), (std::vector<std::uint64_t>{1, 4}));
  EXPECT_EQ(inst.bind("x0").shape(), (std::vector<std::uint64_t>{4}));
  inst.set_float64(a, std::vector<double>{-1, 0.5, 0, 0,  //
                                          0, -2, 0, 0,    //
                                          0, 0, -3, 0,    //
                                          0, 0, 0, -4});
  set(inst, "B", {0, 0, 0, 0});
  set(inst, "C", {1, 1, 1, 1});
  set(inst, "D", {0});
  set(inst, "x0", {1, 2, 3, 4});
  set(inst, "u", {0});
  EXPECT_THROW(inst.set_uint64(inst.bind("n"), std::array<std::uint64_t, 1>{2}), UsageError);  // not configuring
}

// A binding is checked against the instance that uses it: one made by another instance of the same FMU, or one
// made before the structural parameters changed, is refused by name.
TEST(StateSpace, ABindingOfAnotherInstanceOrAStaleOneIsRefusedByName) {
  REQUIRE_FMU("StateSpace");
  Fmu fmu = Fmu::open(fmu_path("StateSpace"), Kind::ModelExchange);
  Instance first = fmu.instantiate();
  Instance second = fmu.instantiate();
  const Binding a = first.bind("A");
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    ADD_FAILURE() << "no UsageError";
    return std::string();
  };
  auto msg = message([&] { second.set_float64(a, std::vector<double>{-1}); });
  EXPECT_NE(msg.find("(A): the binding was made by another instance"), std::string::npos) << msg;
  first.set_float64(a, std::vector<double>{-1});  // its own instance takes it
  first.enter_configuration_mode();
  first.set_uint64(first.bind("n"), std::array<std::uint64_t, 1>{2});
  first.exit_configuration_mode();
  msg = message([&] { first.set_float64(a, std::vector<double>(4, 0.0)); });
  EXPECT_NE(msg.find("(A): the binding is stale: structural parameters changed since bind(); bind it again"),
            std::string::npos)
      << msg;
}

TEST(StateSpace, StructuralParametersModelExchange) {
  REQUIRE_FMU("StateSpace");
  Fmu fmu = Fmu::open(fmu_path("StateSpace"), Kind::ModelExchange);
  Instance inst = fmu.instantiate();
  configure4(inst);
  EXPECT_EQ(inst.number_of_continuous_states(), 4u);
  start(inst);
  EXPECT_EQ(inst.number_of_continuous_states(), 4u);
  std::array<double, 4> dx{};
  inst.get_derivatives(dx);
  EXPECT_DOUBLE_EQ(dx[0], -1 + 0.5 * 2);  // row-major: A[0][1] multiplies x[1]
  EXPECT_DOUBLE_EQ(dx[1], -4);
  EXPECT_DOUBLE_EQ(dx[2], -9);
  EXPECT_DOUBLE_EQ(dx[3], -16);
  EXPECT_THROW(inst.get_derivatives(std::span<double>(dx.data(), 3)), UsageError);
  (void)integrate(inst, 0.0, 0.5, 1e-3);
  EXPECT_NEAR(get1(inst, "y"), y4(0.5), 1e-10);
}

TEST(StateSpace, StructuralParametersCoSimulation) {
  REQUIRE_FMU("StateSpace");
  Fmu fmu = Fmu::open(fmu_path("StateSpace"), Kind::CoSimulation);
  Instance inst = fmu.instantiate();
  configure4(inst);
  start(inst);
  const Binding y = inst.bind("y");
  EXPECT_EQ(y.size(), 1u);
  const Binding x = inst.bind("x");
  for (int i = 0; i < 10; ++i) (void)inst.do_step(0.05 * i, 0.05);
  EXPECT_NEAR(inst.get_float64(y)[0], y4(0.5), 1e-10);
  const std::vector<double> xs = inst.get_float64(x);
  ASSERT_EQ(xs.size(), 4u);
  EXPECT_NEAR(xs[1], 2 * std::exp(-1.0), 1e-10);
}

TEST(StateSpace, NamesSizesAndStateRules) {
  REQUIRE_FMU("StateSpace");
  Fmu fmu = Fmu::open(fmu_path("StateSpace"));
  Instance inst = fmu.instantiate();
  try {
    (void)inst.bind("U");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("StateSpace.fmu: no variable \"U\" (did you mean \"u\""), std::string::npos)
        << e.what();
  }
  try {
    (void)inst.bind("nothing_like_it_at_all");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("inputs: u; outputs: y; parameters: "), std::string::npos) << e.what();
  }
  try {
    set(inst, "u", {1.0, 2.0});
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("2 values given, the variable has 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(set(inst, "y", {1.0}), UsageError);     // a calculated output
  EXPECT_THROW(set(inst, "time", {1.0}), UsageError);  // the independent variable
  EXPECT_THROW(inst.set_int64(inst.bind("A"), std::array<std::int64_t, 1>{1}), UsageError);  // Float64
  EXPECT_THROW(inst.do_step(0, 0.1), UsageError);      // ME instance
  EXPECT_THROW(inst.exit_initialization(), UsageError);
  // Instances keep the unpacked FMU alive; the folder goes with the last of them.
  const fs::path dir = fmu.unpacked_dir();
  EXPECT_TRUE(fs::is_directory(dir));
  { Fmu gone = std::move(fmu); }
  EXPECT_TRUE(fs::is_directory(dir));
  start(inst);
  { Instance gone = std::move(inst); }
  EXPECT_FALSE(fs::exists(dir));
}

// --- StateSpace2 (FMI 2.0, arrays assembled from A[i,j]) -------------------------------------------------------

void set_fmi2_arrays(Instance& inst) {
  const Binding a = inst.bind("A");
  EXPECT_EQ(a.shape(), (std::vector<std::uint64_t>{4, 4}));
  EXPECT_EQ(a.value_references().size(), 16u);
  EXPECT_EQ(inst.bind("B").shape(), (std::vector<std::uint64_t>{4, 1}));
  EXPECT_EQ(inst.bind("x0").shape(), (std::vector<std::uint64_t>{4}));
  EXPECT_EQ(inst.bind("u").shape(), (std::vector<std::uint64_t>{1}));
  EXPECT_EQ(inst.bind("der(x)").shape(), (std::vector<std::uint64_t>{4}));  // der(x[1]) ... der(x[4])
  inst.set_float64(a, std::vector<double>{-1, 0.5, 0, 0, 0, -2, 0, 0, 0, 0, -3, 0, 0, 0, 0, -4});
  set(inst, "B", {0, 0, 0, 0});
  std::vector<double> identity(16, 0.0);
  for (int i = 0; i < 4; ++i) identity[static_cast<std::size_t>(5 * i)] = 1.0;
  set(inst, "C", identity);
  set(inst, "D", {0, 0, 0, 0});
  set(inst, "x0", {1, 2, 3, 4});
  set(inst, "u", {0});
}

TEST(StateSpace2, ModelExchangeArraysFromScalars) {
  REQUIRE_FMU("StateSpace2");
  Fmu fmu = Fmu::open(fmu_path("StateSpace2"));
  EXPECT_EQ(fmu.description().version, FmiVersion::Fmi2);
  Instance inst = fmu.instantiate();
  set_fmi2_arrays(inst);
  start(inst);
  ASSERT_EQ(inst.number_of_continuous_states(), 4u);
  std::array<double, 4> dx{};
  inst.get_derivatives(dx);
  EXPECT_DOUBLE_EQ(dx[0], 0.0);
  EXPECT_DOUBLE_EQ(dx[1], -4.0);
  EXPECT_EQ(inst.get_float64(inst.bind("der(x)")), (std::vector<double>{0, -4, -9, -16}));
  (void)integrate(inst, 0.0, 0.5, 1e-3);
  const std::vector<double> y = inst.get_float64(inst.bind("y"));
  EXPECT_NEAR(y[0], 2 * std::exp(-0.5) - std::exp(-1.0), 1e-10);
  EXPECT_NEAR(y[3], 4 * std::exp(-2.0), 1e-10);
}

TEST(StateSpace2, CoSimulation) {
  REQUIRE_FMU("StateSpace2");
  Fmu fmu = Fmu::open(fmu_path("StateSpace2"), Kind::CoSimulation);
  Instance inst = fmu.instantiate();
  set_fmi2_arrays(inst);
  start(inst);
  for (int i = 0; i < 5; ++i) (void)inst.do_step(0.1 * i, 0.1);
  const std::vector<double> y = inst.get_float64(inst.bind("y"));
  EXPECT_NEAR(y[0], 2 * std::exp(-0.5) - std::exp(-1.0), 1e-10);
  EXPECT_NEAR(y[1], 2 * std::exp(-1.0), 1e-10);
  EXPECT_NEAR(y[2], 3 * std::exp(-1.5), 1e-10);
}

// --- VanDerPol (3.0) / VanDerPol2 (2.0) ----------------------------------------------------------------------

void van_der_pol_derivative(const std::string& name) {
  Fmu fmu = Fmu::open(fmu_path(name), Kind::ModelExchange);
  const auto states = fmu.description().states();
  ASSERT_EQ(states.size(), 2u);
  EXPECT_EQ(states[0]->name, "x0");
  EXPECT_EQ(states[1]->name, "x1");
  Instance inst = fmu.instantiate();
  set(inst, "mu", {2.0});
  set(inst, "u", {0.3});
  start(inst);
  std::array<double, 2> x{}, dx{};
  inst.get_continuous_states(x);
  EXPECT_DOUBLE_EQ(x[0], 2.0);  // start values
  EXPECT_DOUBLE_EQ(x[1], 0.0);
  inst.set_continuous_states(std::array{1.5, -0.5});
  inst.get_derivatives(dx);
  EXPECT_DOUBLE_EQ(dx[0], -0.5);
  EXPECT_NEAR(dx[1], 2.0 * (1 - 1.5 * 1.5) * -0.5 - 1.5 + 0.3, 1e-14);
}

TEST(VanDerPol, DerivativeAtAKnownPoint) {
  REQUIRE_FMU("VanDerPol");
  van_der_pol_derivative("VanDerPol");
}
TEST(VanDerPol2, DerivativeAtAKnownPoint) {
  REQUIRE_FMU("VanDerPol2");
  van_der_pol_derivative("VanDerPol2");
}

void van_der_pol_cosimulation(const std::string& name) {
  Fmu fmu = Fmu::open(fmu_path(name), Kind::CoSimulation);
  Instance inst = fmu.instantiate();
  start(inst);
  for (int i = 0; i < 10; ++i) (void)inst.do_step(0.01 * i, 0.01);
  // Reference: RK4 with a fine step of the same ODE (mu = 1, u = 0) from (2, 0).
  double a = 2.0, b = 0.0;
  auto f = [](double p, double q, double& dp, double& dq) {
    dp = q;
    dq = (1 - p * p) * q - p;
  };
  const double h = 1e-5;
  for (int i = 0; i < 10000; ++i) {
    double k1a, k1b, k2a, k2b, k3a, k3b, k4a, k4b;
    f(a, b, k1a, k1b);
    f(a + h / 2 * k1a, b + h / 2 * k1b, k2a, k2b);
    f(a + h / 2 * k2a, b + h / 2 * k2b, k3a, k3b);
    f(a + h * k3a, b + h * k3b, k4a, k4b);
    a += h / 6 * (k1a + 2 * k2a + 2 * k3a + k4a);
    b += h / 6 * (k1b + 2 * k2b + 2 * k3b + k4b);
  }
  EXPECT_NEAR(get1(inst, "x0"), a, 1e-9);
  EXPECT_NEAR(get1(inst, "x1"), b, 1e-9);
}

TEST(VanDerPol, CoSimulation) {
  REQUIRE_FMU("VanDerPol");
  van_der_pol_cosimulation("VanDerPol");
}
TEST(VanDerPol2, CoSimulation) {
  REQUIRE_FMU("VanDerPol2");
  van_der_pol_cosimulation("VanDerPol2");
}

// --- BouncingBall (3.0) / BouncingBall2 (2.0) -----------------------------------------------------------------

void bouncing_ball_event(const std::string& name) {
  Fmu fmu = Fmu::open(fmu_path(name), Kind::ModelExchange);
  Instance inst = fmu.instantiate();
  const double g = 9.81, e = 0.7;
  start(inst);
  ASSERT_EQ(inst.number_of_continuous_states(), 2u);
  ASSERT_EQ(inst.number_of_event_indicators(), 1u);
  std::array<double, 1> z{};
  inst.get_event_indicators(z);
  EXPECT_DOUBLE_EQ(z[0], 1.0);  // h
  const double t_impact = std::sqrt(2.0 / g);
  // Just before the impact (h > 0) and just after (h < 0): the indicator changes sign.
  const double before = t_impact - 1e-3, after = t_impact + 1e-3;
  inst.set_time(before);
  inst.set_continuous_states(std::array{1.0 - g * before * before / 2, -g * before});
  inst.get_event_indicators(z);
  EXPECT_GT(z[0], 0.0);
  const double v_after = -g * after;
  inst.set_time(after);
  inst.set_continuous_states(std::array{1.0 - g * after * after / 2, v_after});
  inst.get_event_indicators(z);
  EXPECT_LT(z[0], 0.0);
  (void)inst.completed_integrator_step();
  const EventUpdate update = inst.handle_event();
  EXPECT_TRUE(update.continuous_states_changed);
  EXPECT_FALSE(update.terminate);
  EXPECT_GE(update.iterations, 1);
  std::array<double, 2> x{};
  inst.get_continuous_states(x);
  EXPECT_NEAR(x[1], -e * v_after, 1e-12);  // v := -e v
  inst.enter_continuous_time_mode();
  std::array<double, 2> dx{};
  inst.get_derivatives(dx);
  EXPECT_NEAR(dx[0], x[1], 1e-15);
  EXPECT_NEAR(dx[1], -g, 1e-15);
}

TEST(BouncingBall, ImpactEventModelExchange) {
  REQUIRE_FMU("BouncingBall");
  bouncing_ball_event("BouncingBall");
}
TEST(BouncingBall2, ImpactEventModelExchange) {
  REQUIRE_FMU("BouncingBall2");
  bouncing_ball_event("BouncingBall2");
}

void bouncing_ball_cosimulation(const std::string& name) {
  Fmu fmu = Fmu::open(fmu_path(name), Kind::CoSimulation);
  Instance inst = fmu.instantiate();
  start(inst);
  const double g = 9.81, e = 0.7, t_impact = std::sqrt(2.0 / g), v_plus = e * g * t_impact;
  for (int i = 0; i < 60; ++i) (void)inst.do_step(0.01 * i, 0.01);
  const double s = 0.6 - t_impact;
  EXPECT_NEAR(get1(inst, "h"), v_plus * s - g * s * s / 2, 1e-9);
  EXPECT_NEAR(get1(inst, "v"), v_plus - g * s, 1e-9);
}

TEST(BouncingBall, CoSimulationThroughTheImpact) {
  REQUIRE_FMU("BouncingBall");
  bouncing_ball_cosimulation("BouncingBall");
}
TEST(BouncingBall2, CoSimulationThroughTheImpact) {
  REQUIRE_FMU("BouncingBall2");
  bouncing_ball_cosimulation("BouncingBall2");
}

// --- Faulty: statuses ----------------------------------------------------------------------------------------

Instance faulty(const Fmu& fmu, int mode, LogSink sink = {}) {
  InstanceOptions options;
  options.log = std::move(sink);
  Instance inst = fmu.instantiate(options);
  inst.set_int64(inst.bind("mode"), std::array<std::int64_t, 1>{mode});
  return inst;
}

TEST(Faulty, ErrorNamesFmuFunctionStatusAndTime) {
  REQUIRE_FMU("Faulty");
  Fmu fmu = Fmu::open(fmu_path("Faulty"), Kind::CoSimulation);
  Log log;
  Instance inst = faulty(fmu, 1, log.sink());
  start(inst);
  bool thrown = false;
  for (int i = 0; i < 10 && !thrown; ++i) {
    try {
      (void)inst.do_step(0.1 * i, 0.1);
    } catch (const FmuError& e) {
      thrown = true;
      EXPECT_EQ(e.fmu, "Faulty.fmu");
      EXPECT_EQ(e.function, "fmi3DoStep");
      EXPECT_EQ(e.status, Status::Error);
      EXPECT_NEAR(e.time.value(), 0.4, 1e-12);  // the step from 0.4 reaches at = 0.5
      EXPECT_EQ(std::string(e.what()).rfind("Faulty.fmu: fmi3DoStep returned fmi3Error at t = 0.4", 0), 0u)
          << e.what();
    }
  }
  ASSERT_TRUE(thrown);
  EXPECT_EQ(inst.state(), InstanceState::Failed);
  try {
    (void)inst.do_step(0.4, 0.1);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("the instance failed earlier"), std::string::npos) << e.what();
  }
}

TEST(Faulty, ModelExchangeError) {
  REQUIRE_FMU("Faulty");
  Fmu fmu = Fmu::open(fmu_path("Faulty"), Kind::ModelExchange);
  Instance inst = faulty(fmu, 1);
  start(inst);
  std::array<double, 1> dx{};
  inst.set_time(0.2);
  inst.get_derivatives(dx);
  try {
    inst.set_time(0.6);
    inst.get_derivatives(dx);
    FAIL();
  } catch (const FmuError& e) {
    EXPECT_EQ(e.status, Status::Error);
    EXPECT_NE(std::string(e.what()).find("returned fmi3Error at t = 0.6 s"), std::string::npos) << e.what();
  }
}

TEST(Faulty, FatalStopsTheWholeFmu) {
  REQUIRE_FMU("Faulty");
  Fmu fmu = Fmu::open(fmu_path("Faulty"), Kind::CoSimulation);
  Instance inst = faulty(fmu, 2);
  start(inst);
  try {
    for (int i = 0; i < 10; ++i) (void)inst.do_step(0.1 * i, 0.1);
    FAIL();
  } catch (const FmuError& e) {
    EXPECT_EQ(e.status, Status::Fatal);
    EXPECT_NE(std::string(e.what()).find("fmi3DoStep returned fmi3Fatal"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)fmu.instantiate(), UsageError);
}

TEST(Faulty, WarningGoesToTheSink) {
  REQUIRE_FMU("Faulty");
  Fmu fmu = Fmu::open(fmu_path("Faulty"), Kind::CoSimulation);
  Log log;
  Instance inst = faulty(fmu, 5, log.sink());
  start(inst);
  for (int i = 0; i < 10; ++i) (void)inst.do_step(0.1 * i, 0.1);
  EXPECT_GE(log.warnings, 1);
  bool loader_warning = false;
  for (const auto& m : log.messages) loader_warning = loader_warning || m.find("fmi3DoStep returned fmi3Warning") != std::string::npos;
  EXPECT_TRUE(loader_warning);
}

TEST(Faulty, SinkExceptionDoesNotCrossTheCallback) {
  REQUIRE_FMU("Faulty");
  Fmu fmu = Fmu::open(fmu_path("Faulty"), Kind::CoSimulation);
  int calls = 0;
  Instance inst = faulty(fmu, 5, [&](Status s, std::string_view, std::string_view) {
    ++calls;
    if (s == Status::Warning) throw std::logic_error("sink refuses warnings");
  });
  start(inst);
  try {
    for (int i = 0; i < 10; ++i) (void)inst.do_step(0.1 * i, 0.1);
    FAIL();
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "sink refuses warnings");
  }
  EXPECT_GE(calls, 1);
  EXPECT_EQ(inst.state(), InstanceState::Step);  // a warning does not fail the instance
}

// --- bad FMUs --------------------------------------------------------------------------------------------------

template <typename E>
std::string open_error(const std::string& name) {
  try {
    Fmu fmu = Fmu::open(fmu_path(name));
    (void)fmu.instantiate();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << name << ": no error of the expected class";
  return {};
}

TEST(BadFmus, EachErrorNamed) {
  for (const char* name : {"NoBinary", "NotAnFmu", "NoModelDescription", "BadXml", "WrongToken", "MissingFunction",
                           "PathTraversal", "ZipBomb"}) {
    if (!fs::exists(fmu_path(name))) GTEST_SKIP() << fmu_path(name) << " was not built";
  }
  auto expect_in = [](const std::string& what, const std::string& fragment) {
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  };
  expect_in(open_error<PackageError>("NoBinary"), "NoBinary.fmu: no binary for this platform");
  expect_in(open_error<PackageError>("NotAnFmu"), "NotAnFmu.fmu: cannot open");
  expect_in(open_error<PackageError>("NotAnFmu"), "not a zip archive");
  expect_in(open_error<PackageError>("NoModelDescription"), "NoModelDescription.fmu: no modelDescription.xml");
  const std::string bad_xml = open_error<ModelDescriptionError>("BadXml");
  expect_in(bad_xml, "BadXml.fmu: modelDescription.xml:");
  const std::string token = open_error<FmuError>("WrongToken");
  expect_in(token, "WrongToken.fmu: fmi");
  expect_in(token, "returned NULL: the FMU refused to instantiate");
  expect_in(token, "its last logged error: ");
  expect_in(open_error<PackageError>("MissingFunction"), "does not export fmi");
  expect_in(open_error<PackageError>("PathTraversal"), "refused: a \"..\" component");
  expect_in(open_error<PackageError>("ZipBomb"), "ZipBomb.fmu: entry ");
  expect_in(open_error<PackageError>("ZipBomb"), "per entry (Limits::max_entry_bytes)");
}

}  // namespace
