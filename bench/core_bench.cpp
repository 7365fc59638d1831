// Google Benchmark of the per-step numerical work on the loop's critical path (no DDS): the plant's CVODE
// step, the observer update, the control law. Shows what a step costs apart from messaging.
#include "dobcsim/config/scenario.h"
#include "dobcsim/control/control_law.h"
#include "dobcsim/estimation/disturbance_observer.h"
#include "dobcsim/sim/plant_stepper.h"

#include <benchmark/benchmark.h>

namespace {
using namespace dobcsim;
const config::Scenario& scenario() {
  static const auto s = config::load_scenario(std::string(DOBCSIM_SOURCE_DIR) + "/scenarios/a4d/dobc.yaml");
  return s;
}

void PlantStep(benchmark::State& state, sim::IntegrationMethod method) {
  const auto& s = scenario();
  auto opts = s.plant.integrator;
  opts.method = method;
  sim::PlantStepper stepper(s.plant.model, opts);
  Eigen::VectorXd x = s.plant.x0;
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.5);
  Eigen::VectorXd w = s.disturbance.w0;
  std::uint64_t k = 0;
  for (auto _ : state) {
    x = stepper.step(s.time.time_of(k), s.time.time_of(k + 1), x, u, {s.disturbance.W, s.disturbance.V, w});
    ++k;
    benchmark::DoNotOptimize(x);
  }
  state.counters["rhs_per_step"] = static_cast<double>(stepper.rhs_evaluations()) / static_cast<double>(k);
}
BENCHMARK_CAPTURE(PlantStep, bdf, sim::IntegrationMethod::Bdf);
BENCHMARK_CAPTURE(PlantStep, adams, sim::IntegrationMethod::Adams);

void ObserverUpdate(benchmark::State& state) {
  const auto& s = scenario();
  estimation::DisturbanceObserver obs(s.plant.model, s.disturbance.W, s.disturbance.V, s.observers[0].L, s.time.step);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(2), x = s.plant.x0, u = Eigen::VectorXd::Ones(1);
  for (auto _ : state) {
    v = obs.next_v(0.1, v, x, u);
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(ObserverUpdate);

void ControlLaw(benchmark::State& state) {
  control::ControlLaw law(control::LawKind::Dobc, scenario().controllers[0].K);
  Eigen::VectorXd x = scenario().plant.x0, d = Eigen::VectorXd::Ones(1);
  for (auto _ : state) benchmark::DoNotOptimize(law.evaluate(x, d));
}
BENCHMARK(ControlLaw);
}  // namespace
