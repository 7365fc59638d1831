#pragma once
// Running a sweep's cases and gathering what they found.
//
// Folder OUT:
//   cases/<scenario>/<point>-<sample>.yaml   the scenario of each case (sweep::case_scenario)
//   runs/<scenario>/<point>-<sample>/        dobcsim-run's output (run.json, metrics.json, scenario.yaml, run.log);
//                                            `done` holds the case's scenario text once its run completed, so a
//                                            second invocation skips it (resume) unless the case changed
//   results.csv, summary.csv, summary.md     sweep/results.h; distributions.png, heatmap_<scenario>.png (plots)
//   worst/<scenario>/                        the worst case of each scenario run again with its recording and plots
//
// Local executor: `jobs` runs at a time. In-process sweeps: `jobs` workers (`dobcsim-run --serve --in-process`),
// each running one case after another in its own process, fed through a pipe (a worker that dies is replaced and its
// case counted failed); without keep_recordings the runs write no recording.csv (--no-recording), the metrics being
// computed as the rows are joined. Distributed sweeps, or process_per_run: a dobcsim-run process per case (runs of
// one slot share DDS domain domain_base + slot, and every run has its own run id).
// SIGINT/SIGTERM stop it: running cases are stopped, nothing complete is lost, the next invocation resumes.
// Slurm executor: the same cases as a job array (each task a slice: case i belongs to task i mod tasks), then a
// gather job that runs after all tasks, also when some failed.
#include "dobcsim/sweep/spec.h"

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dobcsim::sweep {

struct LocalOptions {
  std::filesystem::path out;
  std::filesystem::path bin_dir;  ///< where dobcsim-run is
  int jobs = 1;
  int domain_base = 200;  ///< DDS domains domain_base … domain_base + jobs − 1 (distributed mode)
  std::uint64_t slice = 0, slices = 1;  ///< run only cases with index % slices == slice
  bool keep_recordings = false;  ///< else the runs write no recording.csv (process_per_run: removed once read)
  bool process_per_run = false;  ///< in-process sweeps too: a dobcsim-run per case (as before the workers)
  bool progress = true;
  std::vector<std::string> run_args;  ///< passed to every dobcsim-run (e.g. --component-path)
};

struct LocalOutcome {
  std::uint64_t ran = 0, failed = 0, resumed = 0;  ///< of this slice
  bool interrupted = false;
  double wall_seconds = 0;
};

/// Writes every case file of the slice, runs those not done, and returns the counts.
LocalOutcome run_local(const SweepSpec& spec, const std::vector<Case>& cases, const LocalOptions& options);

struct GatherOptions {
  std::filesystem::path out;
  std::filesystem::path bin_dir;
  bool plots = true;
  std::string worst_metric = "x1.peak";  ///< the case with its largest value is run again with plots
  bool progress = true;
};

struct GatherOutcome {
  std::uint64_t ok = 0, failed = 0, missing = 0;
  std::vector<std::filesystem::path> files;  ///< written
  std::vector<std::string> problems;         ///< plots that could not be drawn, worst cases that did not re-run
};

/// Reads every case's results, writes results.csv, summary.csv and summary.md (atomically), then the plots.
GatherOutcome gather(const SweepSpec& spec, const std::vector<Case>& cases, const GatherOptions& options);

struct SlurmOptions {
  std::string sbatch = "sbatch";  ///< the command
  std::string partition;          ///< empty: the cluster's default
  std::string time = "01:00:00";  ///< per array task
  int tasks = 4;                  ///< array tasks
  int cpus_per_task = 1;          ///< also the local jobs in each task
  bool wait = false;              ///< block until the gather job has finished (sbatch --wait)
};

struct SlurmSubmission {
  std::string array_job, gather_job;
  std::filesystem::path array_script, gather_script;
  int gather_exit = 0;  ///< with wait: the gather job's exit code
};

/// Writes OUT/slurm/{array.sh,gather.sh} and submits them. `self` is this dobcsim-sweep executable and
/// `forward` the options each task passes on (mode, bin dir, …). Throws std::runtime_error if sbatch fails.
SlurmSubmission submit_slurm(const SweepSpec& spec, const std::filesystem::path& self, const std::vector<std::string>& forward,
                             const LocalOptions& local, const SlurmOptions& slurm);

/// runs/<id> and cases/<id>.yaml of a case.
std::filesystem::path run_dir(const std::filesystem::path& out, const Case& c);
std::filesystem::path case_file(const std::filesystem::path& out, const Case& c);

}  // namespace dobcsim::sweep
