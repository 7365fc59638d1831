// Opt-in timing (dobcsim-run --timing, run.timing: on): timing.json has every component's compute time per step,
// with as many steps as that component computes, and the deterministic files are the same bytes with and without
// it, in one process and over Fast DDS. Each distributed test has its own DDS domain.
#include "process_test.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <map>

namespace dobcsim {
namespace {
namespace fs = std::filesystem;

const std::string kBin = DOBCSIM_BIN_DIR;
constexpr std::uint64_t kSteps = 2000;  // 2 s at h = 1 ms

class Timing : public testing::ProcessTest {
 protected:
  Timing() : ProcessTest("timing") {}
  testing::Completed run(const std::string& s, const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> args = {kBin + "/dobcsim-run", s, "--out", (dir_ / out).string(), "--no-plots", "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    return testing::run(args, dir_ / (out + ".log"));
  }
  nlohmann::json timing(const std::string& out) const { return nlohmann::json::parse(testing::read_file(dir_ / out / "timing.json")); }

  // run.json without what the wall clock or the run's id says (those differ between any two runs).
  nlohmann::json deterministic_run_json(const std::string& out) const {
    auto j = nlohmann::json::parse(testing::read_file(dir_ / out / "run.json"));
    for (const char* key : {"run_id", "domain", "verdict", "wall_seconds", "steps_per_second", "loop_seconds",
                            "loop_steps_per_second", "plant_loop"}) {
      j.erase(key);
    }
    return j;
  }

  // The components of the A4D DOBC loop and their steps: the plant integrates N intervals, the disturbance source
  // makes N + 1 segments (samples 0 … N), the observer estimates N + 1 samples, the law answers N of them.
  void expect_every_component(const nlohmann::json& t) const {
    EXPECT_EQ(t["clock"], "steady");
    EXPECT_EQ(t["units"], "s");
    EXPECT_EQ(t["missing"], nlohmann::json::array());
    const std::map<std::string, std::pair<std::string, std::uint64_t>> want = {
        {"plant", {"plant", kSteps}}, {"disturbance", {"disturbance", kSteps + 1}}, {"dob", {"observer", kSteps + 1}},
        {"dobc", {"controller", kSteps}}};
    ASSERT_EQ(t["components"].size(), want.size()) << t.dump(2);
    for (const auto& [name, role_steps] : want) {
      ASSERT_TRUE(t["components"].contains(name)) << name << "\n" << t.dump(2);
      const auto& c = t["components"][name];
      EXPECT_EQ(c["role"], role_steps.first) << name;
      EXPECT_EQ(c["steps"].get<std::uint64_t>(), role_steps.second) << name;
      for (const char* key : {"mean", "p50", "p99", "min", "max", "total"}) {
        ASSERT_TRUE(c[key].is_number()) << name << "." << key << " = " << c[key];
        const double v = c[key];
        EXPECT_TRUE(std::isfinite(v) && v >= 0.0) << name << "." << key << " = " << v;
      }
      const double mean = c["mean"], p50 = c["p50"], p99 = c["p99"], min = c["min"], max = c["max"], total = c["total"];
      EXPECT_GT(total, 0.0) << name;
      EXPECT_LE(min, p50) << name;
      EXPECT_LE(p50, p99) << name;
      EXPECT_LE(p99, max) << name;
      EXPECT_LE(min, mean) << name;
      EXPECT_LE(mean, max) << name;
      EXPECT_NEAR(mean * static_cast<double>(role_steps.second), total, 1e-9 * total) << name;
    }
  }

  // recording.csv, metrics.json, scenario.yaml and run.json's deterministic part of two runs are the same bytes.
  void expect_same_outputs(const std::string& a, const std::string& b) const {
    for (const char* f : {"recording.csv", "metrics.json", "scenario.yaml"}) {
      EXPECT_EQ(testing::read_file(dir_ / a / f), testing::read_file(dir_ / b / f)) << f << ": " << a << " against " << b;
    }
    EXPECT_EQ(deterministic_run_json(a), deterministic_run_json(b));
  }
};

TEST_F(Timing, InOneProcessTimingJsonHasEveryComponentAndTheOtherFilesAreTheSameBytes) {
  const auto s = scenario("dobc.yaml", 2.0);
  const auto timed = run(s, "timed", {"--in-process", "--timing"});
  ASSERT_EQ(timed.exit_code, 0) << timed.output;
  const auto plain = run(s, "plain", {"--in-process"});
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  expect_every_component(timing("timed"));
  EXPECT_FALSE(fs::exists(dir_ / "timed/timing")) << "the components' files are merged, then removed";
  EXPECT_FALSE(fs::exists(dir_ / "plain/timing.json")) << "timing is opt-in";
  expect_same_outputs("timed", "plain");
  EXPECT_NE(timed.output.find("compute per step (timing.json)"), std::string::npos) << timed.output;

  // run.timing: on in the scenario does the same; a later run without timing in the same folder leaves no stale file.
  const auto keyed = write("keyed.yaml", "include: " + s + "\nrun: {timing: on}\n");
  const auto by_key = run(keyed, "key", {"--in-process"});
  ASSERT_EQ(by_key.exit_code, 0) << by_key.output;
  expect_every_component(timing("key"));
  const auto again = run(s, "key", {"--in-process"});
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_FALSE(fs::exists(dir_ / "key/timing.json")) << "an earlier run's timing.json passed for this run's";
  EXPECT_EQ(testing::read_file(dir_ / "key/recording.csv"), testing::read_file(dir_ / "plain/recording.csv"));
}

TEST_F(Timing, OverFastDdsEveryProcessReportsItsStepsAndTheOtherFilesAreTheSameBytes) {
  const auto s = scenario("dobc.yaml", 2.0);
  const auto timed = run(s, "timed", {"--domain", "226", "--timing"});
  ASSERT_EQ(timed.exit_code, 0) << timed.output;
  const auto plain = run(s, "plain", {"--domain", "226"});
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  expect_every_component(timing("timed"));
  EXPECT_FALSE(fs::exists(dir_ / "timed/timing"));
  EXPECT_FALSE(fs::exists(dir_ / "plain/timing.json"));
  expect_same_outputs("timed", "plain");
  // The same bytes as the same run in one process, as without timing.
  const auto one = run(s, "one", {"--in-process", "--timing"});
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_EQ(testing::read_file(dir_ / "timed/recording.csv"), testing::read_file(dir_ / "one/recording.csv"));
  EXPECT_EQ(testing::read_file(dir_ / "timed/metrics.json"), testing::read_file(dir_ / "one/metrics.json"));
}

// A killed component leaves no figures: it is listed as missing, the others still report theirs.
TEST_F(Timing, AKilledComponentIsMissingAndTheOthersReport) {
  const auto s = scenario("dobc.yaml", 4.0);
  const auto r = run(s, "killed", {"--domain", "227", "--timing", "--fault", "kill:dobc@800"});
  ASSERT_EQ(r.exit_code, 1) << r.output;
  const auto t = timing("killed");
  EXPECT_EQ(t["missing"], nlohmann::json::array({"dobc"})) << t.dump(2);
  for (const char* name : {"plant", "disturbance", "dob"}) {
    ASSERT_TRUE(t["components"].contains(name)) << name << "\n" << t.dump(2);
    EXPECT_GE(t["components"][name]["steps"].get<std::uint64_t>(), 800u) << name;
  }
  EXPECT_FALSE(t["components"].contains("dobc"));
}

TEST(TimingHelp, DobcsimRunHelpDescribesTiming) {
  const auto dir = testing::fresh_dir("timing-help");
  const auto r = testing::run({kBin + "/dobcsim-run", "--help"}, dir / "help.log");
  EXPECT_EQ(r.exit_code, 0);
  const auto at = r.output.find("--timing");
  ASSERT_NE(at, std::string::npos) << r.output;
  EXPECT_NE(r.output.find("timing.json", at), std::string::npos) << r.output;
  const auto c = testing::run({kBin + "/dobcsim-controller", "--help"}, dir / "controller.log");
  EXPECT_NE(c.output.find("--timing"), std::string::npos) << c.output;
}

}  // namespace
}  // namespace dobcsim
