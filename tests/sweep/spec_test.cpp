// Sweep files, their cases and the statistics, without running anything.
#include "dobcsim/config/config_node.h"
#include "dobcsim/config/scenario.h"
#include "dobcsim/sweep/results.h"
#include "dobcsim/sweep/spec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

namespace dobcsim::sweep {
namespace {
namespace fs = std::filesystem;

class SweepSpecTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dobcsim-sweep-spec-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  // A sweep over the repository's A4D robust and DOBC scenarios.
  fs::path sweep(const std::string& body) {
    const std::string a4d = std::string(DOBCSIM_SOURCE_DIR) + "/scenarios/a4d/";
    return write("s.yaml", "scenarios: [" + a4d + "robust.yaml, " + a4d + "dobc.yaml]\n" + body);
  }
  fs::path dir_;
};

TEST_F(SweepSpecTest, AGridCrossesItsKeysLastFastestAndAKeyAScenarioLacksIsNotOneOfItsDimensions) {
  const auto spec = load_sweep(sweep("grid:\n  controllers.robust.epsilon: [0.05, 0.1, 0.2]\n  disturbance.w0[1]: [0.5, 2]\n"));
  const auto cases = expand(spec);
  ASSERT_EQ(cases.size(), 3u * 2u + 2u);  // robust: 3 × 2; dobc (no epsilon): 2
  EXPECT_EQ(cases[0].id, "a4d-robust/0-0");
  EXPECT_EQ(cases[1].settings[0].value, 0.05);
  EXPECT_EQ(cases[1].settings[1].value, 2.0);
  EXPECT_EQ(cases[2].settings[0].value, 0.1);
  EXPECT_EQ(cases[5].settings[0].value, 0.2);
  EXPECT_EQ(cases[6].id, "a4d-dobc/0-0");
  ASSERT_EQ(cases[6].settings.size(), 1u);
  EXPECT_EQ(cases[6].settings[0].path, "disturbance.w0[1]");
  EXPECT_EQ(cases[7].settings[0].value, 2.0);
  for (std::size_t i = 0; i < cases.size(); ++i) EXPECT_EQ(cases[i].index, i);
}

TEST_F(SweepSpecTest, TheCaseScenarioHasTheSettingsAndLoadsAsAScenario) {
  const auto spec = load_sweep(sweep("grid:\n  plant.A0[3][2]: [-30]\n  plant.f01[1].omega: [7]\n  plant.x0[4]: [1000000]\n"));
  const auto cases = expand(spec);
  const auto text = case_scenario(spec, cases[0]);
  const auto file = write("case.yaml", text);
  const auto s = config::load_scenario(file.string());
  EXPECT_EQ(s.plant.model.A0(2, 1), -30.0);
  EXPECT_EQ(s.plant.model.f01.terms()[0].omega, 7.0);
  EXPECT_EQ(s.plant.x0[3], 1e6);
  EXPECT_EQ(text.find("derived"), std::string::npos);
  // Everything else is the base scenario's.
  const auto base = config::load_scenario(spec.scenarios[0].path.string());
  EXPECT_EQ(s.plant.model.A0(0, 1), base.plant.model.A0(0, 1));
  EXPECT_EQ(s.controllers[0].robust->D, base.controllers[0].robust->D);
  EXPECT_EQ(s.disturbance.W, base.disturbance.W);
  // The robust gain is derived from A0 at load: it follows the changed entry (the case file has no stale K).
  EXPECT_NE(s.controllers[0].K, base.controllers[0].K);
}

TEST_F(SweepSpecTest, DrawsArePureFunctionsOfSeedDrawAndKeySoSlicesAndAddedKeysKeepThem) {
  const auto a = expand(load_sweep(sweep("seed: 5\nsample:\n  count: 50\n  keys:\n    plant.x0[1]: {uniform: [-1, 1]}\n")));
  const auto b = expand(load_sweep(sweep("seed: 5\nsample:\n  count: 50\n  keys:\n    disturbance.w0[2]: {normal: [0, 1]}\n"
                                         "    plant.x0[1]: {uniform: [-1, 1]}\n")));
  const auto c = expand(load_sweep(sweep("seed: 6\nsample:\n  count: 50\n  keys:\n    plant.x0[1]: {uniform: [-1, 1]}\n")));
  ASSERT_EQ(a.size(), 100u);
  int differ = 0;
  for (std::size_t i = 0; i < 50; ++i) {
    EXPECT_EQ(a[i].settings[0].value, b[i].settings[1].value) << i;      // another key added: the same draws
    EXPECT_EQ(a[i].settings[0].value, a[50 + i].settings[0].value) << i;  // both scenarios: paired
    differ += a[i].settings[0].value != c[i].settings[0].value;          // another seed: other draws
  }
  EXPECT_EQ(differ, 50);
}

// Moments of each distribution over 20000 draws against the closed forms (tolerance 5 σ of the estimator).
TEST(SweepDistribution, MomentsMatchTheClosedForms) {
  const int N = 20000;
  auto moments = [&](const Distribution& d) {
    double s = 0, s2 = 0, lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < N; ++i) {
      const double v = d.draw(42, static_cast<std::uint64_t>(i), 7);
      s += v;
      s2 += v * v;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    const double mean = s / N;
    return std::array<double, 4>{mean, s2 / N - mean * mean, lo, hi};
  };
  Distribution u{Distribution::Kind::Uniform, -2.0, 4.0, {}};
  auto m = moments(u);
  EXPECT_NEAR(m[0], 1.0, 5 * std::sqrt(3.0 / N));  // mean (a+b)/2, var (b−a)²/12 = 3
  EXPECT_NEAR(m[1], 3.0, 0.1);
  EXPECT_GE(m[2], -2.0);
  EXPECT_LE(m[3], 4.0);
  Distribution n{Distribution::Kind::Normal, 1.5, 0.5, {}};
  m = moments(n);
  EXPECT_NEAR(m[0], 1.5, 5 * 0.5 / std::sqrt(N));
  EXPECT_NEAR(std::sqrt(m[1]), 0.5, 0.02);
  Distribution k{Distribution::Kind::Integers, 1.0, 6.0, {}};
  m = moments(k);
  EXPECT_NEAR(m[0], 3.5, 5 * std::sqrt(35.0 / 12.0 / N));  // a fair die
  EXPECT_EQ(m[2], 1.0);
  EXPECT_EQ(m[3], 6.0);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(k.draw(1, static_cast<std::uint64_t>(i), 2), std::floor(k.draw(1, static_cast<std::uint64_t>(i), 2)));
  Distribution c{Distribution::Kind::Choice, 0, 0, {0.1, 0.2, 0.3}};
  std::set<double> seen;
  for (int i = 0; i < 200; ++i) seen.insert(c.draw(3, static_cast<std::uint64_t>(i), 1));
  EXPECT_EQ(seen, (std::set<double>{0.1, 0.2, 0.3}));
}

TEST_F(SweepSpecTest, MistakesNameTheFileTheLineAndWhatWasExpected) {
  auto error_of = [&](const std::string& body) {
    try {
      load_sweep(sweep(body));
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("grid:\n  plant.A9[1][1]: [1]\n").find("s.yaml:3:"), std::string::npos);
  EXPECT_NE(error_of("grid:\n  plant.A9[1][1]: [1]\n").find("no scenario of the sweep has a number at 'plant.A9[1][1]'"),
            std::string::npos);
  EXPECT_NE(error_of("grid:\n  plant.A0: [1]\n").find("is not a number (it is a list)"), std::string::npos);
  EXPECT_NE(error_of("grid:\n  plant.x0[0]: [1]\n").find("1-based"), std::string::npos);
  EXPECT_NE(error_of("grid:\n  plant.x0[1]: []\n").find("non-empty list"), std::string::npos);
  EXPECT_NE(error_of("sample:\n  count: 3\n  keys:\n    plant.x0[1]: {gauss: [0, 1]}\n").find("unknown distribution 'gauss'"),
            std::string::npos);
  EXPECT_NE(error_of("sample:\n  count: 3\n  keys:\n    plant.x0[1]: {uniform: [1, 0]}\n").find("lo ≤ hi"), std::string::npos);
  EXPECT_NE(error_of("sample:\n  count: 0\n  keys:\n    plant.x0[1]: {uniform: [0, 1]}\n").find("count"), std::string::npos);
  EXPECT_NE(error_of("seeds: 1\n").find("seeds"), std::string::npos);
  EXPECT_NE(error_of("mode: threads\n").find("in-process"), std::string::npos);
  EXPECT_NE(error_of("grid:\n  plant.x0[1]: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n  plant.x0[2]: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n"
                     "sample:\n  count: 100000\n  keys:\n    plant.x0[3]: {uniform: [0, 1]}\n")
                .find("at most"),
            std::string::npos);
  // A scenario that does not load: its own error, with its file and line.
  write("bad.yaml", "include: " + std::string(DOBCSIM_SOURCE_DIR) + "/scenarios/a4d/dobc.yaml\ntime: {step: -1}\n");
  try {
    load_sweep(write("t.yaml", "scenarios: [bad.yaml]\n"));
    ADD_FAILURE() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:2:"), std::string::npos) << e.what();
  }
}

TEST(SweepKeys, SettingANumberChangesOnlyIt) {
  const std::string doc = "a:\n  b: [[1, 2], [3, 4]]\n  c: {d: 5, name: x}\nderived: {k: 1}\n";
  EXPECT_TRUE(has_number_at(doc, "a.b[2][1]"));
  EXPECT_FALSE(has_number_at(doc, "a.b[3][1]"));
  EXPECT_FALSE(has_number_at(doc, "a.e"));
  EXPECT_THROW(has_number_at(doc, "a.c.name"), std::invalid_argument);
  EXPECT_THROW(has_number_at(doc, "a..c"), std::invalid_argument);
  EXPECT_THROW(has_number_at(doc, "a.b[x]"), std::invalid_argument);
  const auto out = set_number_at(doc, "a.b[2][1]", 0.25);
  EXPECT_TRUE(has_number_at(out, "a.c.d"));
  EXPECT_EQ(out.find("derived"), std::string::npos);
  EXPECT_NE(out.find("0.25"), std::string::npos);
  EXPECT_EQ(set_number_at(out, "a.b[2][1]", 3), set_number_at(doc, "a.b[2][1]", 3));
  EXPECT_THROW(set_number_at(doc, "a.z", 1), std::invalid_argument);
}

// The statistics against values computed by hand: 1..5 → mean 3, sample std √2.5, type-7 quantiles.
TEST(SweepSummary, StatisticsMatchHandComputedValues) {
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4, 5}, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4, 5}, 0.05), 1.2);
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4, 5}, 0.95), 4.8);
  EXPECT_DOUBLE_EQ(quantile({7}, 0.3), 7.0);
  SweepSpec spec;
  spec.name = "t";
  spec.scenarios = {{"/a.yaml", "a", ""}, {"/b.yaml", "b", ""}};
  std::vector<Case> cases;
  std::vector<CaseResult> results;
  for (int i = 0; i < 5; ++i) {
    for (std::size_t s = 0; s < 2; ++s) {
      Case c;
      c.index = cases.size();
      c.scenario = s;
      c.sample = static_cast<std::uint64_t>(i);
      c.id = std::string(s == 0 ? "a" : "b") + "/0-" + std::to_string(i);
      cases.push_back(c);
      results.push_back({CaseResult::Status::Ok, "", {{"x1.peak", s == 0 ? i + 1.0 : 10.0 * (i + 1)}}});
    }
  }
  results[9].status = CaseResult::Status::Failed;  // b's largest: not counted
  results[9].metrics.clear();
  const auto sum = summarize(spec, cases, results);
  ASSERT_EQ(sum.size(), 2u);
  EXPECT_EQ(sum[0].n, 5u);
  EXPECT_DOUBLE_EQ(sum[0].mean, 3.0);
  EXPECT_DOUBLE_EQ(sum[0].std, std::sqrt(2.5));
  EXPECT_EQ(sum[0].worst_case, "a/0-4");
  EXPECT_EQ(sum[1].n, 4u);
  EXPECT_DOUBLE_EQ(sum[1].max, 40.0);
  const auto md = summary_md(spec, cases, results, sum);
  EXPECT_NE(md.find("| b | x1.peak | 4 | 4 | 0.1 |"), std::string::npos) << md;  // 4 pairs, a smaller in all, ratio 0.1
  EXPECT_NE(md.find("b/0-4: failed"), std::string::npos) << md;
  const auto csv = results_csv(spec, cases, results);
  EXPECT_NE(csv.find("b/0-4,b,0,4,failed,\n"), std::string::npos) << csv;
}

TEST(SweepResults, MetricsJsonIsFlattenedInItsOrder) {
  const auto m = flatten_metrics(R"({"states": [{"name": "x1", "peak_abs": 1, "rms": 2, "peak_abs_all": 3}],
                                      "inputs": [{"name": "u1", "peak_abs": 4, "rms": 5, "peak_abs_all": 6}],
                                      "estimates": {"dob": {"max_abs_error": 7}}})");
  ASSERT_EQ(m.size(), 7u);
  EXPECT_EQ(m[0].first, "x1.peak");
  EXPECT_EQ(m[5].first, "u1.peak_all");
  EXPECT_EQ(m[6], (std::pair<std::string, double>{"dob.max_abs_error", 7.0}));
  EXPECT_THROW(flatten_metrics("{\"states\": 1}"), std::exception);
}

}  // namespace
}  // namespace dobcsim::sweep
