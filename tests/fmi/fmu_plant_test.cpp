// FMUs as the plant of a run (plant.fmu, docs/fmi.md), with the test FMUs built from C sources (tests/fmi/fmus):
//   - the A4D's linear part as StateSpace (FMI 3) and StateSpace2 (FMI 2): model exchange with the scenario's own
//     integrator gives the built-in plant's recording with the uncertainty removed; co-simulation within its input
//     hold's error, which falls as substeps² (second order, the midpoint hold);
//   - the same run over Fast DDS (four processes) gives the in-process bytes;
//   - Van der Pol (ME, FMI 3 and 2; CS) against an independent RK4 solution at a step 100× finer than the FMU's;
//   - the bouncing ball's impacts (state events): the sampled height equals the closed-form piecewise parabola;
//   - each bad-FMU class: a named error with its own exit code, never a crash of the runner.
// DDS domains 210–213.
#include "../system/process_test.h"
#include "../sdk/columns.h"
#include "dobcsim/util/exit_codes.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <optional>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;
const std::string kBin = DOBCSIM_BIN_DIR;
const std::string kFmus = DOBCSIM_TEST_FMU_DIR;
const std::string kA4d = std::string(DOBCSIM_SOURCE_DIR) + "/scenarios/a4d/dobc.yaml";

const char* kA4dMatrices = R"(      A: [[-0.0605, 32.37, 0.0, 32.2], [-0.00014, -1.475, 1.0, 0.0], [-0.0111, -34.72, -2.793, 0.0], [0.0, 0.0, 1.0, 0.0]]
      B: {transpose: [[0.0, -0.1064, -33.8, 0.0]]}
      C: {identity: 4}
      D: {zeros: [4, 1]}
      x0: [0.2, -0.2, 0.3, -0.2]
)";

std::vector<double> numbers(const std::vector<std::string>& cells) {
  std::vector<double> v;
  for (const auto& c : cells) v.push_back(std::stod(c));
  return v;
}

// max_k |a_k − b_k| / max_k |a_k| per state x1..x4.
double worst_relative_error(const fs::path& a, const fs::path& b, int n) {
  const auto ca = dobcsim::testing::columns(a), cb = dobcsim::testing::columns(b);
  double worst = 0.0;
  for (int i = 1; i <= n; ++i) {
    const auto xa = numbers(ca.at("x" + std::to_string(i))), xb = numbers(cb.at("x" + std::to_string(i)));
    EXPECT_EQ(xa.size(), xb.size());
    double peak = 0.0, err = 0.0;
    for (std::size_t k = 0; k < std::min(xa.size(), xb.size()); ++k) {
      peak = std::max(peak, std::abs(xa[k]));
      err = std::max(err, std::abs(xa[k] - xb[k]));
    }
    worst = std::max(worst, err / peak);
  }
  return worst;
}

