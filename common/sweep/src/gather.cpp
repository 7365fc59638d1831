#include "dobcsim/record/atomic_file.h"
#include "dobcsim/orchestrator/spawn.h"
#include "dobcsim/sweep/executor.h"
#include "dobcsim/sweep/results.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>

namespace dobcsim::sweep {
namespace fs = std::filesystem;

namespace {
// Runs args to completion with its output in `log`; the wait status.
int run_to_end(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = runtime::spawn(args, log);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}
}  // namespace

GatherOutcome gather(const SweepSpec& spec, const std::vector<Case>& cases, const GatherOptions& o) {
  GatherOutcome outcome;
  std::vector<CaseResult> results;
  results.reserve(cases.size());
  for (const auto& c : cases) {
    results.push_back(read_case_result(run_dir(o.out, c)));
    // A run folder without its `done` marker is from a run that did not complete (or from another sweep file).
    if (results.back().status == CaseResult::Status::Ok && !fs::exists(run_dir(o.out, c) / "done")) {
      results.back() = CaseResult{CaseResult::Status::Missing, "the run folder has results but no done marker (interrupted?)", {}};
    }
    switch (results.back().status) {
      case CaseResult::Status::Ok: ++outcome.ok; break;
      case CaseResult::Status::Failed: ++outcome.failed; break;
      case CaseResult::Status::Missing: ++outcome.missing; break;
    }
  }
  const auto summary = summarize(spec, cases, results);
  std::vector<std::pair<const char*, std::string>> files = {{"results.csv", results_csv(spec, cases, results)},
                                                            {"summary.csv", summary_csv(summary)},
                                                            {"summary.md", summary_md(spec, cases, results, summary)},
                                                            {"sweep.json", sweep_json(spec)}};
  if (!spec.grid.empty()) {
    files.emplace_back("by_point.csv", by_point_csv(spec, summarize_points(spec, cases, results)));
    if (spec.scenarios.size() > 1) files.emplace_back("by_point_paired.csv", by_point_paired_csv(spec, pair_points(spec, cases, results)));
  }
  for (const auto& [name, text] : files) {
    record::write_file_atomic(o.out / name, text);
    outcome.files.push_back(o.out / name);
  }
  // A worst metric that no run has (a typo: x9.peak) is a problem to report, not a silent "nothing to rerun".
  if (outcome.ok > 0) {
    bool known = false;
    std::string names;
    for (const auto& m : summary) {
      known = known || m.metric == o.worst_metric;
      if (m.scenario == summary.front().scenario) names += (names.empty() ? "" : ", ") + m.metric;
    }
    if (!known) outcome.problems.push_back("--worst-metric '" + o.worst_metric + "' is no metric of these runs (they have: " + names + ")");
  }
  if (!o.plots) return outcome;
  // The worst case of each scenario again, with its recording and plots (the lockstep makes it the same run).
  for (const auto& m : summary) {
    if (m.metric != o.worst_metric) continue;
    const Case* worst = nullptr;
    for (const auto& c : cases) worst = c.id == m.worst_case ? &c : worst;
    if (worst == nullptr) continue;
    const auto dir = o.out / "worst" / m.scenario;
    fs::create_directories(dir);
    const auto st = run_to_end({(o.bin_dir / "dobcsim-run").string(), case_file(o.out, *worst).string(), "--out", dir.string(),
                                "--in-process", "-q", "--run-id", spec.name.substr(0, 40) + "-worst-" + std::to_string(worst->index)},
                               dir / "run.log");
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
      outcome.problems.push_back("the worst case " + worst->id + " did not run again: " + runtime::describe_wait_status(st) +
                                 " (" + (dir / "run.log").string() + ")");
    } else {
      outcome.files.push_back(dir / "states.png");
    }
  }
  const auto st = run_to_end({(o.bin_dir / "dobcsim-plot").string(), "sweep", o.out.string()}, o.out / "plots.log");
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
    outcome.problems.push_back("dobcsim-plot sweep " + runtime::describe_wait_status(st) + " (" + (o.out / "plots.log").string() + ")");
  } else {
    outcome.files.push_back(o.out / "distributions.png");
  }
  return outcome;
}

}  // namespace dobcsim::sweep
