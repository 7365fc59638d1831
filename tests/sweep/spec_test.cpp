// Sweep files, their cases and the statistics, without running anything.
#include "dobcsim/config/config_node.h"
#include "dobcsim/config/scenario.h"
#include "dobcsim/sweep/results.h"
#include "dobcsim/sweep/expression.h"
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
  // The error loading that sweep gives, or "no error".
  std::string error_of(const std::string& body) {
    try {
      load_sweep(sweep(body));
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "no error";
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
  EXPECT_EQ(s.controllers[0].values.matrix("D"), base.controllers[0].values.matrix("D"));
  EXPECT_EQ(s.disturbance.W, base.disturbance.W);
  // The robust gain is derived from A0 at load: it follows the changed entry (the case file has no stale K).
  EXPECT_NE(s.controllers[0].K(), base.controllers[0].K());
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

// A sweep's scenarios look for their includes on the search path (include_path.h), as dobcsim-run's do.
TEST_F(SweepSpecTest, ItsScenariosFindTheirIncludesOnTheSearchPath) {
  write("mine.yaml", "include: [a4d/dobc.yaml]\ntime: {duration: 1}\nmetrics: {window_start: 0.5, estimate_window: 0.5}\n");
  const auto file = write("s.yaml", "scenarios: [mine.yaml]\ngrid:\n  disturbance.w0[1]: [1, 2]\n");
  EXPECT_THROW(load_sweep(file), config::ConfigError);  // beside itself only: no a4d/ there
  const auto path = config::IncludePath::from({std::string(DOBCSIM_SOURCE_DIR) + "/scenarios"}, "", std::nullopt);
  const auto spec = load_sweep(file, path);
  EXPECT_EQ(spec.scenarios.at(0).name, "a4d-dobc");
  EXPECT_EQ(expand(spec).size(), 2u);
}

// The expression grammar of expression.h: precedence, associativity and the functions, against values by hand.
TEST(SweepExpression, PrecedenceAssociativityAndFunctionsAreAsDeclared) {
  auto value = [](const std::string& text, double omega = 0.0) {
    return Expression::parse(text).evaluate([&](std::string_view n) -> std::optional<double> {
      if (n == "omega") return omega;
      return std::nullopt;
    });
  };
  EXPECT_EQ(value("2 + 3 * 4"), 14.0);
  EXPECT_EQ(value("(2 + 3) * 4"), 20.0);
  EXPECT_EQ(value("-2^2"), -4.0);
  EXPECT_EQ(value("2^3^2"), 512.0);
  EXPECT_EQ(value("8 / 4 / 2"), 1.0);
  EXPECT_EQ(value("10 - 4 - 3"), 3.0);
  EXPECT_EQ(value("-omega", 5.0), -5.0);
  EXPECT_EQ(value("2*pi*omega", 0.5), M_PI);
  EXPECT_EQ(value("sqrt(16) + abs(-3)"), 7.0);
  EXPECT_EQ(value("1.5e1"), 15.0);
  EXPECT_DOUBLE_EQ(value("exp(log(2))"), 2.0);
  EXPECT_DOUBLE_EQ(value("sin(pi/2) + cos(0) + tan(0)"), 2.0);
  const auto e = Expression::parse("omega * f + omega");
  EXPECT_EQ(e.variables(), (std::vector<std::string>{"omega", "f"}));
  EXPECT_THROW(value("nu"), std::invalid_argument);
  auto error_of = [](const std::string& text) {
    try {
      Expression::parse(text);
    } catch (const std::invalid_argument& err) {
      return std::string(err.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("2 *").find("at column 4"), std::string::npos) << error_of("2 *");
  EXPECT_NE(error_of("2 *").find("found the end, expected a number"), std::string::npos);
  EXPECT_NE(error_of("sin 3").find("'(' after the function sin"), std::string::npos) << error_of("sin 3");
  EXPECT_NE(error_of("(1 + 2").find("expected ')'"), std::string::npos) << error_of("(1 + 2");
  EXPECT_NE(error_of("2 3").find("expected an operator"), std::string::npos) << error_of("2 3");
  EXPECT_NE(error_of("").find("found the end"), std::string::npos);
  EXPECT_NE(error_of("2 # 3").find("found '#'"), std::string::npos) << error_of("2 # 3");
}

TEST_F(SweepSpecTest, AVariableWritesOneValueIntoSeveralEntriesAndIsADimensionOnlyWhereUsed) {
  const auto spec = load_sweep(sweep("grid:\n  omega: [1, 2.5]\n  scale: [1, 2]\n"
                                     "set:\n  disturbance.W[1][2]: omega\n  disturbance.W[2][1]: -omega\n"
                                     "  controllers.robust.epsilon: 0.05 * scale\nunits: {omega: rad/s}\n"));
  EXPECT_EQ(spec.unit_of("omega"), "rad/s");
  EXPECT_EQ(spec.unit_of("scale"), "");
  const auto cases = expand(spec);
  ASSERT_EQ(cases.size(), 2u * 2u + 2u);  // robust: omega × scale; dobc (no epsilon, so no scale): omega
  EXPECT_EQ(cases[1].settings[1].path, "scale");
  ASSERT_EQ(cases[1].derived.size(), 3u);
  EXPECT_EQ(cases[1].derived[2].value, 0.05 * 2);
  ASSERT_EQ(cases[5].settings.size(), 1u);
  EXPECT_EQ(cases[5].settings[0].path, "omega");
  ASSERT_EQ(cases[5].derived.size(), 2u);
  const auto file = write("case.yaml", case_scenario(spec, cases[5]));
  const auto s = config::load_scenario(file.string());
  EXPECT_EQ(s.disturbance.W(0, 1), 2.5);
  EXPECT_EQ(s.disturbance.W(1, 0), -2.5);
  EXPECT_EQ(s.disturbance.W(0, 0), 0.0);
  const auto robust = config::load_scenario(write("r.yaml", case_scenario(spec, cases[3])).string());
  EXPECT_EQ(robust.disturbance.W(0, 1), 2.5);
  const auto csv = results_csv(spec, cases, std::vector<CaseResult>(cases.size()));
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "case,scenario,point,sample,status,omega,scale,disturbance.W[1][2],disturbance.W[2][1],controllers.robust.epsilon");
  EXPECT_NE(csv.find("a4d-dobc/1-0,a4d-dobc,1,0,missing,2.5,,2.5,-2.5,\n"), std::string::npos) << csv;

  EXPECT_NE(error_of("grid:\n  omega: [1]\n").find("no `set:` expression uses it"), std::string::npos);
  EXPECT_NE(error_of("grid:\n  omega: [1]\n").find("s.yaml:3:"), std::string::npos) << error_of("grid:\n  omega: [1]\n");
  const auto unknown = error_of("grid:\n  omega: [1]\nset:\n  disturbance.W[1][2]: nu\n");
  EXPECT_NE(unknown.find("'nu' is not a variable of this sweep (its variables: omega)"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("s.yaml:5:"), std::string::npos) << unknown;
  EXPECT_NE(error_of("grid:\n  omega: [1]\nset:\n  disturbance.W[1][2]: omega *\n").find("a bad expression at column"), std::string::npos);
  EXPECT_NE(error_of("grid:\n  disturbance.W[1][2]: [1]\nset:\n  disturbance.W[1][2]: 2\n").find("both varied and set"), std::string::npos);
  EXPECT_NE(error_of("grid:\n  omega: [1]\nset:\n  disturbance.W[1][2]: omega\nunits: {nu: s}\n").find("'nu' is not a varied or set key"),
            std::string::npos);
  EXPECT_NE(error_of("grid:\n  omega: [1]\nset:\n  plant.Z[1]: omega\n").find("no scenario of the sweep has a number at 'plant.Z[1]'"),
            std::string::npos);
  // A value that is not finite names the set key, its expression and the case.
  const auto inf = load_sweep(sweep("grid:\n  omega: [0]\nset:\n  disturbance.W[1][2]: 1 / omega\n"));
  try {
    expand(inf);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("set disturbance.W[1][2] = 1 / omega is inf in case a4d-robust/0-0"), std::string::npos) << e.what();
  }
}

// Per point: the statistics over the draws, the paired ratios, and where the first scenario stops being smaller.
TEST(SweepSummary, ByPointPairedRatiosAndWhereOneStopsBeatingTheOther) {
  SweepSpec spec;
  spec.name = "t";
  spec.scenarios = {{"/a.yaml", "a", ""}, {"/b.yaml", "b", ""}};
  spec.grid = {VariedKey{"k", {}, {1, 2, 3}, std::nullopt}};
  spec.samples = 2;
  spec.units = {{"k", "rad/s"}};
  std::vector<Case> cases;
  std::vector<CaseResult> results;
  // a's x1.peak = k + draw, b's = 2.5 (+ draw): a smaller at k = 1 (ratios 1/2.5, 2/3.5), not at k = 2 (2/2.5, 3/3.5)?
  // both < 1, so a smaller at k = 1, 2; at k = 3: 3/2.5, 4/3.5 > 1, b smaller.
  for (std::size_t s = 0; s < 2; ++s) {
    for (std::uint64_t p = 0; p < 3; ++p) {
      for (std::uint64_t d = 0; d < 2; ++d) {
        Case c;
        c.index = cases.size();
        c.scenario = s;
        c.point = p;
        c.sample = d;
        c.settings = {{"k", static_cast<double>(p + 1)}};
        c.id = std::string(s == 0 ? "a/" : "b/") + std::to_string(p) + "-" + std::to_string(d);
        cases.push_back(c);
        const double x = s == 0 ? static_cast<double>(p + 1 + d) : 2.5 + static_cast<double>(d);
        results.push_back({CaseResult::Status::Ok, "", {{"x1.peak", x}}});
      }
    }
  }
  results[11].status = CaseResult::Status::Failed;  // b/2-1: its pair is not counted, nor its point's n
  results[11].metrics.clear();
  const auto points = summarize_points(spec, cases, results);
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points[1].point, 1u);
  EXPECT_EQ(points[1].grid[0], 2.0);
  EXPECT_EQ(points[1].n, 2u);
  EXPECT_DOUBLE_EQ(points[1].mean, 2.5);
  EXPECT_DOUBLE_EQ(points[1].q05, 2.05);  // type 7 of {2, 3}
  EXPECT_EQ(points[5].runs, 2u);
  EXPECT_EQ(points[5].n, 1u);
  const auto csv = by_point_csv(spec, points);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "scenario,point,k,metric,runs,n,mean,q05,q50,q95");
  EXPECT_NE(csv.find("\nb,2,3,x1.peak,2,1,2.5,2.5,2.5,2.5\n"), std::string::npos) << csv;
  const auto paired = pair_points(spec, cases, results);
  ASSERT_EQ(paired.size(), 3u);
  EXPECT_EQ(paired[0].pairs, 2u);
  EXPECT_EQ(paired[0].smaller, 2u);
  EXPECT_DOUBLE_EQ(paired[0].ratio_q50, (1 / 2.5 + 2 / 3.5) / 2);
  EXPECT_EQ(paired[2].pairs, 1u);
  EXPECT_EQ(paired[2].smaller, 0u);
  EXPECT_DOUBLE_EQ(paired[2].ratio_q50, 3 / 2.5);
  const auto pcsv = by_point_paired_csv(spec, paired);
  EXPECT_EQ(pcsv.substr(0, pcsv.find('\n')), "scenario,other,point,k,metric,pairs,smaller,ratio_q05,ratio_q50,ratio_q95");
  const auto lines = crossovers(spec, paired);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "x1.peak vs `b` along `k` [rad/s]: `a` smaller from 1 to 2; `b` smaller at 3");
  const auto md = summary_md(spec, cases, results, summarize(spec, cases, results));
  EXPECT_NE(md.find("Along the grid"), std::string::npos) << md;
  EXPECT_NE(md.find(lines[0]), std::string::npos) << md;
  // The same scenario smaller everywhere: one line saying so.
  for (std::size_t i = 6; i < 12; ++i) results[i] = {CaseResult::Status::Ok, "", {{"x1.peak", 100.0}}};
  const auto all = crossovers(spec, pair_points(spec, cases, results));
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0], "x1.peak vs `b` along `k` [rad/s]: `a` smaller at every value (1 … 3)");
  EXPECT_NE(sweep_json(spec).find("\"unit\": \"rad/s\""), std::string::npos) << sweep_json(spec);
}

}  // namespace
}  // namespace dobcsim::sweep