class FmuPlant : public dobcsim::testing::ProcessTest {
 protected:
  FmuPlant() : ProcessTest("fmu-plant") {}
  // The A4D DOBC loop without the uncertain term (the nominal model then equals the FMU's), plant `fmu` if given.
  std::string a4d(const std::string& name, const std::string& fmu) const {
    return write(name + ".yaml", "include: " + kA4d + "\nname: " + name + "\ntime: {duration: 5}\n" +
                                     "metrics: {window_start: 2.5, estimate_window: 1}\nplant:\n  F01: null\n  f01: null\n"
                                     "  U1: null\n" + fmu);
  }
  dobcsim::testing::Completed run(const std::string& scenario, const std::string& out, std::vector<std::string> extra = {}) const {
    std::vector<std::string> args = {kBin + "/dobcsim-run", scenario, "--out", (dir_ / out).string(), "--no-plots", "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    return dobcsim::testing::run(args, dir_ / (out + ".log"), 3min);
  }
  fs::path csv(const std::string& out) const { return dir_ / out / "recording.csv"; }
};

std::string statespace(const std::string& interface, const std::string& extra = "") {
  return "  fmu:\n    path: " + kFmus + "/StateSpace.fmu\n    interface: " + interface +
         "\n    parameters:\n      m: 1\n      n: 4\n      r: 4\n" + kA4dMatrices + "    inputs: {u: u+d}\n    state: x\n" + extra;
}

TEST_F(FmuPlant, TheA4dsLinearPartAsAnFmi3FmuGivesTheBuiltInPlantsRecordingInModelExchange) {
  ASSERT_EQ(run(a4d("builtin", ""), "builtin").exit_code, 0);
  const auto me = run(a4d("me", statespace("model-exchange")), "me", {"--in-process"});
  ASSERT_EQ(me.exit_code, 0) << me.output;
  // The same integrator (dopri5, rtol 1e-10) on the same equations: within 1e-6 of each state's peak (the issue's
  // bound; here the arithmetic is the same, so it is 0).
  EXPECT_LE(worst_relative_error(csv("builtin"), csv("me"), 4), 1e-6);
  // Over Fast DDS, four processes: the in-process bytes.
  const auto dist = run(a4d("me", statespace("model-exchange")), "me-dds", {"--domain", "210"});
  ASSERT_EQ(dist.exit_code, 0) << dist.output;
  EXPECT_EQ(dobcsim::testing::read_file(csv("me-dds")), dobcsim::testing::read_file(csv("me")));
  // The resolved scenario names the FMU and its parameters as numbers (what a sweep varies: plant.fmu.parameters.A[3][2]).
  const auto resolved = dobcsim::testing::read_file(dir_ / "me" / "scenario.yaml");
  EXPECT_NE(resolved.find("StateSpace.fmu"), std::string::npos);
  EXPECT_NE(resolved.find("-34.72"), std::string::npos) << resolved;
}

TEST_F(FmuPlant, CoSimulationHoldsTheInputAtEachStepsMidpointAndConvergesAsSubstepsSquared) {
  ASSERT_EQ(run(a4d("builtin", ""), "builtin").exit_code, 0);
  ASSERT_EQ(run(a4d("cs1", statespace("co-simulation")), "cs1", {"--in-process"}).exit_code, 0);
  ASSERT_EQ(run(a4d("cs10", statespace("co-simulation", "    substeps: 10\n")), "cs10", {"--in-process"}).exit_code, 0);
  const double e1 = worst_relative_error(csv("builtin"), csv("cs1"), 4);
  const double e10 = worst_relative_error(csv("builtin"), csv("cs10"), 4);
  EXPECT_LE(e1, 1e-3);  // d = 25 sin 5t held at the midpoint of each 1 ms doStep
  EXPECT_LE(e10, 1e-5);
  EXPECT_GT(e1 / e10, 50.0);  // second order: 100 in theory
}

TEST_F(FmuPlant, AnFmi2FmuWithScalarArraysGivesTheSameRecordingAsTheFmi3One) {
  const std::string fmu2 = std::string("  fmu:\n    path: ") + kFmus + "/StateSpace2.fmu\n    interface: model-exchange\n"
                           "    parameters:\n" + kA4dMatrices + "    inputs: {u: u+d}\n    state: x\n";
  ASSERT_EQ(run(a4d("builtin", ""), "builtin").exit_code, 0);
  const auto r = run(a4d("fmi2", fmu2), "fmi2", {"--in-process"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_LE(worst_relative_error(csv("builtin"), csv("fmi2"), 4), 1e-6);
}

// ẋ0 = x1, ẋ1 = μ(1 − x0²) x1 − x0 (+ u, here 0), x(0) = (2, 0), μ = 1.
std::vector<std::array<double, 2>> van_der_pol(double h, int steps_per_sample, int samples) {
  std::vector<std::array<double, 2>> out;
  std::array<double, 2> x{2.0, 0.0};
  const auto f = [](const std::array<double, 2>& s) {
    return std::array<double, 2>{s[1], (1.0 - s[0] * s[0]) * s[1] - s[0]};
  };
  out.push_back(x);
  for (int k = 0; k < samples; ++k) {
    for (int i = 0; i < steps_per_sample; ++i) {
      const auto k1 = f(x);
      const auto k2 = f({x[0] + h / 2 * k1[0], x[1] + h / 2 * k1[1]});
      const auto k3 = f({x[0] + h / 2 * k2[0], x[1] + h / 2 * k2[1]});
      const auto k4 = f({x[0] + h * k3[0], x[1] + h * k3[1]});
      for (int j = 0; j < 2; ++j) x[static_cast<std::size_t>(j)] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
    out.push_back(x);
  }
  return out;
}

// A two-state loop around an FMU with no controller effect (K = 0): the FMU's own motion is recorded.
std::string free_motion(const std::string& name, const std::string& fmu, const std::string& x0, double duration) {
  return "name: " + name + "\ntime: {step: 0.01, duration: " + std::to_string(duration) +
         "}\nplant:\n  A0: [[-1, 0], [0, -1]]\n  B0: [[0], [1]]\n  x0: " + x0 +
         "\n  integrator: {method: dopri5, rtol: 1.0e-10, atol: 1.0e-12}\n" + fmu +
         "disturbance: {W: [[0]], V: [[0]], w0: [0]}\ncontrollers:\n  zero: {law: state_feedback, K: [[0, 0]]}\n"
         "metrics: {window_start: 0, estimate_window: 0.5}\n";
}

TEST_F(FmuPlant, VanDerPolAgreesWithAnIndependentSolutionInModelExchangeAndCoSimulation) {
  const auto reference = van_der_pol(1e-4, 100, 1000);  // 10 s at 1e-4 s (RK4: error ~1e-13)
  for (const auto& [name, file, interface, tol] :
       {std::tuple{"vdp-me", "VanDerPol.fmu", "model-exchange", 1e-7}, std::tuple{"vdp2-me", "VanDerPol2.fmu", "model-exchange", 1e-7},
        std::tuple{"vdp-cs", "VanDerPol.fmu", "co-simulation", 1e-7}}) {
    const std::string fmu = std::string("  fmu:\n    path: ") + kFmus + "/" + file + "\n    interface: " + interface +
                            "\n    parameters: {mu: 1}\n    inputs: {u: u}\n    state: [x0, x1]\n";
    const auto r = run(write(std::string(name) + ".yaml", free_motion(name, fmu, "[2, 0]", 10.0)), name, {"--in-process"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto c = dobcsim::testing::columns(csv(name));
    const auto x0 = numbers(c.at("x1")), x1 = numbers(c.at("x2"));
    ASSERT_EQ(x0.size(), 1000u) << name;  // rows k = 0..N−1
    double err = 0.0;
    for (std::size_t k = 0; k < x0.size(); ++k) {
      err = std::max({err, std::abs(x0[k] - reference[k][0]), std::abs(x1[k] - reference[k][1])});
    }
    EXPECT_LE(err, tol) << name << ": largest |x − x_ref| over 10 s";
  }
}

TEST_F(FmuPlant, TheBouncingBallsImpactsAreStateEventsAtTheirClosedFormTimes) {
  // h(0) = 1 m, v(0) = 0, g = 9.81 m/s², e = 0.7: impacts at t1 = √(2/g), then every 2 e^i v1/g; between them a
  // parabola. If an impact were taken late or early (at a sample, not at the crossing), h would differ by ~v·Δt.
  const double g = 9.81, e = 0.7, t1 = std::sqrt(2.0 / g), v1 = g * t1;
  for (const auto& [name, file] : {std::pair{"ball", "BouncingBall.fmu"}, std::pair{"ball2", "BouncingBall2.fmu"}}) {
    const std::string fmu = std::string("  fmu:\n    path: ") + kFmus + "/" + file +
                            "\n    interface: model-exchange\n    inputs: {}\n    state: [h, v]\n";
    const auto r = run(write(std::string(name) + ".yaml", free_motion(name, fmu, "[1, 0]", 2.0)), name, {"--in-process"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // The scenario declares no signals: the FMU's names and units reach run.json (and so the plots and tables):
    // h [m] and v [m/s], FMI 3's own unit attribute and FMI 2's <Real unit=…>.
    const auto signals = nlohmann::json::parse(dobcsim::testing::read_file(dir_ / name / "run.json"))["signals"];
    EXPECT_EQ(signals["x1"], (nlohmann::json{{"name", "h"}, {"unit", "m"}})) << name << ": " << signals.dump();
    EXPECT_EQ(signals["x2"], (nlohmann::json{{"name", "v"}, {"unit", "m/s"}})) << name << ": " << signals.dump();
    EXPECT_NE(r.output.find("the names and units of x are the FMU's (" + std::string(file) + ": h [m], v [m/s])"), std::string::npos)
        << r.output;
    const auto c = dobcsim::testing::columns(csv(name));
    const auto t = numbers(c.at("t")), h = numbers(c.at("x1"));
    double err = 0.0;
    int bounces_seen = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      // The closed form: the segment of the bounce the sample is in.
      double start = 0.0, v = 0.0, height = 1.0, end = t1;
      int i = 0;
      while (t[k] >= end) {
        start = end;
        v = v1 * std::pow(e, i + 1);  // speed leaving impact i + 1
        height = 0.0;
        end = start + 2.0 * v / g;
        ++i;
      }
      bounces_seen = std::max(bounces_seen, i);
      if (i > 3) break;  // the first three bounces (later ones are shorter than a few samples)
      const double tau = t[k] - start;
      err = std::max(err, std::abs(h[k] - (height + v * tau - g / 2 * tau * tau)));
    }
    EXPECT_GE(bounces_seen, 3) << name;
    EXPECT_LE(err, 1e-6) << name << ": largest |h − h_closed_form| over the first three bounces";
  }
}

TEST_F(FmuPlant, EachBadFmuIsANamedErrorAndTheRunnerSurvivesAnFmuThatFailsOrCrashes) {
  const auto fmu = [&](const std::string& file, const std::string& extra = "    state: x\n") {
    return std::string("  fmu:\n    path: ") + kFmus + "/" + file + "\n" + extra;
  };
  const auto one_state = [&](const std::string& name, const std::string& f) {
    return write(name + ".yaml", "name: " + name + "\ntime: {step: 0.01, duration: 1}\nplant:\n  A0: [[-1]]\n  B0: [[1]]\n  x0: [1]\n" +
                                     f + "disturbance: {W: [[0]], V: [[0]], w0: [0]}\ncontrollers:\n  zero: {law: state_feedback, K: [[0]]}\n"
                                     "metrics: {window_start: 0, estimate_window: 0.5}\n");
  };
  struct Case {
    std::string name, fmu;
    int code;
    std::vector<std::string> said;
  };
  const std::vector<Case> cases = {
      {"no-binary", fmu("NoBinary.fmu"), dobcsim::kExitSetup, {"NoBinary.fmu", "x86_64-linux"}},
      {"not-a-zip", fmu("NotAnFmu.fmu"), dobcsim::kExitSetup, {"NotAnFmu.fmu", "zip"}},
      {"no-description", fmu("NoModelDescription.fmu"), dobcsim::kExitSetup, {"modelDescription.xml"}},
      {"bad-xml", fmu("BadXml.fmu"), dobcsim::kExitSetup, {"modelDescription.xml:"}},
      {"wrong-token", fmu("WrongToken.fmu"), dobcsim::kExitSetup, {"WrongToken.fmu", "token"}},
      {"missing-function", fmu("MissingFunction.fmu"), dobcsim::kExitSetup, {"fmi3GetFloat64"}},
      {"traversal", fmu("PathTraversal.fmu"), dobcsim::kExitSetup, {".."}},
      {"zip-bomb", fmu("ZipBomb.fmu"), dobcsim::kExitSetup, {"ZipBomb.fmu"}},
      // The scenario's own mistakes: at its file:line.
      {"unknown-name", fmu("Faulty.fmu", "    state: xx\n"), dobcsim::kExitBadInput, {"unknown-name.yaml:", "plant.fmu.state", "xx"}},
      {"not-an-input", fmu("Faulty.fmu", "    inputs: {x: u}\n    state: x\n"), dobcsim::kExitBadInput,
       {"not-an-input.yaml:", "not an input"}},
      {"wrong-size", fmu("StateSpace.fmu", "    parameters: {n: 1, A: [[1, 2], [3, 4]]}\n    state: x\n"), dobcsim::kExitBadInput,
       {"plant.fmu.parameters.A", "4"}},
  };
  for (const auto& c : cases) {
    const auto r = run(one_state(c.name, c.fmu), c.name);
    EXPECT_EQ(r.exit_code, c.code) << c.name << "\n" << r.output;
    for (const auto& s : c.said) {
      EXPECT_NE(r.output.find(s), std::string::npos) << c.name << ": expected '" << s << "' in\n" << r.output;
    }
  }
  // fmi3Error from a call at t = 0.5 s: a failed run naming the FMU, the function, the status and the step.
  const auto error = run(one_state("fmu-error", fmu("Faulty.fmu", "    parameters: {mode: 1, at: 0.5}\n    state: x\n")), "fmu-error",
                         {"--domain", "211"});
  EXPECT_EQ(error.exit_code, dobcsim::kExitFailed) << error.output;
  for (const std::string s : {"Faulty.fmu", "fmi3", "Error", "step"}) EXPECT_NE(error.output.find(s), std::string::npos) << s << "\n" << error.output;
  // A crash inside the FMU (SIGSEGV) takes the plant's process, not the runner's: its verdict names the plant and
  // the signal, and run.json is written.
  // The runner's TMPDIR is a folder of this test's while it runs, so that an unpacked FMU left by the crash is seen.
  const auto tmpdir = dir_ / "tmpdir";
  fs::create_directories(tmpdir);
  const char* old_tmpdir = std::getenv("TMPDIR");
  const std::optional<std::string> saved = old_tmpdir != nullptr ? std::optional<std::string>(old_tmpdir) : std::nullopt;
  ::setenv("TMPDIR", tmpdir.c_str(), 1);
  const auto crash = run(one_state("fmu-crash", fmu("Faulty.fmu", "    parameters: {mode: 4, at: 0.5}\n    state: x\n")), "fmu-crash",
                         {"--domain", "212"});
  saved ? ::setenv("TMPDIR", saved->c_str(), 1) : ::unsetenv("TMPDIR");
  EXPECT_EQ(crash.exit_code, dobcsim::kExitFailed) << crash.output;
  EXPECT_NE(crash.output.find("plant"), std::string::npos) << crash.output;
  EXPECT_NE(crash.output.find("signal"), std::string::npos) << crash.output;
  EXPECT_TRUE(fs::exists(dir_ / "fmu-crash" / "run.json"));
  // The crashed plant could not remove its unpacked FMU; it was in the plant's own TMPDIR under the run's logs, which
  // the runner removes when the plant ends (launcher.cpp): nothing of it is left, there or in the runner's TMPDIR.
  EXPECT_FALSE(fs::exists(dir_ / "fmu-crash" / "logs" / "tmp")) << "the components' TMPDIR folder is left";
  EXPECT_TRUE(fs::is_empty(tmpdir)) << "an unpacked FMU is left in TMPDIR: " << fs::directory_iterator(tmpdir)->path();
  EXPECT_TRUE(fs::exists(dir_ / "fmu-crash" / "logs" / "plant.log"));
  // In one process the crash takes the process that runs the loop, not the runner: an in-process run with an FMU
  // plant runs in a child dobcsim-run of its own, and the runner writes the verdict naming the signal and the FMU.
  ::setenv("TMPDIR", tmpdir.c_str(), 1);
  const auto one = run(one_state("fmu-crash-one", fmu("Faulty.fmu", "    parameters: {mode: 4, at: 0.5}\n    state: x\n")),
                       "fmu-crash-one", {"--in-process"});
  saved ? ::setenv("TMPDIR", saved->c_str(), 1) : ::unsetenv("TMPDIR");
  EXPECT_EQ(one.exit_code, dobcsim::kExitFailed) << one.output;
  EXPECT_NE(one.output.find("FAILED: the in-process run (pid "), std::string::npos) << one.output;
  EXPECT_NE(one.output.find("SIGSEGV"), std::string::npos) << one.output;
  EXPECT_NE(one.output.find("Faulty.fmu"), std::string::npos) << one.output;
  const auto verdict = dobcsim::testing::read_file(dir_ / "fmu-crash-one" / "run.json");
  EXPECT_NE(verdict.find("\"status\": \"failed\""), std::string::npos) << verdict;
  EXPECT_NE(verdict.find("SIGSEGV"), std::string::npos) << verdict;
  EXPECT_TRUE(fs::exists(dir_ / "fmu-crash-one" / "recording.csv.partial")) << "the rows before the crash are kept";
}

}  // namespace
