// dobcsim-sweep: many runs of the same scenarios with some keys varied (a grid, a seeded random sample), on this
// machine or as a Slurm job array; one results table, a summary per scenario and plots. docs/sweeps.md.
#include "dobcsim/util/exit_codes.h"
#include "dobcsim/config/config_node.h"
#include "dobcsim/sweep/executor.h"
#include "dobcsim/sweep/results.h"
#include "dobcsim/sweep/spec.h"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cstdio>
#include <thread>

namespace fs = std::filesystem;
using namespace dobcsim;

namespace {

fs::path self_dir() {
  std::error_code ec;
  const auto exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path(".") : exe.parent_path();
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dobcsim-sweep: run a scenario sweep (docs/sweeps.md) and summarise it.\n\n"
               "Example: dobcsim-sweep scenarios/sweeps/a4d_uncertainty.yaml --out out/sweep --jobs 2"};
  fs::path file, out, bin_dir = self_dir();
  std::string executor = "local", slice_text, worst_metric = "x1.peak", component_path;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int domain = 200;
  bool gather_only = false, no_gather = false, keep = false, no_plots = false, quiet = false, list = false;
  sweep::SlurmOptions slurm;
  app.add_option("sweep", file, "Sweep file (YAML)")->required()->check(CLI::ExistingFile);
  app.add_option("-o,--out", out, "Output folder (default: ./dobcsim-sweep/<name>)");
  app.add_option("-j,--jobs", jobs, "Runs at a time (default: the number of cores)")->check(CLI::Range(1, 1024));
  app.add_option("--executor", executor, "local (this machine) or slurm (a job array and a gather job)")
      ->check(CLI::IsMember({"local", "slurm"}));
  app.add_option("--slice", slice_text, "I/N: run only the cases whose index is I mod N (what a Slurm array task does)");
  app.add_flag("--gather", gather_only, "Run nothing: gather the results of the runs done so far (cases without results are 'missing')");
  app.add_flag("--no-gather", no_gather, "Run the cases, do not write the results (a Slurm array task)");
  app.add_option("-d,--domain", domain, "First DDS domain id of distributed runs (one per job)")->check(CLI::Range(0, 232));
  app.add_option("--bin-dir", bin_dir, "Folder of dobcsim-run and dobcsim-plot (default: beside dobcsim-sweep)");
  app.add_option("--component-path", component_path, "Passed to each dobcsim-run: where user components are");
  std::vector<std::string> include_dirs;
  app.add_option("--include-path", include_dirs, config::kIncludePathHelp)->type_name("DIR");
  app.add_flag("--keep-recordings", keep, "Keep each run's recording.csv (about 5 MB for the A4D 20 s case)");
  app.add_option("--worst-metric", worst_metric, "The metric whose worst case is run again with plots (default x1.peak)");
  app.add_flag("--no-plots", no_plots, "No plots, and no re-run of the worst cases");
  app.add_flag("--list", list, "Print the cases and their varied values, run nothing");
  app.add_flag("-q,--quiet", quiet, "No progress line");
  app.add_option("--partition", slurm.partition, "Slurm partition (default: the cluster's default)");
  app.add_option("--time", slurm.time, "Slurm time limit of each array task (default 01:00:00)");
  app.add_option("--tasks", slurm.tasks, "Slurm array tasks (default 4)")->check(CLI::Range(1, 100000));
  app.add_option("--cpus-per-task", slurm.cpus_per_task, "CPUs of each array task; its runs at a time (default 1)")->check(CLI::Range(1, 1024));
  app.add_flag("--wait", slurm.wait, "Wait until the Slurm gather job has finished; exit with its code");
  app.add_option("--sbatch", slurm.sbatch, "The sbatch command (default: sbatch on PATH)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;  // bad arguments: exit 2, as for a bad scenario
  }

