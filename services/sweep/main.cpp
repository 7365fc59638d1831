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

// The command line (dobcsim-sweep --help).
struct Cli {
  fs::path file, out, bin_dir = self_dir();
  std::string executor = "local", slice_text, worst_metric = "x1.peak", component_path;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int domain = 200;
  bool gather_only = false, no_gather = false, keep = false, no_plots = false, quiet = false, list = false;
  bool process_per_run = false;
  std::vector<std::string> include_dirs;
  sweep::SlurmOptions slurm;
};

void declare_options(CLI::App& app, Cli& o) {
  app.add_option("sweep", o.file, "Sweep file (YAML)")->required()->check(CLI::ExistingFile);
  app.add_option("-o,--out", o.out, "Output folder (default: ./dobcsim-sweep/<name>)");
  app.add_option("-j,--jobs", o.jobs, "Runs at a time (default: the number of cores)")->check(CLI::Range(1, 1024));
  app.add_option("--executor", o.executor, "local (this machine) or slurm (a job array and a gather job)")
      ->check(CLI::IsMember({"local", "slurm"}));
  app.add_option("--slice", o.slice_text, "I/N: run only the cases whose index is I mod N (what a Slurm array task does)");
  app.add_flag("--gather", o.gather_only, "Run nothing: gather the results of the runs done so far (cases without results are 'missing')");
  app.add_flag("--no-gather", o.no_gather, "Run the cases, do not write the results (a Slurm array task)");
  app.add_option("-d,--domain", o.domain, "First DDS domain id of distributed runs (one per job)")->check(CLI::Range(0, 232));
  app.add_option("--bin-dir", o.bin_dir, "Folder of dobcsim-run and dobcsim-plot (default: beside dobcsim-sweep)");
  app.add_option("--component-path", o.component_path, "Passed to each dobcsim-run: where user components are");
  app.add_option("--include-path", o.include_dirs, config::kIncludePathHelp)->type_name("DIR");
  app.add_flag("--keep-recordings", o.keep, "Keep each run's recording.csv (about 5 MB for the A4D 20 s case); without it "
                                            "the runs write none, their metrics computed as the rows are joined");
  app.add_flag("--process-per-run", o.process_per_run, "In-process sweeps: start a dobcsim-run for each case instead of "
                                                       "--jobs workers that run one case after another (slower; the "
                                                       "same results)");
  app.add_option("--worst-metric", o.worst_metric, "The metric whose worst case is run again with plots (default x1.peak)");
  app.add_flag("--no-plots", o.no_plots, "No plots, and no re-run of the worst cases");
  app.add_flag("--list", o.list, "Print the cases and their varied values, run nothing");
  app.add_flag("-q,--quiet", o.quiet, "No progress line");
  app.add_option("--partition", o.slurm.partition, "Slurm partition (default: the cluster's default)");
  app.add_option("--time", o.slurm.time, "Slurm time limit of each array task (default 01:00:00)");
  app.add_option("--tasks", o.slurm.tasks, "Slurm array tasks (default 4)")->check(CLI::Range(1, 100000));
  app.add_option("--cpus-per-task", o.slurm.cpus_per_task, "CPUs of each array task; its runs at a time (default 1)")->check(CLI::Range(1, 1024));
  app.add_flag("--wait", o.slurm.wait, "Wait until the Slurm gather job has finished; exit with its code");
  app.add_option("--sbatch", o.slurm.sbatch, "The sbatch command (default: sbatch on PATH)");
}

// --slice I/N into `local`; false (said) if it is not I/N with 0 ≤ I < N.
bool parse_slice(const std::string& text, sweep::LocalOptions& local) {
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no '/'");
    std::size_t used = 0;
    local.slice = std::stoull(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("I");
    local.slices = std::stoull(text.substr(slash + 1), &used);
    if (used != text.size() - slash - 1 || local.slices == 0 || local.slice >= local.slices) throw std::invalid_argument("N");
  } catch (const std::exception&) {
    std::fprintf(stderr, "dobcsim-sweep: --slice '%s': expected I/N with 0 ≤ I < N (e.g. 3/8)\n", text.c_str());
    return false;
  }
  return true;
}

void list_cases(const std::vector<sweep::Case>& cases) {
  for (const auto& c : cases) {
    std::printf("%llu %s", static_cast<unsigned long long>(c.index), c.id.c_str());
    for (const auto& s : c.settings) std::printf(" %s=%.17g", s.path.c_str(), s.value);
    for (const auto& s : c.derived) std::printf(" %s=%.17g", s.path.c_str(), s.value);
    std::printf("\n");
  }
}

