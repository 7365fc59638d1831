// The real-time step path allocates nothing on the heap once it is warm (issue 13): the plant's integration step,
// its output, the Section 4 disturbance observer and the control laws, each through the interface its service
// calls. Counted by tests/support/alloc_counter.cpp, which replaces malloc in this executable. Each test also checks
// the in-place form against the allocating one (bit for bit; for the observers and laws the allocating form now wraps
// the in-place one, so TheInPlaceObserverUpdateIsTheZohFormula checks it against the formula itself).
#include "alloc_counter.h"
#include "dobcsim/config/scenario.h"
#include "dobcsim/estimation/disturbance_observer.h"
#include "dobcsim/sdk/controller.h"
#include "dobcsim/sdk/observer.h"
#include "dobcsim/sim/plant_stepper.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace dobcsim {
namespace {

const config::Scenario& a4d() {
  static const auto s = config::load_scenario(std::string(DOBCSIM_SOURCE_DIR) + "/scenarios/a4d/dobc.yaml");
  return s;
}
// Section 3's full-order observer from y (the A4D output-feedback scenario).
const config::Scenario& a4d_output_feedback() {
  static const auto s = config::load_scenario(std::string(DOBCSIM_SOURCE_DIR) + "/scenarios/a4d/output_feedback.yaml");
  return s;
}

// Allocations made by f().
template <class F>
unsigned long long allocations(F&& f) {
  const auto before = dobcsim_alloc_count();
  f();
  return dobcsim_alloc_count() - before;
}

TEST(Allocations, TheCounterSeesAnAllocation) {
  // The counter itself: a test of zero allocations means nothing if it cannot see one.
  EXPECT_GE(allocations([] { Eigen::VectorXd v(1000); v.setZero(); EXPECT_EQ(v.sum(), 0.0); }), 1u);
  EXPECT_GE(allocations([] { auto* p = new int(3); EXPECT_EQ(*p, 3); delete p; }), 1u);
}

class PlantStepperAllocations : public ::testing::TestWithParam<std::string> {};

TEST_P(PlantStepperAllocations, AStepAllocatesNothingOnceTheSolverExistsAndEqualsTheCopyingStep) {
  const auto& s = a4d();
  auto opts = s.plant.integrator;
  opts.method = GetParam() == "Bdf"     ? sim::IntegrationMethod::Bdf
                : GetParam() == "Adams" ? sim::IntegrationMethod::Adams
                                        : sim::IntegrationMethod::Dopri5;
  sim::PlantStepper inplace(s.plant.model, opts), copying(s.plant.model, opts);
  const sim::ExosystemSegment seg{s.disturbance.W, s.disturbance.V, s.disturbance.w0};
  const std::vector<sim::InputSwitch> none;
  Eigen::VectorXd x = s.plant.x0, x_ref = s.plant.x0;
  Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.3);
  const double h = s.time.step;
  inplace.advance(0.0, h, x, u, none, seg);  // the first step creates the solver
  x_ref = copying.step(0.0, h, x_ref, u, seg);
  for (int k = 1; k < 200; ++k) {
    u[0] = 0.3 * std::cos(0.01 * k);  // the input changes every step, as a controller's does
    const auto n = allocations([&] { inplace.advance(k * h, (k + 1) * h, x, u, none, seg); });
    ASSERT_EQ(n, 0u) << "step " << k;
    x_ref = copying.step(k * h, (k + 1) * h, x_ref, u, seg);
    ASSERT_EQ(x, x_ref) << "step " << k;  // the same arithmetic: identical bits
  }
  Eigen::VectorXd y(s.plant.model.outputs());
  const Eigen::VectorXd d = s.disturbance.V * s.disturbance.w0;
  const model::LinearPlantDynamics dyn(s.plant.model);
  EXPECT_EQ(allocations([&] { dyn.output_into(0.5, x, d, y); }), 0u);
  EXPECT_EQ(y, dyn.output(0.5, x, d));
}
INSTANTIATE_TEST_SUITE_P(Methods, PlantStepperAllocations, ::testing::Values("Bdf", "Adams", "Dopri5"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

class ObserverAllocations : public ::testing::TestWithParam<std::string> {};

TEST_P(ObserverAllocations, TheBuiltInObserverUpdatesInPlaceWithoutAllocatingAndGivesUpdatesEstimates) {
  const auto& s = GetParam() == "Section4Disturbance" ? a4d() : a4d_output_feedback();
  const auto& used = s.controllers.at(0).observer;  // the observer the scenario's controller uses
  const auto it = std::find_if(s.observers.begin(), s.observers.end(), [&](const auto& o) { return o.name == used; });
  ASSERT_NE(it, s.observers.end());
  const auto& settings = *it;
  auto inplace = sdk::make_observer(sdk::builtin_observers(), s, settings);
  auto copying = sdk::make_observer(sdk::builtin_observers(), s, settings);
  Eigen::VectorXd x = s.plant.x0, y = s.plant.model.C0 * s.plant.x0, u;  // u_{−1} is empty at k = 0
  sdk::EstimateValue out;
  for (std::uint64_t k = 0; k < 200; ++k) {
    const double t = static_cast<double>(k) * s.time.step;
    const sdk::ObserverInput in{k, t, x, y, u};
    const auto n = allocations([&] { inplace->update_into(in, out); });
    if (k >= 2) {
      ASSERT_EQ(n, 0u) << "step " << k;  // steps 0 and 1 size the vectors
    }
    const auto ref = copying->update(in);
    ASSERT_EQ(out.d_hat, ref.d_hat) << "step " << k;
    ASSERT_EQ(out.w_hat, ref.w_hat) << "step " << k;
    ASSERT_EQ(out.x_hat, ref.x_hat) << "step " << k;
    x = 0.99 * x + Eigen::VectorXd::Constant(x.size(), 0.01 * std::sin(t));
    y = s.plant.model.C0 * x;
    u = Eigen::VectorXd::Constant(1, std::cos(t));
  }
}
INSTANTIATE_TEST_SUITE_P(Sections, ObserverAllocations, ::testing::Values("Section4Disturbance", "Section3FullOrder"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(Allocations, TheInPlaceObserverUpdateIsTheZohFormula) {
  // v_{k+1} = Φ v_k + Γ ξ_k, ξ_k = [x_k; u_k; f01(x_k, t_k)] formed explicitly (the form the in-place update avoids):
  // the same to rounding (it sums Γ's column blocks separately).
  const auto& s = a4d();
  const auto& m = s.plant.model;
  const estimation::DisturbanceObserver dob(m, s.disturbance.W, s.disturbance.V, s.observers.at(0).L(), s.time.step);
  const Eigen::VectorXd v = (Eigen::VectorXd(2) << 0.3, -1.2).finished(), x = (Eigen::VectorXd(4) << 1, -2, 0.5, 3).finished();
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.7);
  Eigen::VectorXd xi(dob.Gamma().cols()), v_next;
  xi << x, u, m.f01(0.25, x);
  const Eigen::VectorXd expected = dob.Phi() * v + dob.Gamma() * xi;
  dob.next_v(0.25, v, x, u, v_next);
  EXPECT_LT((v_next - expected).norm(), 1e-13 * expected.norm());
  EXPECT_EQ(allocations([&] { dob.next_v(0.25, v, x, u, v_next); }), 0u);
}

TEST(Allocations, TheBuiltInLawsUpdateInPlaceAndGiveUpdatesCommands) {
  const auto& s = a4d();
  for (const auto law : {config::ControllerLaw::Dobc, config::ControllerLaw::StateFeedback}) {
    auto settings = s.controllers.at(0);
    settings.law = law;
    auto inplace = sdk::make_control_law(sdk::builtin_controllers(), s, settings);
    auto copying = sdk::make_control_law(sdk::builtin_controllers(), s, settings);
    const Eigen::VectorXd x = s.plant.x0, d_hat = Eigen::VectorXd::Constant(1, 0.7);
    Eigen::VectorXd u;
    inplace->update_into({0, 0.0, x, d_hat}, u);  // sizes u
    EXPECT_EQ(allocations([&] { inplace->update_into({1, 0.001, x, d_hat}, u); }), 0u) << settings.kind_name();
    EXPECT_EQ(u, copying->update({1, 0.001, x, d_hat})) << settings.kind_name();
  }
}

}  // namespace
}  // namespace dobcsim
