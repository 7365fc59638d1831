// The cost per step of a control law written in Python (examples/python_law/saturated_dobc.py through
// dobcsim-py-controller's adapter) against the same law built in (C++), on the A4D DOBC data: one update, as
// the controller service calls it. Run: build/bin/dobcsim-bench-python (the ratio is Python / C++ time).
#include "dobcsim/config/scenario.h"
#include "dobcsim/sdk/controller.h"
#include "python_law.h"

#include <benchmark/benchmark.h>
#include <pybind11/embed.h>

namespace {
using namespace dobcsim;

const config::Scenario& scenario(const std::string& file) {
  static std::map<std::string, config::Scenario> cache;
  auto it = cache.find(file);
  if (it == cache.end()) it = cache.emplace(file, config::load_scenario(std::string(DOBCSIM_SOURCE_DIR) + "/" + file)).first;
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
}  // namespace

int main(int argc, char** argv) {
  pybind11::scoped_interpreter interpreter;
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
