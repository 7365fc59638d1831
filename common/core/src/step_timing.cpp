#include "dobcsim/record/step_timing.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dobcsim::record {
namespace {
constexpr double kLowest = 0x1p-30;  // 2^kMinExponent
constexpr double kHighest = 0x1p10;  // 2^kMaxExponent
static_assert(StepTiming::kMinExponent == -30 && StepTiming::kMaxExponent == 10, "kLowest and kHighest follow them");
}  // namespace

std::size_t StepTiming::bucket_of(double seconds) {
  if (!(seconds >= kLowest)) return 0;  // below the range, 0, NaN
  if (seconds >= kHighest) return kBuckets + 1;
  int e = 0;
  const double m = std::frexp(seconds, &e);  // seconds = m 2^e, m in [0.5, 1): octave 2^(e−1), mantissa 2m in [1, 2)
  // 2m − 1 and its product with kSubBuckets are exact in binary floating point: no sample lands in a neighbour.
  const auto j = static_cast<std::size_t>((2.0 * m - 1.0) * kSubBuckets);
  return static_cast<std::size_t>(e - 1 - kMinExponent) * kSubBuckets + std::min<std::size_t>(j, kSubBuckets - 1) + 1;
}

double StepTiming::bucket_low(std::size_t i) {
  if (i == 0) return 0.0;
  if (i > kBuckets) return kHighest;
  const std::size_t b = i - 1;
  const int octave = static_cast<int>(b / kSubBuckets) + kMinExponent;
  return std::ldexp(1.0 + static_cast<double>(b % kSubBuckets) / kSubBuckets, octave);
}

double StepTiming::bucket_high(std::size_t i) {
  if (i == 0) return kLowest;
  if (i > kBuckets) return std::numeric_limits<double>::infinity();
  const std::size_t b = i - 1;
  const int octave = static_cast<int>(b / kSubBuckets) + kMinExponent;
  return std::ldexp(1.0 + static_cast<double>(b % kSubBuckets + 1) / kSubBuckets, octave);
}

void StepTiming::add(double seconds) {
  if (!(seconds > 0.0)) seconds = 0.0;  // a clock cannot go back; NaN is nothing
  ++buckets_[bucket_of(seconds)];
  if (count_ == 0) {
    min_ = max_ = seconds;
  } else {
    min_ = std::min(min_, seconds);
    max_ = std::max(max_, seconds);
  }
  ++count_;
  total_ += seconds;
}

void StepTiming::merge(const StepTiming& other) {
  if (other.count_ == 0) return;
  for (std::size_t i = 0; i < buckets_.size(); ++i) buckets_[i] += other.buckets_[i];
  min_ = count_ == 0 ? other.min_ : std::min(min_, other.min_);
  max_ = count_ == 0 ? other.max_ : std::max(max_, other.max_);
  count_ += other.count_;
  total_ += other.total_;
}

double StepTiming::mean() const { return count_ == 0 ? 0.0 : total_ / static_cast<double>(count_); }

double StepTiming::quantile(double q) const {
  if (!(q > 0.0 && q <= 1.0)) throw std::invalid_argument("a quantile's q is in (0, 1], got " + std::to_string(q));
  if (count_ == 0) return 0.0;
  // ⌈q n⌉, with q n a hair below a whole number (0.99 × 100 in binary) taken as that number.
  const double qn = q * static_cast<double>(count_);
  const auto rank = std::clamp<std::uint64_t>(static_cast<std::uint64_t>(std::ceil(qn - 1e-9 * qn)), 1, count_);
  std::uint64_t seen = 0;
  std::size_t i = 0;
  for (; i < buckets_.size(); ++i) {
    seen += buckets_[i];
    if (seen >= rank) break;
  }
  if (i == 0) return min_;
  if (i > kBuckets) return max_;
  return std::clamp(0.5 * (bucket_low(i) + bucket_high(i)), min_, max_);
}

TimingSummary summarize(const std::string& name, const std::string& role, const std::string& measures, const StepTiming& t) {
  TimingSummary s;
  s.name = name;
  s.role = role;
  s.measures = measures;
  s.steps = t.count();
  if (s.steps > 0) {
    s.mean = t.mean();
    s.p50 = t.quantile(0.50);
    s.p99 = t.quantile(0.99);
    s.min = t.min();
    s.max = t.max();
  }
  s.total = t.total();
  return s;
}

std::string timing_measures(const std::string& role) {
  if (role == "plant") return "the integrator's step over [t_k, t_k+1] (the plant's model or FMU), one per interval";
  if (role == "observer") return "the observer's update (or prediction) of one sample";
  if (role == "controller") return "the control law's u_k for one sample (a Python law's call included)";
  if (role == "disturbance") return "the disturbance source's segment of one sample";
  return "one step's compute";
}

namespace {
// The figures of one component; `name` first if asked (its own file).
nlohmann::ordered_json figures(const TimingSummary& t, bool with_name = false) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  if (with_name) j["name"] = t.name;
  j["role"] = t.role;
  j["measures"] = t.measures;
  j["steps"] = t.steps;
  const auto v = [&](double x) { return t.steps > 0 ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr); };
  j["mean"] = v(t.mean);
  j["p50"] = v(t.p50);
  j["p99"] = v(t.p99);
  j["min"] = v(t.min);
  j["max"] = v(t.max);
  j["total"] = t.total;
  return j;
}
}  // namespace

std::string timing_component_json(const TimingSummary& t) {
  return figures(t, true).dump(2) + "\n";
}

TimingSummary parse_timing_component(const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("not JSON: ") + e.what());
  }
  const auto string = [&](const char* key) {
    if (!j.is_object() || !j.contains(key) || !j[key].is_string()) throw std::invalid_argument(std::string("no text `") + key + "`");
    return j[key].get<std::string>();
  };
  TimingSummary t;
  t.name = string("name");
  t.role = string("role");
  t.measures = string("measures");
  if (!j.contains("steps") || !j["steps"].is_number_unsigned()) throw std::invalid_argument("no whole number `steps`");
  t.steps = j["steps"].get<std::uint64_t>();
  const auto number = [&](const char* key, double& out) {
    if (!j.contains(key)) throw std::invalid_argument(std::string("no `") + key + "`");
    if (j[key].is_null() && t.steps == 0) return;
    if (!j[key].is_number() || !std::isfinite(j[key].get<double>()) || j[key].get<double>() < 0) {
      throw std::invalid_argument(std::string("`") + key + "` is not a finite number ≥ 0");
    }
    out = j[key].get<double>();
  };
  number("mean", t.mean);
  number("p50", t.p50);
  number("p99", t.p99);
  number("min", t.min);
  number("max", t.max);
  number("total", t.total);
  return t;
}

std::string timing_json(const std::vector<TimingSummary>& components, const std::vector<std::string>& missing) {
  nlohmann::ordered_json j;
  j["clock"] = "steady";
  j["units"] = "s";
  j["quantiles"] = {{"method", "nearest rank, from a histogram of " + std::to_string(StepTiming::kSubBuckets) +
                                   " buckets per octave"},
                    {"relative_resolution", StepTiming::kRelativeResolution}};
  nlohmann::ordered_json c = nlohmann::ordered_json::object();
  for (const auto& t : components) c[t.name] = figures(t);
  j["components"] = c;
  j["missing"] = missing;
  return j.dump(2) + "\n";
}

std::filesystem::path timing_folder(const std::filesystem::path& out_dir) { return out_dir / "timing"; }

std::filesystem::path timing_file(const std::filesystem::path& folder, const std::string& component) {
  return folder / (component + ".json");
}

}  // namespace dobcsim::record