  // The metric's form, before any run (which runs have it is known only after them: gather reports that).
  if (!sweep::is_metric_form(worst_metric)) {
    std::fprintf(stderr, "dobcsim-sweep: --worst-metric '%s': expected SIGNAL.peak, SIGNAL.rms, SIGNAL.peak_all (x1.peak, u1.rms), "
                         "OBSERVER.max_abs_error or LINK.loss_rate / LINK.delay_mean, as in results.csv's columns\n", worst_metric.c_str());
    return kExitBadInput;
  }
  sweep::SweepSpec spec;
  std::vector<sweep::Case> cases;
  try {
    spec = sweep::load_sweep(file, config::IncludePath::standard(include_dirs));
    cases = sweep::expand(spec);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "dobcsim-sweep: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dobcsim-sweep: %s: %s\n", file.c_str(), e.what());
    return kExitBadInput;
  }
  if (list) {
    for (const auto& c : cases) {
      std::printf("%llu %s", static_cast<unsigned long long>(c.index), c.id.c_str());
      for (const auto& s : c.settings) std::printf(" %s=%.17g", s.path.c_str(), s.value);
      for (const auto& s : c.derived) std::printf(" %s=%.17g", s.path.c_str(), s.value);
      std::printf("\n");
    }
    return kExitOk;
  }
  if (out.empty()) out = fs::path("dobcsim-sweep") / spec.name;
  sweep::LocalOptions local;
  local.out = out;
  local.bin_dir = bin_dir;
  local.jobs = jobs;
  local.domain_base = domain;
  local.keep_recordings = keep;
  local.progress = !quiet;
  if (!component_path.empty()) local.run_args = {"--component-path", component_path};
  if (!slice_text.empty()) {
    const auto slash = slice_text.find('/');
    try {
      if (slash == std::string::npos) throw std::invalid_argument("no '/'");
      std::size_t used = 0;
      local.slice = std::stoull(slice_text.substr(0, slash), &used);
      if (used != slash) throw std::invalid_argument("I");
      local.slices = std::stoull(slice_text.substr(slash + 1), &used);
      if (used != slice_text.size() - slash - 1 || local.slices == 0 || local.slice >= local.slices) throw std::invalid_argument("N");
    } catch (const std::exception&) {
      std::fprintf(stderr, "dobcsim-sweep: --slice '%s': expected I/N with 0 ≤ I < N (e.g. 3/8)\n", slice_text.c_str());
      return kExitBadInput;
    }
  }
  try {
    fs::create_directories(out);
    if (executor == "slurm") {
      std::vector<std::string> forward = {"--bin-dir", fs::absolute(bin_dir).string()};
      if (keep) forward.push_back("--keep-recordings");
      if (no_plots) forward.push_back("--no-plots");
      if (quiet) forward.push_back("-q");
      forward.insert(forward.end(), {"--worst-metric", worst_metric});
      if (!component_path.empty()) forward.insert(forward.end(), {"--component-path", component_path});
      const auto sub = sweep::submit_slurm(spec, self_dir() / "dobcsim-sweep", forward, local, slurm);
      std::fprintf(stderr, "[sweep %s] %zu runs submitted to Slurm: array job %s (%d tasks), gather job %s; results in %s\n",
                   spec.name.c_str(), cases.size(), sub.array_job.c_str(), slurm.tasks, sub.gather_job.c_str(), out.c_str());
      return slurm.wait ? sub.gather_exit : kExitOk;
    }
    bool interrupted = false;
    std::uint64_t failed = 0;
    if (!gather_only) {
      if (!quiet) {
        std::fprintf(stderr, "[sweep %s] %zu runs (%zu scenarios × %llu cases), %s, %d at a time, output %s\n", spec.name.c_str(),
                     cases.size(), spec.scenarios.size(), static_cast<unsigned long long>(spec.cases_per_scenario()),
                     spec.mode == sweep::RunMode::InProcess ? "in-process" : "distributed over Fast DDS", jobs, out.c_str());
      }
      const auto r = sweep::run_local(spec, cases, local);
      interrupted = r.interrupted;
      failed = r.failed;
    }
    if (interrupted) return kExitInterrupted;
    if (no_gather) return failed > 0 ? kExitFailed : kExitOk;
    sweep::GatherOptions g{out, bin_dir, !no_plots, worst_metric, !quiet};
    const auto res = sweep::gather(spec, cases, g);
    for (const auto& p : res.problems) std::fprintf(stderr, "[sweep %s] %s\n", spec.name.c_str(), p.c_str());
    std::fprintf(stderr, "[sweep %s] %s: %llu ok, %llu failed, %llu missing; %s\n", spec.name.c_str(),
                 res.failed + res.missing > 0 ? "INCOMPLETE" : res.problems.empty() ? "OK" : "DONE WITH PROBLEMS (above)", static_cast<unsigned long long>(res.ok),
                 static_cast<unsigned long long>(res.failed), static_cast<unsigned long long>(res.missing),
                 (out / "summary.md").c_str());
    return res.failed + res.missing == 0 && res.problems.empty() ? kExitOk : kExitFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dobcsim-sweep: %s\n", e.what());
    return kExitFailed;
  }
}
