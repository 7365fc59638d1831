// A user's observer, built out of tree against the installed package (examples/eso), in the distributed loop:
// its estimate error is the closed-form one of its error dynamics; it joins a running loop, takes over through a
// controller that reads it, and the paper's observer leaves, at the documented steps and the same bytes every run.
#include "../system/process_test.h"
#include "columns.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <complex>

namespace dobcsim {
namespace {
namespace fs = std::filesystem;
using testing::columns;

const std::string kBin = DOBCSIM_BIN_DIR;
const std::string kExample = std::string(DOBCSIM_EXAMPLES_BIN) + "/eso";
const std::string kScenarios = testing::source_dir() + "/examples/eso/scenarios/";

class EsoExample : public testing::ProcessTest {
 protected:
  EsoExample() : ProcessTest("eso") {}
  void SetUp() override {
    ProcessTest::SetUp();
    ASSERT_TRUE(fs::exists(kExample + "/linear-eso")) << "the example was not built (test sdk.example.eso.build)";
  }
  testing::Completed run(const std::string& scenario, const std::string& out, int domain) {
    return testing::run({kBin + "/dobcsim-run", scenario, "--out", (dir_ / out).string(), "--domain", std::to_string(domain),
                         "--component-path", kExample, "--no-plots", "-q"},
                        dir_ / (out + ".log"));
  }
};

// With ḋ = 0 assumed, each input channel's estimate error obeys E_d(s)/D(s) = s (s + 2ω₀) / (s + ω₀)² (the header of
// examples/eso/linear_eso.cpp), whatever the loop does: the model, F01 f01(x, t) included, is exact and x is measured.
// For A4D's d = 25 sin-like at ω = 5 rad/s and ω₀ = 50, the steady error amplitude is 25 |G(5j)| = 4.957.
TEST_F(EsoExample, ItsSteadyEstimateErrorIsTheClosedFormOneAndThePapersObserverIsExact) {
  const auto s = kScenarios + "a4d_eso.yaml";  // 20 s; the error over [15, 20] s
  const auto r = run(s, "eso", 164);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = nlohmann::json::parse(testing::read_file(dir_ / "eso/metrics.json"));
  const std::complex<double> jw(0.0, 5.0);
  const double w0 = 50.0;
  const double expected = 25.0 * std::abs(jw * (jw + 2.0 * w0) / ((jw + w0) * (jw + w0)));
  const double eso = m["estimates"]["eso"]["max_abs_error"];
  EXPECT_NEAR(eso, expected, 0.02 * expected) << "expected 25 |G(5j)| = " << expected;
  const double paper = m["estimates"]["dob"]["max_abs_error"];
  EXPECT_LT(paper, 0.05) << "the paper's observer (13) knows the exosystem: its error decays to the sampling residual "
                            "(0.018 in the paper's own DOBC loop, README)";
  const auto cols = columns(dir_ / "eso/recording.csv");
  EXPECT_EQ(cols.at("eso.what1").front(), "") << "an observer without an exosystem model has empty ŵ cells";
  EXPECT_NE(cols.at("dob.what1").front(), "");
}

TEST_F(EsoExample, ItJoinsTakesOverAndThePapersObserverLeavesAtTheDocumentedStepsWithTheSameBytes) {
  const auto s = write("swap.yaml", "include: " + kScenarios + "a4d_eso_swap.yaml\ntime: {duration: 4}\n"
                                    "metrics: {window_start: 1, estimate_window: 0.5}\ntimeline:\n"
                                    "  - {at: 1.0, start: eso}\n  - {at: 2.0, start: dobc_eso}\n"
                                    "  - {at: 3.0, stop: dobc}\n  - {at: 3.0, stop: dob}\n");
  const auto r = run(s, "a", 165);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = nlohmann::json::parse(testing::read_file(dir_ / "a/metrics.json"));
  ASSERT_EQ(m["switches"].size(), 1u) << m.dump(1);
  EXPECT_EQ(m["switches"][0]["from"], "dobc");
  EXPECT_EQ(m["switches"][0]["to"], "dobc_eso");
  EXPECT_EQ(m["switches"][0]["step"], 2000);
  EXPECT_FALSE(m["estimates"].contains("dob")) << "the paper's observer left before the estimate window";
  EXPECT_TRUE(m["estimates"].contains("eso"));
  const auto cols = columns(dir_ / "a/recording.csv");
  const auto& eso = cols.at("eso.dhat1");
  const auto& dob = cols.at("dob.dhat1");
  ASSERT_EQ(eso.size(), 4000u);
  for (std::size_t k : {0u, 999u}) EXPECT_EQ(eso[k], "") << "step " << k << ": before the ESO joined";
  for (std::size_t k : {1000u, 3999u}) EXPECT_NE(eso[k], "") << "step " << k;
  for (std::size_t k : {0u, 2999u}) EXPECT_NE(dob[k], "") << "step " << k;
  for (std::size_t k : {3000u, 3999u}) EXPECT_EQ(dob[k], "") << "step " << k << ": after the paper's observer left";
  // The ESO started from sample 1000 with x̂ = x_1000 and d̂ = 0: its first estimate is exactly 0.
  EXPECT_EQ(std::stod(eso[1000]), 0.0);
  // The join is deterministic: a second run gives the same bytes.
  const auto again = run(s, "b", 165);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(testing::read_file(dir_ / "a/recording.csv"), testing::read_file(dir_ / "b/recording.csv"));
}

TEST_F(EsoExample, ItsDeclaredParamsGiveTheScenariosFileAndLine) {
  const auto s = write("bad.yaml", "include: " + kScenarios + "a4d_eso.yaml\nobservers:\n  eso:\n    params: {omega0: -3}\n");
  const auto r = run(s, "bad", 166);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:4:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("omega0' = -3 is out of range: expected 0 < value"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("observer 'eso'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "bad/recording.csv"));
}

}  // namespace
}  // namespace dobcsim
