// dobcsim-reference: the independent continuous-time check (record::simulate_reference) of a scenario's loop,
// and its comparison with a run's metrics.json: prints a markdown table of every peak and RMS figure with the
// relative difference, and exits 1 if any differs by more than --tolerance.
#include "dobcsim/util/exit_codes.h"
#include "dobcsim/config/scenario.h"
#include "dobcsim/record/reference.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>

using namespace dobcsim;

int main(int argc, char** argv) {
  CLI::App app{"dobcsim-reference: continuous-time reference of a scenario's closed loop (CVODE, tight tolerance, one "
               "process, no sampled-data code), compared with a run's metrics"};
  std::string scenario_file, controller, metrics_file;
  std::vector<std::string> include_dirs;
  double tolerance = 0.05, rtol = 1e-12;
  app.add_option("scenario", scenario_file, "Scenario file")->required()->check(CLI::ExistingFile);
  app.add_option("--include-path", include_dirs, config::kIncludePathHelp)->type_name("DIR");
  app.add_option("-c,--controller", controller, "Controller whose loop to simulate (default: the scenario's first)");
  app.add_option("-m,--metrics", metrics_file, "A run's metrics.json to compare with")->check(CLI::ExistingFile);
  app.add_option("--tolerance", tolerance, "Largest accepted relative difference of a peak or RMS figure")->check(CLI::PositiveNumber);
  app.add_option("--rtol", rtol, "CVODE relative tolerance of the reference")->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;  // bad arguments: exit 2, as for a bad scenario
  }
  try {
    const auto s = config::load_scenario(scenario_file, config::IncludePath::standard(include_dirs));
    if (controller.empty()) controller = s.controllers.front().name;
    const auto ref = record::compute_metrics(record::simulate_reference(s, controller, {rtol, rtol / 10}), s.time.duration,
                                             s.metrics.window_start, s.metrics.estimate_window);
    nlohmann::json got;
    if (!metrics_file.empty()) got = nlohmann::json::parse(std::ifstream(metrics_file));
    std::printf("%s, controller '%s': peak and RMS over [%g, %g] s\n\n", s.name.c_str(), controller.c_str(),
                s.metrics.window_start, s.time.duration);
    std::printf("| figure | reference | run | difference |\n|---|---|---|---|\n");
    double worst = 0.0;
    auto row = [&](const std::string& name, double r, const nlohmann::json* g) {
      if (g == nullptr) {
        std::printf("| %s | %.6g | | |\n", name.c_str(), r);
        return;
      }
      const double v = *g;
      const double rel = std::abs(v - r) / std::max(std::abs(r), 1e-300);
      worst = std::max(worst, rel);
      std::printf("| %s | %.6g | %.6g | %+.2f %% |\n", name.c_str(), r, v, 100.0 * (v - r) / r);
    };
    for (std::size_t i = 0; i < ref.states.size(); ++i) {
      const std::string x = "x" + std::to_string(i + 1);
      row("peak abs(" + x + ")", ref.states[i].peak_abs, got.is_null() ? nullptr : &got["states"][i]["peak_abs"]);
      row("RMS " + x, ref.states[i].rms, got.is_null() ? nullptr : &got["states"][i]["rms"]);
    }
    for (const auto& [obs, e] : ref.max_estimate_error) {
      const nlohmann::json* g = got.is_null() ? nullptr : &got["estimates"][obs]["max_abs_error"];
      std::printf("| max abs(d - d_hat) '%s' over [%g, %g] s | %.4g | %s | (not compared) |\n", obs.c_str(),
                  ref.estimate_window_start, s.time.duration, e, g ? std::to_string(double(*g)).c_str() : "");
    }
    if (!got.is_null()) {
      std::printf("\nlargest relative difference: %.2f %% (tolerance %.2f %%)\n", 100 * worst, 100 * tolerance);
      return worst <= tolerance ? 0 : 1;
    }
    return kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dobcsim-reference: %s\n", e.what());
    return kExitBadInput;
  }
}
