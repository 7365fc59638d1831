// Google Benchmark of the per-step numerical work on the loop's critical path (no DDS): the plant's CVODE
// step, the observer update, the control law; and the whole lockstep loop in one process (the services on the
// in-memory bus). Shows what a step costs apart from messaging, and how many heap allocations it makes
// (counter allocs_per_step: every operator new of the process during the timed part, divided by the steps).
#include "dobcsim/config/scenario.h"
#include "dobcsim/control/control_law.h"
#include "dobcsim/estimation/disturbance_observer.h"
#include "dobcsim/sim/plant_stepper.h"

#include "dobcsim/runtime/in_memory_bus.h"
#include "dobcsim/runtime/wiring.h"
#include "dobcsim/services/launcher.h"
#include "dobcsim/services/runner.h"

#include <benchmark/benchmark.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <filesystem>

namespace {
std::atomic<std::uint64_t> g_allocations{0};
}  // namespace

// Every heap allocation of the process is counted: Eigen allocates with malloc, not operator new, so the C
// allocator is wrapped (glibc's __libc_* entry points); operator new goes through malloc in libstdc++.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  *out = __libc_memalign(alignment, n);
  return *out != nullptr ? 0 : ENOMEM;
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, n);
}
}

namespace {
using namespace dobcsim;

// Heap allocations per iteration over the timed loop of `state`.
struct AllocationCount {
  std::uint64_t start = g_allocations.load();
  void report(benchmark::State& state, double steps) const {
    state.counters["allocs_per_step"] = static_cast<double>(g_allocations.load() - start) / steps;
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
  x = stepper.step(0.0, s.time.step, x, u, segment);  // the first step creates the solver
  const AllocationCount count;
  for (auto _ : state) {
    x = stepper.step(s.time.time_of(k), s.time.time_of(k + 1), x, u, segment);
    ++k;
    benchmark::DoNotOptimize(x);
  }
  count.report(state, static_cast<double>(k));
  state.counters["rhs_per_step"] = static_cast<double>(stepper.rhs_evaluations()) / static_cast<double>(k + 1);
}
BENCHMARK_CAPTURE(PlantStep, bdf, sim::IntegrationMethod::Bdf);
BENCHMARK_CAPTURE(PlantStep, adams, sim::IntegrationMethod::Adams);

void ObserverUpdate(benchmark::State& state) {
  const auto& s = scenario();
  estimation::DisturbanceObserver obs(s.plant.model, s.disturbance.W, s.disturbance.V, s.observers[0].L, s.time.step);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(2), x = s.plant.x0, u = Eigen::VectorXd::Ones(1);
  const AllocationCount count;
  for (auto _ : state) {
    v = obs.next_v(0.1, v, x, u);
    benchmark::DoNotOptimize(v);
  }
  count.report(state, static_cast<double>(state.iterations()));
}
BENCHMARK(ObserverUpdate);

void ControlLaw(benchmark::State& state) {
  control::ControlLaw law(control::LawKind::Dobc, scenario().controllers[0].K);
  Eigen::VectorXd x = scenario().plant.x0, d = Eigen::VectorXd::Ones(1);
  const AllocationCount count;
  for (auto _ : state) benchmark::DoNotOptimize(law.evaluate(x, d));
  count.report(state, static_cast<double>(state.iterations()));
}
BENCHMARK(ControlLaw);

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
    const auto before = g_allocations.load();
    const auto r = runner.run();
    allocations += g_allocations.load() - before;
    steps += static_cast<double>(r.rows);
  }
  std::filesystem::remove_all(out);
  state.counters["allocs_per_step"] = static_cast<double>(allocations) / steps;
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
}
BENCHMARK(InProcessLoop)->Unit(benchmark::kMillisecond)->Iterations(3);
}  // namespace
