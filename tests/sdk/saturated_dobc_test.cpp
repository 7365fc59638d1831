// A user's controller, built out of tree against the installed package (examples/saturated_dobc), in the
// distributed loop: unsaturated it is the paper's DOBC bit for bit; saturated it respects its limit; it live-swaps
// with the built-in DOBC at the documented step; its declared params give the scenario's file:line errors.
#include "../system/process_test.h"
#include "columns.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sstream>

namespace dobcsim {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kBin = DOBCSIM_BIN_DIR;
const std::string kExample = std::string(DOBCSIM_EXAMPLES_BIN) + "/saturated_dobc";

using testing::columns;

class SdkExample : public testing::ProcessTest {
 protected:
  SdkExample() : ProcessTest("sdk") {}
  void SetUp() override {
    ProcessTest::SetUp();
    ASSERT_TRUE(fs::exists(kExample + "/saturated-dobc")) << "the example was not built (test sdk.example.saturated_dobc.build)";
  }
  /// A4D with the paper's DOBC replaced by the saturated one (given params), `duration` seconds.
  std::string saturated(const std::string& name, const std::string& params, double duration = 3.0) {
    const auto path = dir_ / (name + ".yaml");
    std::ofstream(path) << "include: " << testing::a4d("dobc.yaml") << "\nname: " << name << "\ntime: {duration: " << duration
                        << "}\nmetrics: {window_start: " << duration / 2 << ", estimate_window: " << duration / 4 << "}\n"
                        << "controllers:\n  dobc: null\n  sat:\n    component: saturated-dobc\n    observer: dob\n"
                        << "    params: " << params << "\n";
    return path.string();
  }
  testing::Completed run(const std::string& scenario, const std::string& out, int domain) {
    return testing::run({kBin + "/dobcsim-run", scenario, "--out", (dir_ / out).string(), "--domain", std::to_string(domain),
                         "--component-path", kExample, "--no-plots", "-q"},
                        dir_ / (out + ".log"));
  }
};

constexpr const char* kPaperK = "[[2.3165, 9.9455, 4.0004, 13.8525]]";

TEST_F(SdkExample, UnsaturatedItIsThePapersDobcBitForBit) {
  const auto mine = run(saturated("mine", std::string("{K: ") + kPaperK + ", u_max: 1.0e6}"), "mine", 150);
  ASSERT_EQ(mine.exit_code, 0) << mine.output;
  const auto builtin_file = dir_ / "builtin.yaml";
  std::ofstream(builtin_file) << "include: " << testing::a4d("dobc.yaml") << "\nname: mine\ntime: {duration: 3}\n"
                              << "metrics: {window_start: 1.5, estimate_window: 0.75}\n";
  const auto builtin = run(builtin_file.string(), "builtin", 150);
  ASSERT_EQ(builtin.exit_code, 0) << builtin.output;
  auto a = columns(dir_ / "mine/recording.csv"), b = columns(dir_ / "builtin/recording.csv");
  ASSERT_EQ(a["x1"].size(), 3000u);  // steps 0..2999
  for (const char* c : {"x1", "x2", "x3", "x4", "u1", "dob.dhat1"}) EXPECT_EQ(a[c], b[c]) << c << " differs";
  EXPECT_EQ(a["controller"].back(), "sat");
}

TEST_F(SdkExample, SaturatedItNeverExceedsItsLimitAndTheLimitIsReached) {
  const auto r = run(saturated("limited", std::string("{K: ") + kPaperK + ", u_max: 20, tau: 0.02}"), "limited", 151);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto u = columns(dir_ / "limited/recording.csv")["u1"];
  double peak = 0.0;
  for (std::size_t k = 1; k < u.size(); ++k) peak = std::max(peak, std::abs(std::stod(u[k])));
  EXPECT_LE(peak, 20.0);
  EXPECT_EQ(peak, 20.0) << "the unlimited DOBC needs up to 25.7 deg, so the limit must be reached";
}

TEST_F(SdkExample, ATimelineSwapsFromTheBuiltInDobcToTheUsersAtTheDocumentedStep) {
  const auto path = dir_ / "swap.yaml";
  std::ofstream(path) << "include: " << testing::source_dir() << "/examples/saturated_dobc/scenarios/a4d_swap.yaml\n"
                      << "time: {duration: 4}\nmetrics: {window_start: 1, estimate_window: 1}\ntimeline: [{at: 2.0, start: sat}]\n";
  const auto r = run(path.string(), "swap", 152);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = nlohmann::json::parse(testing::read_file(dir_ / "swap/metrics.json"));
  ASSERT_EQ(m["switches"].size(), 1u) << m.dump(1);
  EXPECT_EQ(m["switches"][0]["from"], "dobc");
  EXPECT_EQ(m["switches"][0]["to"], "sat");
  EXPECT_EQ(m["switches"][0]["step"], 2000);
}

TEST_F(SdkExample, ItsDeclaredParamsGiveTheScenariosFileAndLine) {
  const auto unknown = saturated("unknown", std::string("{K: ") + kPaperK + ", u_max: 20, umax: 3}");
  const auto r1 = run(unknown, "unknown", 153);
  EXPECT_EQ(r1.exit_code, 2) << r1.output;
  EXPECT_NE(r1.output.find("unknown.yaml:"), std::string::npos) << r1.output;
  EXPECT_NE(r1.output.find("unknown parameter 'umax' (this component declares: K, u_max, tau, anti_windup)"), std::string::npos)
      << r1.output;

  const auto r2 = run(saturated("negative", std::string("{K: ") + kPaperK + ", u_max: -1}"), "negative", 153);
  EXPECT_EQ(r2.exit_code, 2) << r2.output;
  EXPECT_NE(r2.output.find("u_max' = -1 is out of range: expected 0 < value"), std::string::npos) << r2.output;

  const auto r3 = run(saturated("shape", "{K: [[1, 2]], u_max: 5}"), "shape", 153);
  EXPECT_EQ(r3.exit_code, 2) << r3.output;
  EXPECT_NE(r3.output.find("shape.yaml:"), std::string::npos) << r3.output;

  const auto r4 = run(saturated("missing", "{u_max: 5}"), "missing", 153);
  EXPECT_EQ(r4.exit_code, 2) << r4.output;
  EXPECT_NE(r4.output.find("missing parameter 'K'"), std::string::npos) << r4.output;
  for (const char* d : {"unknown", "negative", "shape", "missing"}) {
    EXPECT_FALSE(fs::exists(dir_ / d / "recording.csv")) << d << ": nothing may start on a bad scenario";
  }
}

TEST_F(SdkExample, AComponentThatIsNotOnThePathIsNamedWithWhereItWasLookedFor) {
  const auto s = saturated("nowhere", std::string("{K: ") + kPaperK + ", u_max: 20}");
  const auto r = testing::run({kBin + "/dobcsim-run", s, "--out", (dir_ / "nowhere").string(), "--bin-dir", kBin, "--no-plots"},
                              dir_ / "nowhere.log");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("component 'saturated-dobc' of controller 'sat' was not found on the component path"),
            std::string::npos)
      << r.output;
  const auto ip = testing::run({kBin + "/dobcsim-run", s, "--out", (dir_ / "ip").string(), "--in-process", "--no-plots"},
                               dir_ / "ip.log");
  EXPECT_EQ(ip.exit_code, 2) << ip.output;
  EXPECT_NE(ip.output.find("in-process runs take only built-in components"), std::string::npos) << ip.output;
}

}  // namespace
}  // namespace dobcsim
