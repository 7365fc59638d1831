// Runs that share a DDS domain are isolated by their run ids (DDS partition "dobcsim/<run id>"): several runs
// started together on one domain each give the bytes of the same run alone. Each test has its own domain ids.
#include "../runtime/test_support.h"
#include "dobcsim/util/exit_codes.h"
#include "process_test.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <memory>
#include <set>

namespace dobcsim {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kBin = DOBCSIM_BIN_DIR;

class Isolation : public testing::ProcessTest {
 protected:
  Isolation() : ProcessTest("isolation") {}
  std::vector<std::string> runner_args(const std::string& s, const fs::path& out, int domain) const {
    return {kBin + "/dobcsim-run", s, "--out", out.string(), "--domain", std::to_string(domain), "--no-plots", "-q"};
  }
};

TEST_F(Isolation, FourRunsStartedTogetherOnOneDomainEachGiveTheBytesOfTheRunAlone) {
  const std::vector<std::string> scenarios = {scenario("dobc.yaml", 3.0), scenario("robust.yaml", 3.0)};
  // Alone: one run at a time, on a domain of its own.
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const auto r = testing::run(runner_args(scenarios[i], dir_ / ("alone" + std::to_string(i)), 141), dir_ / "alone.log");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  // Together: four runners (two of each scenario, same names, same components) at once on domain 140.
  std::vector<std::unique_ptr<testing::Child>> runs;
  for (int j = 0; j < 4; ++j) {
    runs.push_back(std::make_unique<testing::Child>(runner_args(scenarios[j % 2], dir_ / ("together" + std::to_string(j)), 140),
                                                    dir_ / ("together" + std::to_string(j) + ".log")));
  }
  std::set<std::string> ids;
  for (int j = 0; j < 4; ++j) {
    const auto name = "together" + std::to_string(j);
    ASSERT_EQ(runs[j]->wait(180s), 0) << testing::read_file(dir_ / (name + ".log"));
    const auto alone = dir_ / ("alone" + std::to_string(j % 2));
    EXPECT_EQ(testing::read_file(dir_ / name / "recording.csv"), testing::read_file(alone / "recording.csv")) << name;
    EXPECT_EQ(testing::read_file(dir_ / name / "metrics.json"), testing::read_file(alone / "metrics.json")) << name;
    const auto j_run = nlohmann::json::parse(testing::read_file(dir_ / name / "run.json"));
    EXPECT_EQ(j_run["domain"], 140);
    ids.insert(j_run["run_id"].get<std::string>());
  }
  EXPECT_EQ(ids.size(), 4u) << "every run has its own id";
}

TEST_F(Isolation, AGivenRunIdIsUsedAndABadOneIsRefused) {
  const auto s = scenario("dobc.yaml", 0.5);
  const auto ok = testing::run({kBin + "/dobcsim-run", s, "--out", (dir_ / "ok").string(), "--domain", "142", "--run-id",
                                "lab-7.trial_2", "--no-plots"},
                               dir_ / "ok.log");
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("run lab-7.trial_2"), std::string::npos) << "the id is printed: " << ok.output;
  EXPECT_EQ(nlohmann::json::parse(testing::read_file(dir_ / "ok/run.json"))["run_id"], "lab-7.trial_2");

  const auto bad = testing::run({kBin + "/dobcsim-run", s, "--out", (dir_ / "bad").string(), "--run-id", "a*b"}, dir_ / "bad.log");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("run id 'a*b' is not valid"), std::string::npos) << bad.output;

  // A component needs the id of the run it joins.
  const auto none = testing::run({kBin + "/dobcsim-controller", "--scenario", s, "--name", "dobc", "--domain", "142"},
                                 dir_ / "none.log");
  EXPECT_EQ(none.exit_code, dobcsim::kExitBadInput) << none.output;  // one code for bad input everywhere (util/exit_codes.h)
  EXPECT_NE(none.output.find("no run id: pass --run-id"), std::string::npos) << none.output;
}

TEST_F(Isolation, TheNetworkProfileAndADiscoveryServerGiveTheLoopbackBytesOnAPlainHost) {
  const auto s = scenario("dobc.yaml", 2.0);
  const auto loopback = testing::run(runner_args(s, dir_ / "loopback", 143), dir_ / "loopback.log");
  ASSERT_EQ(loopback.exit_code, 0) << loopback.output;
  auto network_args = runner_args(s, dir_ / "network", 144);
  network_args.insert(network_args.end(), {"--dds-profile", "dobcsim.network"});  // every component gets it too
  const auto network = testing::run(network_args, dir_ / "network.log");
  ASSERT_EQ(network.exit_code, 0) << network.output;
  auto server_args = runner_args(s, dir_ / "server", 145);
  server_args.insert(server_args.end(), {"--start-discovery-server", "127.0.0.1:11845"});
  const auto server = testing::run(server_args, dir_ / "server.log");
  ASSERT_EQ(server.exit_code, 0) << server.output;
  EXPECT_NE(testing::read_file(dir_ / "server/logs/discovery-server.log").find("Server is running"), std::string::npos);
  for (const char* out : {"network", "server"}) {
    EXPECT_EQ(testing::read_file(dir_ / out / "recording.csv"), testing::read_file(dir_ / "loopback/recording.csv")) << out;
  }
  // Fast DDS 2.9.1 cannot do secure discovery through a server: refused before anything starts, with the way out.
  auto secure_args = server_args;
  secure_args.push_back("--secure");
  const auto refused = testing::run(secure_args, dir_ / "refused.log");
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("use --peers"), std::string::npos) << refused.output;
  const auto bad = testing::run({kBin + "/dobcsim-run", s, "--discovery-server", "10.0.0.300:11811"}, dir_ / "bad.log");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("expected HOST:PORT"), std::string::npos) << bad.output;
}

// A discovery server that is not there: the start times out naming it, and who had discovered nobody.
TEST_F(Isolation, AStartThroughADiscoveryServerThatIsNotThereTimesOutNamingTheServer) {
  auto args = runner_args(scenario("dobc.yaml", 1.0), dir_ / "absent", 179);
  args.insert(args.end(), {"--discovery-server", "127.0.0.1:11979", "--start-timeout", "3"});
  const auto r = testing::run(args, dir_ / "absent.log");
  EXPECT_EQ(r.exit_code, dobcsim::kExitFailed) << r.output;
  EXPECT_NE(r.output.find("FAILED: the components did not start within 3 s: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("plant (pid "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("): no status received"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("runner: reader dobcsim/record: 0 of 3 matched, not with observer 'dob', controller 'dobc' and plant"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("; discovery is through the server 127.0.0.1:11979 (--discovery-server), and no participant of the "
                          "run was discovered through it (is a Fast DDS discovery server, fast-discovery-server -i 0, running "
                          "at 127.0.0.1:11979 and reachable from every host?); no step was recorded"),
            std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(testing::read_file(dir_ / "absent/run.json"));
  EXPECT_NE(j["verdict"].get<std::string>().find("127.0.0.1:11979"), std::string::npos) << j.dump(1);
}

}  // namespace
}  // namespace dobcsim
