#pragma once
// What a sweep found: one row per case (its varied values and every metric of its run), and per scenario the
// statistics of each metric over its cases.
//
// results.csv   case, scenario, point, sample, status, each varied key, each metric (metrics.json flattened:
//               x1.peak, x1.rms, x1.peak_all, … u1.rms, dob.max_abs_error). status is ok, failed or missing (not
//               run, e.g. a Slurm task that died); their metrics are empty. No wall-clock figure is in it, so the
//               same sweep gives the same bytes on any executor.
// summary.csv   scenario, metric, n, mean, std, min, q05, q50, q95, max, worst_case (the case of the max)
// summary.md    the same for the peak and RMS of the states, the paired comparison of the first scenario with
//               each other one (in how many cases it is better), and the failed and missing cases.
#include "dobcsim/sweep/spec.h"

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dobcsim::sweep {

struct CaseResult {
  enum class Status { Ok, Failed, Missing } status = Status::Missing;
  std::string verdict;                                  ///< run.json's, or why there is none
  std::vector<std::pair<std::string, double>> metrics;  ///< flattened metrics.json, in its order
  std::optional<double> metric(const std::string& name) const;
};

std::string_view status_name(CaseResult::Status s);

/// Flattens a metrics.json document (text) into named numbers. Throws std::runtime_error if it is malformed.
std::vector<std::pair<std::string, double>> flatten_metrics(const std::string& metrics_json);

/// The result of a case from its run folder (run.json, metrics.json); Missing if it has no run.json.
CaseResult read_case_result(const std::filesystem::path& run_dir);

struct MetricSummary {
  std::string scenario, metric;
  std::size_t n = 0;
  double mean = 0, std = 0, min = 0, q05 = 0, q50 = 0, q95 = 0, max = 0;
  std::string worst_case;  ///< the case id with the max
};

/// Quantile q ∈ [0, 1] of sorted values by linear interpolation between order statistics (Hyndman–Fan type 7).
double quantile(const std::vector<double>& sorted, double q);

/// Per scenario and metric, over the ok cases.
std::vector<MetricSummary> summarize(const SweepSpec& spec, const std::vector<Case>& cases, const std::vector<CaseResult>& results);

std::string results_csv(const SweepSpec& spec, const std::vector<Case>& cases, const std::vector<CaseResult>& results);
std::string summary_csv(const std::vector<MetricSummary>& summary);
std::string summary_md(const SweepSpec& spec, const std::vector<Case>& cases, const std::vector<CaseResult>& results,
                       const std::vector<MetricSummary>& summary);

}  // namespace dobcsim::sweep