// A job array whose tasks run this program on slices, and a gather job after them.
int submit(const Cli& o, const sweep::SweepSpec& spec, std::size_t cases, sweep::LocalOptions& local) {
  std::vector<std::string> forward = {"--bin-dir", fs::absolute(o.bin_dir).string()};
  if (o.keep) forward.push_back("--keep-recordings");
  if (o.process_per_run) forward.push_back("--process-per-run");
  if (o.no_plots) forward.push_back("--no-plots");
  if (o.quiet) forward.push_back("-q");
  forward.insert(forward.end(), {"--worst-metric", o.worst_metric});
  if (!o.component_path.empty()) forward.insert(forward.end(), {"--component-path", o.component_path});
  const auto sub = sweep::submit_slurm(spec, self_dir() / "dobcsim-sweep", forward, local, o.slurm);
  std::fprintf(stderr, "[sweep %s] %zu runs submitted to Slurm: array job %s (%d tasks), gather job %s; results in %s\n",
               spec.name.c_str(), cases, sub.array_job.c_str(), o.slurm.tasks, sub.gather_job.c_str(), o.out.c_str());
  return o.slurm.wait ? sub.gather_exit : kExitOk;
}

// The cases on this machine (unless --gather), then the results, the summary and the worst cases' plots (unless
// --no-gather). Returns the exit code.
int run_and_gather(const Cli& o, const sweep::SweepSpec& spec, const std::vector<sweep::Case>& cases, const sweep::LocalOptions& local) {
  if (!o.gather_only) {
    if (!o.quiet) {
      std::fprintf(stderr, "[sweep %s] %zu runs (%zu scenarios × %llu cases), %s, %d at a time, output %s\n", spec.name.c_str(),
                   cases.size(), spec.scenarios.size(), static_cast<unsigned long long>(spec.cases_per_scenario()),
                   spec.mode == sweep::RunMode::InProcess ? "in-process" : "distributed over Fast DDS", o.jobs, o.out.c_str());
    }
    const auto r = sweep::run_local(spec, cases, local);
    if (r.interrupted) return kExitInterrupted;
    if (o.no_gather) return r.failed > 0 ? kExitFailed : kExitOk;
  } else if (o.no_gather) {
    return kExitOk;
  }
  sweep::GatherOptions g{o.out, o.bin_dir, !o.no_plots, o.worst_metric, !o.quiet};
  const auto res = sweep::gather(spec, cases, g);
  for (const auto& p : res.problems) std::fprintf(stderr, "[sweep %s] %s\n", spec.name.c_str(), p.c_str());
  std::fprintf(stderr, "[sweep %s] %s: %llu ok, %llu failed, %llu missing; %s\n", spec.name.c_str(),
               res.failed + res.missing > 0 ? "INCOMPLETE" : res.problems.empty() ? "OK" : "DONE WITH PROBLEMS (above)",
               static_cast<unsigned long long>(res.ok), static_cast<unsigned long long>(res.failed),
               static_cast<unsigned long long>(res.missing), (o.out / "summary.md").c_str());
  return res.failed + res.missing == 0 && res.problems.empty() ? kExitOk : kExitFailed;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dobcsim-sweep: run a scenario sweep (docs/sweeps.md) and summarise it.\n\n"
               "Example: dobcsim-sweep scenarios/sweeps/a4d_uncertainty.yaml --out out/sweep --jobs 2"};
  Cli o;
  declare_options(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;  // bad arguments: exit 2, as for a bad scenario
  }
  // The metric's form, before any run (which runs have it is known only after them: gather reports that).
  if (!sweep::is_metric_form(o.worst_metric)) {
    std::fprintf(stderr, "dobcsim-sweep: --worst-metric '%s': expected SIGNAL.peak, SIGNAL.rms, SIGNAL.peak_all (x1.peak, u1.rms), "
                         "OBSERVER.max_abs_error or LINK.loss_rate / LINK.delay_mean, as in results.csv's columns\n", o.worst_metric.c_str());
    return kExitBadInput;
  }
  sweep::SweepSpec spec;
  std::vector<sweep::Case> cases;
  try {
    spec = sweep::load_sweep(o.file, config::IncludePath::standard(o.include_dirs));
    cases = sweep::expand(spec);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "dobcsim-sweep: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dobcsim-sweep: %s: %s\n", o.file.c_str(), e.what());
    return kExitBadInput;
  }
  if (o.list) {
    list_cases(cases);
    return kExitOk;
  }
  if (o.out.empty()) o.out = fs::path("dobcsim-sweep") / spec.name;
  sweep::LocalOptions local;
  local.out = o.out;
  local.bin_dir = o.bin_dir;
  local.jobs = o.jobs;
  local.domain_base = o.domain;
  local.keep_recordings = o.keep;
  local.process_per_run = o.process_per_run;
  local.progress = !o.quiet;
  if (!o.component_path.empty()) local.run_args = {"--component-path", o.component_path};
  if (!o.slice_text.empty() && !parse_slice(o.slice_text, local)) return kExitBadInput;
  try {
    fs::create_directories(o.out);
    return o.executor == "slurm" ? submit(o, spec, cases.size(), local) : run_and_gather(o, spec, cases, local);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dobcsim-sweep: %s\n", e.what());
    return kExitFailed;
  }
}
