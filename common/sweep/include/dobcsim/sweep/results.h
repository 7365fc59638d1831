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
//               each other one (in how many cases it is better), where along a grid key one stops having the
//               smaller peaks (median ratio per point crossing 1), and the failed and missing cases.
// by_point.csv  scenario, point, each grid key, metric, runs, n, mean, q05, q50, q95: per grid point, over its draws
// by_point_paired.csv  scenario (the first), other, point, each grid key, metric, pairs, smaller (first's value <
//               the other's), ratio_q05, ratio_q50, ratio_q95 of first / other over the point's pairs
// sweep.json    what was varied: the grid (keys, values, units), the sampled keys, the set keys (expressions)
#include "dobcsim/sweep/spec.h"

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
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

/// The suffixes flatten_metrics gives metric names: SIGNAL.peak, .rms, .peak_all (states and inputs),
/// OBSERVER.max_abs_error, LINK.loss_rate, LINK.delay_mean.
inline constexpr std::string_view kMetricSuffixes[] = {"peak", "rms", "peak_all", "max_abs_error", "loss_rate", "delay_mean"};
/// Whether `name` has the form of a metric name (NAME.suffix with a suffix above); whether a run has it is another matter.
bool is_metric_form(std::string_view name);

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

/// A metric at one grid point of one scenario, over the point's ok runs (its draws).
struct PointSummary {
  std::string scenario, metric;
  std::uint64_t point = 0;
  std::vector<std::optional<double>> grid;  ///< per SweepSpec::grid key; nullopt where the scenario lacks it
  std::size_t runs = 0, n = 0;              ///< cases at the point; of them ok with the metric
  double mean = 0, q05 = 0, q50 = 0, q95 = 0;  ///< NaN when n = 0
};
std::vector<PointSummary> summarize_points(const SweepSpec& spec, const std::vector<Case>& cases, const std::vector<CaseResult>& results);

/// The paired comparison of the first scenario with another at one grid point of the first's grid.
struct PairedPoint {
  std::string scenario, other, metric;
  std::uint64_t point = 0;
  std::vector<std::optional<double>> grid;
  std::size_t pairs = 0, smaller = 0;
  double ratio_q05 = 0, ratio_q50 = 0, ratio_q95 = 0;  ///< of first / other over the pairs with other ≠ 0; NaN if none
};
/// For every metric of the first scenario's results; empty with one scenario.
std::vector<PairedPoint> pair_points(const SweepSpec& spec, const std::vector<Case>& cases, const std::vector<CaseResult>& results);

std::string by_point_csv(const SweepSpec& spec, const std::vector<PointSummary>& points);
std::string by_point_paired_csv(const SweepSpec& spec, const std::vector<PairedPoint>& paired);
std::string sweep_json(const SweepSpec& spec);

/// "Where one stops beating the other": for each grid key with several values, along each line of the grid (the
/// other keys fixed), the runs of points where the median ratio first / other is < 1 (first smaller) or > 1.
/// Markdown lines; for a one-key grid every (other, metric) gets a line, for more keys only lines where it changes.
std::vector<std::string> crossovers(const SweepSpec& spec, const std::vector<PairedPoint>& paired);

std::string results_csv(const SweepSpec& spec, const std::vector<Case>& cases, const std::vector<CaseResult>& results);
std::string summary_csv(const std::vector<MetricSummary>& summary);
std::string summary_md(const SweepSpec& spec, const std::vector<Case>& cases, const std::vector<CaseResult>& results,
                       const std::vector<MetricSummary>& summary);

}  // namespace dobcsim::sweep
