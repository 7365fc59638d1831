// record::StepTiming, the online statistics of a component's compute time per step (--timing), against closed-form
// answers: exact count, total, mean, min and max; quantiles within the histogram's stated relative resolution of
// the exact nearest-rank quantile; and the files it is written to and read from.
#include "dobcsim/record/step_timing.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace dobcsim::record {
namespace {

// The exact nearest-rank q-quantile: the ⌈q n⌉-th smallest sample (rank given, so no rounding of q n is involved).
double nearest_rank(std::vector<double> v, std::size_t rank) {
  std::sort(v.begin(), v.end());
  return v.at(rank - 1);
}

TEST(StepTiming, CountTotalMeanMinMaxAreExactAndQuantilesWithinTheResolution) {
  StepTiming t;
  std::vector<double> samples;
  for (int i = 1; i <= 100; ++i) samples.push_back(i * 1e-3);  // 1, 2, …, 100 ms, shuffled
  std::shuffle(samples.begin(), samples.end(), std::mt19937(3));
  for (const double s : samples) t.add(s);
  EXPECT_EQ(t.count(), 100u);
  EXPECT_NEAR(t.total(), 5.050, 1e-12);  // Σ i ms = 5050 ms
  EXPECT_NEAR(t.mean(), 0.0505, 1e-14);
  EXPECT_EQ(t.min(), 1e-3);
  EXPECT_EQ(t.max(), 100e-3);
  const double r = StepTiming::kRelativeResolution;
  EXPECT_NEAR(t.quantile(0.50), 50e-3, r * 50e-3);  // ⌈0.5 · 100⌉ = 50th: 50 ms
  EXPECT_NEAR(t.quantile(0.99), 99e-3, r * 99e-3);  // ⌈0.99 · 100⌉ = 99th: 99 ms
  EXPECT_NEAR(t.quantile(0.01), 1e-3, r * 1e-3);
  EXPECT_EQ(t.quantile(1.0), 100e-3);  // the max, clamped exactly
  EXPECT_NEAR(t.quantile(0.505), 51e-3, r * 51e-3);  // ⌈50.5⌉ = 51st
}

TEST(StepTiming, TheStatedResolutionIsOneOver128) { EXPECT_EQ(StepTiming::kRelativeResolution, 1.0 / 128); }

TEST(StepTiming, EqualSamplesGiveThatValueForEveryFigure) {
  StepTiming t;
  for (int i = 0; i < 1000; ++i) t.add(13e-6);
  EXPECT_EQ(t.count(), 1000u);
  EXPECT_EQ(t.min(), 13e-6);
  EXPECT_EQ(t.max(), 13e-6);
  for (const double q : {0.001, 0.5, 0.99, 1.0}) EXPECT_EQ(t.quantile(q), 13e-6) << q;  // clamped to [min, max]
  EXPECT_NEAR(t.mean(), 13e-6, 1e-16);
}

TEST(StepTiming, EveryBucketHoldsItsOwnEdgesAndIsAtMostOneSixtyFourthWide) {
  for (std::size_t i = 1; i <= StepTiming::kBuckets; ++i) {
    const double lo = StepTiming::bucket_low(i), hi = StepTiming::bucket_high(i);
    ASSERT_EQ(StepTiming::bucket_of(lo), i) << i;
    ASSERT_EQ(StepTiming::bucket_of(std::nextafter(hi, 0.0)), i) << i;
    ASSERT_LE(hi / lo - 1.0, 1.0 / StepTiming::kSubBuckets + 1e-15) << i;
    if (i > 1) {
      ASSERT_EQ(StepTiming::bucket_high(i - 1), lo) << i;  // contiguous
    }
  }
  EXPECT_EQ(StepTiming::bucket_low(1), std::ldexp(1.0, StepTiming::kMinExponent));
  EXPECT_EQ(StepTiming::bucket_high(StepTiming::kBuckets), std::ldexp(1.0, StepTiming::kMaxExponent));
  EXPECT_EQ(StepTiming::bucket_of(0.0), 0u);
  EXPECT_EQ(StepTiming::bucket_of(1e-10), 0u);
  EXPECT_EQ(StepTiming::bucket_of(2000.0), StepTiming::kBuckets + 1);
}

// Log-uniform samples over 100 ns … 10 ms (what a law, an observer and an FMU step take): every quantile within
// the resolution of the exact nearest-rank one.
TEST(StepTiming, QuantilesOfARandomSampleAreWithinTheResolutionOfTheExactOnes) {
  std::mt19937_64 rng(20261219);
  std::uniform_real_distribution<double> exponent(-7.0, -2.0);
  std::vector<double> v;
  StepTiming t;
  for (int i = 0; i < 10007; ++i) {
    v.push_back(std::pow(10.0, exponent(rng)));
    t.add(v.back());
  }
  const auto n = v.size();
  for (const auto& [q, rank] : std::vector<std::pair<double, std::size_t>>{
           {0.0001, 2}, {0.1, 1001}, {0.5, 5004}, {0.9, 9007}, {0.99, 9907}, {0.999, 9997}, {1.0, n}}) {
    const double exact = nearest_rank(v, rank);
    EXPECT_LE(std::abs(t.quantile(q) - exact), StepTiming::kRelativeResolution * exact) << "q = " << q;
  }
  EXPECT_EQ(t.min(), *std::min_element(v.begin(), v.end()));
  EXPECT_EQ(t.max(), *std::max_element(v.begin(), v.end()));
  double sum = 0.0;
  for (const double x : v) sum += x;
  EXPECT_NEAR(t.total(), sum, 1e-12 * sum);
}

TEST(StepTiming, OutOfRangeSamplesAreCountedAndTheirQuantilesAreTheMinOrTheMax) {
  StepTiming t;
  t.add(0.0);
  t.add(-1.0);                                   // a clock cannot go back: 0
  t.add(std::numeric_limits<double>::quiet_NaN());  // 0
  t.add(2000.0);                                 // above 1024 s
  EXPECT_EQ(t.count(), 4u);
  EXPECT_EQ(t.min(), 0.0);
  EXPECT_EQ(t.max(), 2000.0);
  EXPECT_EQ(t.total(), 2000.0);
  EXPECT_EQ(t.quantile(0.5), 0.0);     // the 2nd smallest: 0 (below the range: the min)
  EXPECT_EQ(t.quantile(1.0), 2000.0);  // above the range: the max
}

TEST(StepTiming, WithoutSamplesEverythingIsZeroAndABadQIsRefused) {
  const StepTiming t;
  EXPECT_EQ(t.count(), 0u);
  EXPECT_EQ(t.mean(), 0.0);
  EXPECT_EQ(t.quantile(0.5), 0.0);
  EXPECT_THROW((void)t.quantile(0.0), std::invalid_argument);
  EXPECT_THROW((void)t.quantile(1.5), std::invalid_argument);
}

TEST(StepTiming, MergeIsAsIfEverySampleHadBeenAddedToOne) {
  StepTiming a, b, all;
  for (int i = 0; i < 500; ++i) {
    const double x = 1e-6 * (1 + i % 37), y = 3e-5 * (1 + i % 11);
    a.add(x);
    b.add(y);
    all.add(x);
    all.add(y);
  }
  a.merge(b);
  EXPECT_EQ(a.count(), all.count());
  EXPECT_EQ(a.min(), all.min());
  EXPECT_EQ(a.max(), all.max());
  EXPECT_NEAR(a.total(), all.total(), 1e-15);
  for (const double q : {0.01, 0.5, 0.99}) EXPECT_EQ(a.quantile(q), all.quantile(q)) << q;
}

// Fixed size: a long run does not grow it (no member that allocates; the whole histogram is in the object).
TEST(StepTiming, ItsSizeIsFixed) {
  EXPECT_LE(sizeof(StepTiming), 21 * 1024u);
  StepTiming t;
  for (int i = 0; i < 2'000'000; ++i) t.add(1e-6 + 1e-9 * (i % 1000));
  EXPECT_EQ(t.count(), 2'000'000u);
}

TEST(TimingFiles, AComponentsFileReadsBackAndTimingJsonHasTheSchema) {
  StepTiming t;
  for (int i = 1; i <= 10; ++i) t.add(i * 1e-6);
  const auto s = summarize("dobc", "controller", timing_measures("controller"), t);
  EXPECT_EQ(s.steps, 10u);
  const auto back = parse_timing_component(timing_component_json(s));
  EXPECT_EQ(back.name, "dobc");
  EXPECT_EQ(back.role, "controller");
  EXPECT_EQ(back.steps, 10u);
  EXPECT_EQ(back.mean, s.mean);  // JSON keeps a double's 17 digits
  EXPECT_EQ(back.p99, s.p99);
  EXPECT_EQ(back.max, s.max);
  EXPECT_DOUBLE_EQ(s.max, 10e-6);
  EXPECT_EQ(back.total, s.total);

  const StepTiming none;
  const auto empty = parse_timing_component(timing_component_json(summarize("dob", "observer", "", none)));
  EXPECT_EQ(empty.steps, 0u);

  const auto j = nlohmann::json::parse(timing_json({s}, {"plant"}));
  EXPECT_EQ(j["clock"], "steady");
  EXPECT_EQ(j["units"], "s");
  EXPECT_EQ(j["missing"], nlohmann::json::array({"plant"}));
  const auto& c = j["components"]["dobc"];
  for (const char* key : {"role", "steps", "mean", "p50", "p99", "min", "max", "total"}) EXPECT_TRUE(c.contains(key)) << key;
  EXPECT_EQ(c["role"], "controller");
  EXPECT_EQ(c["steps"], 10);
  EXPECT_EQ(double(c["max"]), s.max);
}

TEST(TimingFiles, ABrokenComponentFileIsRefusedNamingWhatIsWrong) {
  EXPECT_THROW(parse_timing_component("not json"), std::invalid_argument);
  EXPECT_THROW(parse_timing_component(R"({"name": "p", "role": "plant", "measures": "", "steps": 3})"), std::invalid_argument);
  try {
    parse_timing_component(R"({"name": "p", "role": "plant", "measures": "", "steps": 3, "mean": -1, "p50": 0,
                               "p99": 0, "min": 0, "max": 0, "total": 0})");
    FAIL() << "a negative mean was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mean"), std::string::npos) << e.what();
  }
}

TEST(TimingFiles, TheRunFolderLayout) {
  EXPECT_EQ(timing_folder("out/run"), std::filesystem::path("out/run/timing"));
  EXPECT_EQ(timing_file(timing_folder("out/run"), "dob"), std::filesystem::path("out/run/timing/dob.json"));
}

}  // namespace
}  // namespace dobcsim::record
