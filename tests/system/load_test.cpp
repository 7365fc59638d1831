// Determinism under load: with every core busy (stress-ng), a live controller can be starved past its liveliness
// lease (200 ms). In lockstep that must change nothing: the plant drops a supervised controller only when the
// runner has seen its process end. Run serially (ctest RUN_SERIAL): the load would disturb other tests' timing.
#include "../runtime/test_support.h"
#include "process_test.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <signal.h>
#include <unistd.h>

#include <memory>

namespace dobcsim {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kBin = DOBCSIM_BIN_DIR;

class Load : public testing::ProcessTest {
 protected:
  Load() : ProcessTest("load") {}
};

std::string stress_ng() {
  for (const char* p : {"/usr/bin/stress-ng", "/bin/stress-ng"}) {
    if (::access(p, X_OK) == 0) return p;
  }
  return {};
}

TEST_F(Load, TenRerunsOfTheStandbyScenarioWithBothCoresLoadedAreByteIdentical) {
  const std::string stress = stress_ng();
  if (stress.empty()) GTEST_SKIP() << "stress-ng is not installed (scripts/install-deps.sh installs it)";
  const auto s = scenario("standby.yaml", 5.0);
  auto args = [&](const std::string& out, int domain) {
    return std::vector<std::string>{kBin + "/dobcsim-run", s, "--out", (dir_ / out).string(), "--domain", std::to_string(domain),
                                    "--no-plots", "-q"};
  };
  const auto quiet = testing::run(args("quiet", 119), dir_ / "quiet.log");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.output;
  const auto reference = testing::read_file(dir_ / "quiet/recording.csv");
  // Two CPU hogs, one per core, at the components' own priority, for the whole test (its folder in the command
  // line, so the fixture finds it if it were left behind).
  testing::Child load({stress, "--cpu", "2", "--timeout", "900", "--temp-path", dir_.string()}, dir_ / "stress.log");
  std::this_thread::sleep_for(500ms);
  int switches = 0;
  for (int i = 0; i < 10; ++i) {
    const std::string out = "loaded" + std::to_string(i);
    const auto r = testing::run(args(out, 119), dir_ / (out + ".log"));
    ASSERT_EQ(r.exit_code, 0) << out << ": " << r.output;
    EXPECT_EQ(testing::read_file(dir_ / out / "recording.csv"), reference) << out << " differs from the quiet run";
    const auto j = nlohmann::json::parse(testing::read_file(dir_ / out / "run.json"));
    switches += j["plant_loop"]["owner_switches"].get<int>();
  }
  EXPECT_EQ(switches, 0) << "the owner changed under load";
}

// The starvation made certain: the active controller's process is frozen (SIGSTOP) for 0.6 s, three leases, in
// the middle of the run, then let go on. Lockstep: no failover to the standby, the bytes of the undisturbed run.
TEST_F(Load, AnActiveControllerFrozenPastItsLeaseKeepsTheLoopInLockstep) {
  const auto s = scenario("standby.yaml", 20.0);
  auto args = [&](const std::string& out) {
    return std::vector<std::string>{kBin + "/dobcsim-run", s, "--out", (dir_ / out).string(), "--domain", "120", "--no-plots", "-q"};
  };
  const auto undisturbed = testing::run(args("undisturbed"), dir_ / "undisturbed.log");
  ASSERT_EQ(undisturbed.exit_code, 0) << undisturbed.output;
  testing::Child runner(args("frozen"), dir_ / "frozen.log");
  pid_t dobc = 0;
  for (int i = 0; i < 100 && dobc == 0; ++i) {
    std::this_thread::sleep_for(50ms);
    for (const auto& p : testing::processes_mentioning((dir_ / "frozen").string())) {
      if (p.find("dobcsim-controller") != std::string::npos && p.find("--name dobc ") != std::string::npos) dobc = std::stoi(p);
    }
  }
  ASSERT_NE(dobc, 0) << "controller 'dobc' not found";
  std::this_thread::sleep_for(1500ms);  // running by now (the run takes several seconds)
  ASSERT_EQ(::kill(dobc, SIGSTOP), 0);
  std::this_thread::sleep_for(600ms);
  ::kill(dobc, SIGCONT);
  ASSERT_EQ(runner.wait(120s), 0) << testing::read_file(dir_ / "frozen.log");
  EXPECT_EQ(testing::read_file(dir_ / "frozen/recording.csv"), testing::read_file(dir_ / "undisturbed/recording.csv"));
  const auto j = nlohmann::json::parse(testing::read_file(dir_ / "frozen/run.json"));
  EXPECT_EQ(j["plant_loop"]["owner_switches"], 0) << j.dump(1);
  // The lease did run out (so the test shows what it claims): the plant said so, and waited for the runner.
  EXPECT_NE(testing::read_file(dir_ / "frozen/logs/plant.log").find("lost liveliness"), std::string::npos)
      << testing::read_file(dir_ / "frozen/logs/plant.log");
}

// A stuck writer renewed (component.h, "Stuck writers"): the observer is frozen (SIGSTOP) for 2.2 s, under the
// runner's 3 s heartbeat limit, so the plant makes no progress for longer than the 1.5 s after which it replaces its
// output writer. The test cannot make Fast DDS's writer get stuck; it shows that a renewal keeps the run whole: the
// run completes with the bytes of the undisturbed run, and the plant said it renewed (a run that renewed nothing
// would not show the path it claims).
TEST_F(Load, AnObserverFrozenForTwoSecondsMakesThePlantRenewItsOutputWriterAndTheRunKeepsItsBytes) {
  const auto s = scenario("dobc.yaml", 20.0);
  auto args = [&](const std::string& out) {
    return std::vector<std::string>{kBin + "/dobcsim-run", s, "--out", (dir_ / out).string(), "--domain", "191", "--no-plots", "-q"};
  };
  const auto undisturbed = testing::run(args("undisturbed"), dir_ / "undisturbed.log");
  ASSERT_EQ(undisturbed.exit_code, 0) << undisturbed.output;
  testing::Child runner(args("frozen"), dir_ / "frozen.log");
  pid_t dob = 0;
  for (int i = 0; i < 100 && dob == 0; ++i) {
    std::this_thread::sleep_for(50ms);
    for (const auto& p : testing::processes_mentioning((dir_ / "frozen").string())) {
      if (p.find("dobcsim-observer") != std::string::npos) dob = std::stoi(p);
    }
  }
  ASSERT_NE(dob, 0) << "observer 'dob' not found";
  std::this_thread::sleep_for(1500ms);  // running by now (the run takes several seconds)
  ASSERT_EQ(::kill(dob, SIGSTOP), 0);
  std::this_thread::sleep_for(2200ms);
  ::kill(dob, SIGCONT);
  ASSERT_EQ(runner.wait(120s), 0) << testing::read_file(dir_ / "frozen.log");
  EXPECT_EQ(testing::read_file(dir_ / "frozen/recording.csv"), testing::read_file(dir_ / "undisturbed/recording.csv"));
  const auto plant_log = testing::read_file(dir_ / "frozen/logs/plant.log");
  EXPECT_NE(plant_log.find("renewed its dobcsim/plant/output writer"), std::string::npos) << plant_log;
  EXPECT_EQ(testing::read_file(dir_ / "undisturbed/logs/plant.log").find("renewed"), std::string::npos)
      << "the undisturbed run renewed a writer";
}

}  // namespace
}  // namespace dobcsim
