#pragma once
// Opt-in timing (dobcsim-run --timing, run.timing: on): the compute time per step of each component, kept apart from
// the deterministic outputs. A component measures, with std::chrono::steady_clock, only its own compute of a step
// (the plant's integrator step, the observer's update, the control law, the disturbance source's segment), never
// the wait for a message, and keeps the figures online in a StepTiming: fixed size, whatever the run's length.
// When it ends it writes them to <out>/timing/<name>.json (timing_component_json); the runner merges those files
// into <out>/timing.json (timing_json). Nothing here reads a clock: the samples are given.
//
// The quantiles come from a histogram of fixed buckets: per octave [2^e, 2^(e+1)) of seconds, kSubBuckets buckets of
// equal width, for 2^kMinExponent s (0.93 ns) ≤ v < 2^kMaxExponent s (1024 s). A quantile is the middle of the bucket
// that holds the nearest-rank sample, clamped to [min, max]: within kRelativeResolution (1/128 = 0.78 %) of the exact
// nearest-rank quantile of the samples. Below the range (and 0) it is the min, above it the max; count, total,
// mean, min and max are exact (total and mean up to the rounding of a sum of doubles).
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace dobcsim::record {

class StepTiming {
 public:
  static constexpr int kSubBuckets = 64;     ///< per octave
  static constexpr int kMinExponent = -30;   ///< 2^-30 s ≈ 0.93 ns: the lowest bucket's lower edge
  static constexpr int kMaxExponent = 10;    ///< 2^10 s: the highest bucket's upper edge
  static constexpr double kRelativeResolution = 1.0 / (2.0 * kSubBuckets);  ///< of a quantile, see above
  static constexpr std::size_t kBuckets = static_cast<std::size_t>((kMaxExponent - kMinExponent) * kSubBuckets);

  /// One step's compute time [s]; a negative or NaN value counts as 0.
  void add(double seconds);
  /// Another accumulator's samples, as if they had been added here (the same component run twice).
  void merge(const StepTiming& other);

  std::uint64_t count() const { return count_; }
  double total() const { return total_; }             ///< [s]
  double mean() const;                                ///< [s]; 0 without samples
  double min() const { return count_ ? min_ : 0.0; }  ///< [s]
  double max() const { return count_ ? max_ : 0.0; }  ///< [s]
  /// The nearest-rank q-quantile (0 < q ≤ 1: the smallest sample with at least ⌈q·count⌉ samples ≤ it), estimated
  /// within kRelativeResolution; 0 without samples. Throws std::invalid_argument for q outside (0, 1].
  double quantile(double q) const;

  /// The bucket of `seconds` (0: below the range, kBuckets + 1: above it) and the edges [lo, hi) of bucket i.
  static std::size_t bucket_of(double seconds);
  static double bucket_low(std::size_t i);
  static double bucket_high(std::size_t i);

 private:
  std::array<std::uint64_t, kBuckets + 2> buckets_{};
  std::uint64_t count_ = 0;
  double total_ = 0.0;
  double min_ = 0.0;
  double max_ = 0.0;
};

/// One component's figures, as its timing/<name>.json and timing.json hold them.
struct TimingSummary {
  std::string name;
  std::string role;      ///< plant | observer | controller | disturbance
  std::string measures;  ///< what one step's time is, in words
  std::uint64_t steps = 0;
  double mean = 0.0, p50 = 0.0, p99 = 0.0, min = 0.0, max = 0.0, total = 0.0;  ///< [s]
};

TimingSummary summarize(const std::string& name, const std::string& role, const std::string& measures, const StepTiming& t);

/// What one step's time is for a role ("plant" …): the words of timing.json's `measures`.
std::string timing_measures(const std::string& role);

/// A component's timing/<name>.json: {"name", "role", "measures", "steps", "mean", "p50", "p99", "min", "max", "total"}
/// (seconds; the figures are null when steps is 0).
std::string timing_component_json(const TimingSummary& t);
/// Reads what timing_component_json wrote; throws std::invalid_argument naming what is wrong.
TimingSummary parse_timing_component(const std::string& json);

/// timing.json: {"clock": "steady", "units": "s", "quantiles": {...}, "components": {NAME: {role, measures, steps,
/// mean, p50, p99, min, max, total}, ...} in the order given, "missing": [names of components launched that left no
/// figures (killed, or died)]}.
std::string timing_json(const std::vector<TimingSummary>& components, const std::vector<std::string>& missing);

/// The run folder's layout: <out>/timing (the components' files) and, in it, <name>.json.
std::filesystem::path timing_folder(const std::filesystem::path& out_dir);
std::filesystem::path timing_file(const std::filesystem::path& folder, const std::string& component);

}  // namespace dobcsim::record
