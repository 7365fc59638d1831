// Google Benchmark of the per-step numerical work on the loop's critical path (no DDS): the plant's CVODE
// step, the observer update, the control law; and the whole lockstep loop in one process (the services on the
// in-memory bus). Shows what a step costs apart from messaging, and how many heap allocations it makes
// (counter allocs_per_step: every heap allocation of the process during the timed part, divided by the steps,
// counted by tests/support/alloc_counter.cpp, which this executable links).
#include "alloc_counter.h"
#include "dobcsim/config/scenario.h"
#include "dobcsim/control/control_law.h"
#include "dobcsim/estimation/disturbance_observer.h"
#include "dobcsim/sim/plant_stepper.h"
#include "dobcsim/sdk/disturbance.h"
#include "dobcsim/sdk/observer.h"

#include "dobcsim/runtime/in_memory_bus.h"
#include "dobcsim/runtime/wiring.h"
#include "dobcsim/orchestrator/launcher.h"
#include "dobcsim/orchestrator/runner.h"

#include <benchmark/benchmark.h>

#include <filesystem>

namespace {
using namespace dobcsim;

// Heap allocations per iteration over the timed loop of `state`.
struct AllocationCount {
  std::uint64_t start = dobcsim_alloc_count();
  void report(benchmark::State& state, double steps) const {
    state.counters["allocs_per_step"] = static_cast<double>(dobcsim_alloc_count() - start) / steps;
  }
};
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
  const sim::ExosystemSegment segment{s.disturbance.W, s.disturbance.V, w};
  const std::vector<sim::InputSwitch> none;
  stepper.advance(0.0, s.time.step, x, u, none, segment);  // the first step creates the solver
  const AllocationCount count;
  for (auto _ : state) {
    stepper.advance(s.time.time_of(k), s.time.time_of(k + 1), x, u, none, segment);  // in place, as the plant does
    ++k;
    benchmark::DoNotOptimize(x);
  }
  count.report(state, static_cast<double>(k));
  state.counters["rhs_per_step"] = static_cast<double>(stepper.rhs_evaluations()) / static_cast<double>(k + 1);
}
// 20,000 steps each (the A4D run's 20 s): a fixed count, so rhs_per_step and allocs_per_step are the same numbers in
// every run (docs/benchmarks.md quotes them through scripts/doc-figures benchmarks-counts).
BENCHMARK_CAPTURE(PlantStep, bdf, sim::IntegrationMethod::Bdf)->Iterations(20000);
BENCHMARK_CAPTURE(PlantStep, adams, sim::IntegrationMethod::Adams)->Iterations(20000);
BENCHMARK_CAPTURE(PlantStep, dopri5, sim::IntegrationMethod::Dopri5)->Iterations(20000);

void ObserverUpdate(benchmark::State& state) {
  const auto& s = scenario();
  estimation::DisturbanceObserver obs(s.plant.model, s.disturbance.W, s.disturbance.V, s.observers[0].L(), s.time.step);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(2), v_next, x = s.plant.x0, u = Eigen::VectorXd::Ones(1);
  obs.next_v(0.1, v, x, u, v_next);
  const AllocationCount count;
  for (auto _ : state) {
    obs.next_v(0.1, v, x, u, v_next);  // in place, as the built-in observer does
    v.swap(v_next);
    benchmark::DoNotOptimize(v);
  }
  count.report(state, static_cast<double>(state.iterations()));
}
BENCHMARK(ObserverUpdate);

void ControlLaw(benchmark::State& state) {
  control::ControlLaw law(control::LawKind::Dobc, scenario().controllers[0].K());
  Eigen::VectorXd x = scenario().plant.x0, d = Eigen::VectorXd::Ones(1), u(1);
  const AllocationCount count;
  for (auto _ : state) {
    law.evaluate(x, d, u);
    benchmark::DoNotOptimize(u);
  }
  count.report(state, static_cast<double>(state.iterations()));
}
BENCHMARK(ControlLaw);

// The numerics of the A4D DOBC loop closed, 20,000 steps, in the order and with the calls the services make,
// without the services, the bus or the recorder: the disturbance source's segment of sample k (e^{W t_k} w0), the
// observer's estimate from (x_k, y_k, u_{k−1}), the law u_k = −d̂_k + K x_k, and the plant's step to x_{k+1}. Its
// rhs_per_step is the closed loop's (PlantStep above runs open loop, u = 0.5, and needs fewer), so this is the
// ceiling a run of the loop could reach with no overhead at all (bench/inprocess_ceiling.sh reports both).
void ClosedLoopNumerics(benchmark::State& state) {
  const auto& s = scenario();
  const auto& model = s.plant.model;
  for (auto _ : state) {
    sim::PlantStepper stepper(model, s.plant.integrator);
    auto source = sdk::make_disturbance(sdk::builtin_disturbances(), s);
    auto observer = sdk::make_observer(sdk::builtin_observers(), s, s.observer(s.controllers.at(0).observer));
    const control::ControlLaw law(control::LawKind::Dobc, s.controllers.at(0).K());
    Eigen::VectorXd x = s.plant.x0, y(model.outputs()), u(model.inputs()), u_previous;
    sdk::EstimateValue estimate;
    const std::vector<sim::InputSwitch> none;
    for (std::uint64_t k = 0; k < s.time.steps; ++k) {
      const double t = s.time.time_of(k);
      const auto segment = source->segment(k, t);
      const Eigen::VectorXd d = segment.V * segment.w;
      stepper.output_into(t, x, d, y);
      observer->update_into({k, t, x, y, u_previous}, estimate);
      law.evaluate(x, estimate.d_hat, u);
      stepper.advance(t, s.time.time_of(k + 1), x, u, none, {segment.W, segment.V, segment.w});
      u_previous = u;
    }
    benchmark::DoNotOptimize(x);
    state.counters["rhs_per_step"] = static_cast<double>(stepper.rhs_evaluations()) / static_cast<double>(s.time.steps);
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(s.time.steps * state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(ClosedLoopNumerics)->Unit(benchmark::kMillisecond)->Iterations(5);

// The A4D DOBC loop, 2 s (2000 steps), every service in this process on the in-memory bus: the messages, the
// services' bookkeeping and the recorder included (its CSV goes to a temporary folder).
void InProcessLoop(benchmark::State& state) {
  auto s = scenario();
  s.time.duration = 2.0;
  s.time.steps = 2000;
  const auto out = std::filesystem::temp_directory_path() / "dobcsim-bench-core-loop";
  double steps = 0;
  std::uint64_t allocations = 0;
  for (auto _ : state) {
    std::filesystem::remove_all(out);
    std::filesystem::create_directories(out);
    runtime::InMemoryBus bus;
    auto ep = bus.connect(runtime::endpoint_spec(runtime::Role::Runner, "runner"));
    services::InlineLauncher launcher(s, bus, ep->inbox());
    services::RunnerOptions options;
    options.out_dir = out;
    options.progress = false;
    services::Runner runner(s, *ep, launcher, options);
    const auto before = dobcsim_alloc_count();
    const auto r = runner.run();
    allocations += dobcsim_alloc_count() - before;
    steps += static_cast<double>(r.rows);
  }
  std::filesystem::remove_all(out);
  state.counters["allocs_per_step"] = static_cast<double>(allocations) / steps;
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
}
BENCHMARK(InProcessLoop)->Unit(benchmark::kMillisecond)->Iterations(3);
}  // namespace
