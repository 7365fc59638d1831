// The cost per step of a control law written in Python (examples/python_law/saturated_dobc.py through
// dobcsim-py-controller's adapter) against the same law built in (C++), and of the paper's observer (13) in Python
// (examples/python_observer/dob.py through dobcsim-py-observer's adapter) against the built-in one, on the A4D
// DOBC data: one update, as the services call them. Run: build/bin/dobcsim-bench-python (the ratio is Python / C++).
#include "dobcsim/config/scenario.h"
#include "dobcsim/sdk/controller.h"
#include "dobcsim/sdk/observer.h"
#include "python_law.h"
#include "python_observer.h"

#include <benchmark/benchmark.h>
#include <pybind11/embed.h>

namespace {
using namespace dobcsim;

const config::Scenario& scenario(const std::string& file) {
  static std::map<std::string, config::Scenario> cache;
  auto it = cache.find(file);
  // The examples include a4d/dobc.yaml from the include path: here the source tree's scenarios/.
  static const auto include_path = config::IncludePath::from(
      {}, "", config::IncludeDir{std::string(DOBCSIM_SOURCE_DIR) + "/scenarios", "the source tree's scenarios"});
  if (it == cache.end()) {
    it = cache.emplace(file, config::load_scenario(std::string(DOBCSIM_SOURCE_DIR) + "/" + file, include_path)).first;
  }
  return it->second;
}

void run_law(benchmark::State& state, const std::vector<sdk::ControllerComponent>& catalog, const config::Scenario& s,
             const std::string& controller) {
  auto law = sdk::make_control_law(catalog, s, s.controller(controller));
  Eigen::VectorXd x = s.plant.x0, d_hat = Eigen::VectorXd::Constant(1, 0.3);
  std::uint64_t k = 0;
  for (auto _ : state) {
    auto u = law->update({k, s.time.time_of(k), x, d_hat});
    benchmark::DoNotOptimize(u);
    ++k;
  }
}

void BuiltinDobcLaw(benchmark::State& state) {
  run_law(state, sdk::builtin_controllers(), scenario("scenarios/a4d/dobc.yaml"), "dobc");
}
BENCHMARK(BuiltinDobcLaw);

void PythonDobcLaw(benchmark::State& state) {
  const auto& s = scenario("examples/python_law/a4d_python.yaml");
  const auto& c = s.controller("py");
  run_law(state, {python::load_python_controller(c.component.substr(std::string("python:").size()))}, s, "py");
}
BENCHMARK(PythonDobcLaw);

void run_observer(benchmark::State& state, const std::vector<sdk::ObserverComponent>& catalog, const config::Scenario& s,
                  const std::string& name) {
  auto observer = sdk::make_observer(catalog, s, s.observer(name));
  const Eigen::VectorXd x = s.plant.x0, y = s.plant.model.C0 * s.plant.x0, u = Eigen::VectorXd::Constant(1, 0.3);
  std::uint64_t k = 0;
  for (auto _ : state) {
    auto v = observer->update({k, s.time.time_of(k), x, y, u});
    benchmark::DoNotOptimize(v);
    ++k;
  }
}

void BuiltinObserver13(benchmark::State& state) {
  run_observer(state, sdk::builtin_observers(), scenario("scenarios/a4d/dobc.yaml"), "dob");
}
BENCHMARK(BuiltinObserver13);

void PythonObserver13(benchmark::State& state) {
  const auto& s = scenario("examples/python_observer/a4d_python_observer.yaml");
  const auto& o = s.observer("pydob");
  run_observer(state, {python::load_python_observer(o.component.substr(std::string("python:").size()))}, s, "pydob");
}
BENCHMARK(PythonObserver13);
}  // namespace

int main(int argc, char** argv) {
  pybind11::scoped_interpreter interpreter;
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
