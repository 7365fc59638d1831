// Multi-process runs over Fast DDS on loopback: each test uses its own DDS domain id so tests can run in
// parallel; every process is stopped; nothing is left in /dev/shm.
#include "../runtime/test_support.h"
#include "dobcsim/record/reference.h"
#include "process_test.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace dobcsim {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kBin = DOBCSIM_BIN_DIR;

class Distributed : public testing::ProcessTest {
 protected:
  Distributed() : ProcessTest("dds") {}
  testing::Completed run(std::vector<std::string> args, const std::string& log = "run.log") {
    args.insert(args.begin(), kBin + "/dobcsim-run");
    return testing::run(args, dir_ / log);
  }
};

TEST_F(Distributed, FourProcessesGiveTheSameBytesAsOneProcessAndAsARerun) {
  const auto s = scenario("dobc.yaml", 3.0);
  const auto a = run({s, "--out", (dir_ / "a").string(), "--domain", "101", "--no-plots", "-q"}, "a.log");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const auto b = run({s, "--out", (dir_ / "b").string(), "--domain", "101", "--no-plots", "-q"}, "b.log");
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const auto c = run({s, "--out", (dir_ / "c").string(), "--in-process", "--no-plots", "-q"}, "c.log");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  const auto csv = testing::read_file(dir_ / "a/recording.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3001);  // header + 3000 steps
  EXPECT_EQ(csv, testing::read_file(dir_ / "b/recording.csv")) << "distributed rerun differs";
  EXPECT_EQ(csv, testing::read_file(dir_ / "c/recording.csv")) << "distributed differs from in-process";
  EXPECT_EQ(testing::read_file(dir_ / "a/metrics.json"), testing::read_file(dir_ / "c/metrics.json"));
  for (const char* f : {"scenario.yaml", "run.json", "logs/plant.log", "logs/dobc.log"}) EXPECT_TRUE(fs::exists(dir_ / "a" / f)) << f;
}

// The network model lives in the receiving components, so the processes apply the same realisation as one process.
TEST_F(Distributed, NetworkLinksGiveTheSameBytesInFourProcessesAsInOne) {
  const auto s = scenario("dobc.yaml", 2.0,
                          "network:\n  seed: 5\n  links:\n"
                          "    plant->observer: {loss: {gilbert_elliott: {p: 0.02, r: 0.3}}, on_missing: predict}\n"
                          "    observer->controller: {delay: {uniform: [0, 0.0035]}, loss: 0.1}\n"
                          "    controller->plant: {delay: {normal: {mean: 0.0015, std: 0.0005}}}\n");
  const auto a = run({s, "--out", (dir_ / "a").string(), "--domain", "103", "--no-plots", "-q"}, "a.log");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const auto c = run({s, "--out", (dir_ / "c").string(), "--in-process", "--no-plots", "-q"}, "c.log");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  for (const char* f : {"recording.csv", "network.csv", "metrics.json"}) {
    EXPECT_EQ(testing::read_file(dir_ / "a" / f), testing::read_file(dir_ / "c" / f)) << f;
  }
  EXPECT_NE(testing::read_file(dir_ / "a/metrics.json").find("\"dob->dobc\""), std::string::npos);
}

// A component that someone stopped (SIGSTOP) dies with a runner that is killed: no orphan waits forever. The runner
// shares the test's process group, as one started by a script does; so the kernel does not wake the stopped
// orphan (it sends SIGHUP and SIGCONT only when a process group is orphaned).
TEST_F(Distributed, AStoppedComponentDiesWithAKilledRunner) {
  const auto s = scenario("dobc.yaml", 120.0);
  testing::Child runner({kBin + "/dobcsim-run", s, "--out", (dir_ / "k").string(), "--domain", "104", "--no-plots", "-q"},
                        dir_ / "k.log", /*own_group=*/false);
  pid_t observer = -1;
  for (int i = 0; i < 300 && observer < 0; ++i) {
    for (const auto& p : testing::processes_mentioning(dir_.string())) {
      if (p.find("dobcsim-observer") != std::string::npos) observer = std::stoi(p.substr(0, p.find(':')));
    }
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_GT(observer, 0) << "the observer never started";
  std::this_thread::sleep_for(500ms);
  ASSERT_EQ(::kill(observer, SIGSTOP), 0);
  ASSERT_EQ(::kill(runner.pid(), SIGKILL), 0);
  runner.wait(5000ms);
  bool gone = false;
  for (int i = 0; i < 100 && !gone; ++i) {
    gone = testing::processes_mentioning(dir_.string()).empty();
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_TRUE(gone) << "left behind: " << (gone ? "" : testing::processes_mentioning(dir_.string()).front());
  if (!gone) {  // do not leave it for the next test
    ::kill(observer, SIGKILL);
    for (const auto& p : testing::processes_mentioning(dir_.string())) ::kill(std::stoi(p.substr(0, p.find(':'))), SIGKILL);
  }
}

TEST_F(Distributed, ComparisonRunsBothLoopsWritesPlotsAndMeetsTheAccuracyTable) {
  const auto robust = testing::a4d("robust.yaml"), dobc = testing::a4d("dobc.yaml");
  const auto r = run({robust, dobc, "--out", (dir_ / "cmp").string(), "--domain", "102", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"a4d-robust/states.png", "a4d-robust/estimate.png", "a4d-dobc/states.png", "a4d-dobc/estimate.png",
                        "comparison_states.png"}) {
    EXPECT_GT(fs::file_size(dir_ / "cmp" / f), 10000u) << f;
  }
  const auto table = testing::read_file(dir_ / "cmp/comparison.md");
  EXPECT_NE(table.find("| a4d-robust |"), std::string::npos) << table;
  EXPECT_NE(table.find("| a4d-dobc |"), std::string::npos) << table;
  // Item 7 on the distributed 20 s runs: within 5 % of the continuous-time reference.
  for (const auto& [file, name, controller] : {std::tuple{"robust.yaml", "a4d-robust", "robust"}, std::tuple{"dobc.yaml", "a4d-dobc", "dobc"}}) {
    const auto s = config::load_scenario(testing::a4d(file));
    const auto ref = record::compute_metrics(record::simulate_reference(s, controller), s.time.duration, s.metrics.window_start,
                                             s.metrics.estimate_window);
    const auto got = nlohmann::json::parse(testing::read_file(dir_ / "cmp" / name / "metrics.json"));
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_NEAR(double(got["states"][i]["peak_abs"]), ref.states[i].peak_abs, 0.05 * ref.states[i].peak_abs) << name << i;
      EXPECT_NEAR(double(got["states"][i]["rms"]), ref.states[i].rms, 0.05 * ref.states[i].rms) << name << i;
    }
  }
  const auto d = nlohmann::json::parse(testing::read_file(dir_ / "cmp/a4d-dobc/metrics.json"));
  EXPECT_LE(double(d["estimates"]["dob"]["max_abs_error"]), 0.03);
}

// Item 9: a component that dies is named, the others are stopped, the recording keeps every complete step.
TEST_F(Distributed, KillingAnyComponentIsReportedAndTheRecordingKept) {
  const auto s = scenario("dobc.yaml", 4.0);
  int domain = 110;
  for (const std::string who : {"plant", "disturbance", "dob", "dobc"}) {
    const auto out = dir_ / ("kill-" + who);
    const auto r = run({s, "--out", out.string(), "--domain", std::to_string(domain++), "--no-plots", "-q", "--fault",
                        "kill:" + who + "@800"}, "kill-" + who + ".log");
    EXPECT_EQ(r.exit_code, 1) << who << "\n" << r.output;
    const std::string named = (who == "plant" || who == "disturbance") ? who + " (pid" : "'" + who + "' (pid";
    EXPECT_NE(r.output.find(named), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("killed by signal 9"), std::string::npos) << r.output;
    const auto csv = testing::read_file(out / "recording.csv");
    const auto rows = std::count(csv.begin(), csv.end(), '\n') - 1;
    EXPECT_GE(rows, 800) << who;
    EXPECT_LT(rows, 4000) << who;
    EXPECT_EQ(csv.back(), '\n') << "a partial row was written";
    const auto verdict = nlohmann::json::parse(testing::read_file(out / "run.json"));
    EXPECT_EQ(verdict["status"], "failed");
    EXPECT_EQ(int(verdict["rows"]), rows);
    EXPECT_FALSE(fs::exists(out / "metrics.json")) << "metrics of an incomplete run";
  }
}

TEST_F(Distributed, AComponentThatStopsAnsweringIsNamed) {
  const auto r = run({scenario("dobc.yaml", 4.0), "--out", (dir_ / "stop").string(), "--domain", "115", "--no-plots", "-q",
                      "--fault", "stop:dob@500"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("observer 'dob'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("stopped answering"), std::string::npos) << r.output;
}

TEST_F(Distributed, UninvitedParticipantsAreDroppedCountedAndChangeNothing) {
  const auto s = scenario("dobc.yaml", 20.0);
  const auto clean = run({s, "--out", (dir_ / "clean").string(), "--domain", "116", "--run-id", "clean", "--no-plots", "-q"},
                         "clean.log");
  ASSERT_EQ(clean.exit_code, 0) << clean.output;
  testing::Child runner({kBin + "/dobcsim-run", s, "--out", (dir_ / "attacked").string(), "--domain", "116", "--run-id", "attacked",
                         "--no-plots", "-q"},
                        dir_ / "attacked.log");
  std::this_thread::sleep_for(1000ms);
  const std::string qos = testing::source_dir() + "/config/dds/dobcsim_qos.xml";
  std::vector<std::unique_ptr<testing::Child>> rogues;
  for (const char* kind : {"nan-estimate", "control", "short-control"}) {
    rogues.push_back(std::make_unique<testing::Child>(
        std::vector<std::string>{kBin + "/dobcsim-rogue", "--domain", "116", "--run-id", "attacked", "--qos", qos, "--kind", kind},
        dir_ / (std::string("rogue-") + kind + ".log")));
  }
  // A second controller under the name of the run's own (a typo in a join command), started by hand.
  testing::Child impostor({kBin + "/dobcsim-controller", "--scenario", (dir_ / "attacked/scenario.yaml").string(), "--name", "dobc",
                           "--domain", "116", "--run-id", "attacked"},
                          dir_ / "impostor.log");
  EXPECT_EQ(impostor.wait(30s), 2) << testing::read_file(dir_ / "impostor.log");
  EXPECT_NE(testing::read_file(dir_ / "impostor.log").find("refused by the runner: the run already has a controller named 'dobc'"),
            std::string::npos)
      << testing::read_file(dir_ / "impostor.log");
  for (auto& r : rogues) EXPECT_EQ(r->wait(30s), 0);
  // The impostor was never admitted, so it never opened a data endpoint: the stranger's estimates reached the run's
  // one estimate reader (controller 'dobc'), not a second one.
  EXPECT_NE(testing::read_file(dir_ / "rogue-nan-estimate.log").find("matched readers: 1\n"), std::string::npos)
      << testing::read_file(dir_ / "rogue-nan-estimate.log");
  ASSERT_EQ(runner.wait(60s), 0) << testing::read_file(dir_ / "attacked.log");
  EXPECT_EQ(testing::read_file(dir_ / "attacked/recording.csv"), testing::read_file(dir_ / "clean/recording.csv"))
      << "an uninvited participant changed the recording";
  EXPECT_EQ(testing::read_file(dir_ / "attacked/metrics.json"), testing::read_file(dir_ / "clean/metrics.json"));
  const auto j = nlohmann::json::parse(testing::read_file(dir_ / "attacked/run.json"));
  EXPECT_GT(j["dropped"]["unbound"].value("dobcsim/control", 0), 0) << j.dump(1);
  EXPECT_GT(j["dropped"]["malformed"].value("dobcsim/estimate", 0), 0) << j.dump(1);
  ASSERT_EQ(j["refused"].size(), 1u) << j.dump(1);
  EXPECT_EQ(j["refused"][0]["name"], "dobc");
  const auto c = nlohmann::json::parse(testing::read_file(dir_ / "clean/run.json"));
  EXPECT_TRUE(c["dropped"]["unbound"].empty() && c["dropped"]["malformed"].empty()) << c.dump(1);
}

TEST_F(Distributed, ASignalWhileTheRunIsStillBeingSetUpStopsTheRunnerAtOnce) {
  // A user component whose --check never ends (as a slow load would): the runner is still setting up the run.
  const auto law = dir_ / "hanging-law";
  std::ofstream(law) << "#!/bin/sh\nexec tail -f \"$0\"\n";  // hangs, its command line naming the file
  fs::permissions(law, fs::perms::owner_all);
  const auto s = scenario("dobc.yaml", 1.0, "controllers:\n  mine: {component: " + law.string() + ", launch: manual}\n");
  testing::Child runner({kBin + "/dobcsim-run", s, "--out", (dir_ / "out").string(), "--domain", "118", "--no-plots", "-q"},
                        dir_ / "runner.log", false);
  std::this_thread::sleep_for(1500ms);
  ASSERT_FALSE(testing::processes_mentioning(law.string()).empty()) << "the check should be running";
  ::kill(runner.pid(), SIGINT);
  EXPECT_EQ(runner.wait(5s), 128 + SIGINT) << testing::read_file(dir_ / "runner.log");
  EXPECT_NE(testing::read_file(dir_ / "runner.log").find("stopped by signal 2 (SIGINT)"), std::string::npos)
      << testing::read_file(dir_ / "runner.log");
  for (int i = 0; i < 50 && !testing::processes_mentioning(law.string()).empty(); ++i) std::this_thread::sleep_for(100ms);
  EXPECT_TRUE(testing::processes_mentioning(law.string()).empty()) << "the component's check must end with the runner";
}

// A component that fails while starting (its --check passed): the verdict names it and quotes the line of its log
// that says why (runtime::error_line), with the log's name; the others are stopped.
TEST_F(Distributed, AComponentThatFailsWhileStartingIsNamedWithTheErrorLineOfItsLog) {
  const auto law = dir_ / "failing-law";
  std::ofstream(law) << "#!/bin/sh\nfor a in \"$@\"; do [ \"$a\" = --check ] && exit 0; done\n"
                        "echo 'loading the gains'\necho 'failing-law: error: cannot open /nonexistent/gains.csv' >&2\n"
                        "echo 'giving up'\nexit 1\n";
  fs::permissions(law, fs::perms::owner_all);
  const auto s = scenario("dobc.yaml", 1.0, "controllers:\n  dobc: null\n  mine: {component: " + law.string() + ", observer: dob}\n");
  const auto r = run({s, "--out", (dir_ / "out").string(), "--domain", "171", "--no-plots", "-q"}, "fails.log");
  EXPECT_EQ(r.exit_code, kExitFailed) << r.output;
  const std::string quoted = "exited with code 1; its log says: \"failing-law: error: cannot open /nonexistent/gains.csv\" (" +
                             (dir_ / "out/logs/mine.log").string() + ")";
  EXPECT_NE(r.output.find("FAILED: controller 'mine' (pid "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(quoted), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(testing::read_file(dir_ / "out/run.json"));
  EXPECT_NE(j["verdict"].get<std::string>().find(quoted), std::string::npos) << j.dump(1);
  EXPECT_NE(testing::read_file(dir_ / "out/logs/mine.log").find("giving up"), std::string::npos) << "the whole log is kept";

  // A wrapper (--wrap) that fails before it starts the component: named with the component, its last line quoted.
  const auto wrapper = dir_ / "enter-lab";
  std::ofstream(wrapper) << "#!/bin/sh\necho \"enter-lab: cannot enter the namespace lab-a\"\nexit 2\n";
  fs::permissions(wrapper, fs::perms::owner_all);
  const auto w = run({scenario("dobc.yaml", 1.0), "--out", (dir_ / "wrapped").string(), "--domain", "171", "--no-plots", "-q",
                      "--wrap", "plant=" + wrapper.string()},
                     "wrapped.log");
  EXPECT_EQ(w.exit_code, kExitFailed) << w.output;
  EXPECT_NE(w.output.find("FAILED: plant (pid "), std::string::npos) << w.output;
  EXPECT_NE(w.output.find(", started under the wrapper '" + wrapper.string() + "') exited with code 2; its log says: \"enter-lab: "
                          "cannot enter the namespace lab-a\" (" + (dir_ / "wrapped/logs/plant.log").string() + ")"),
            std::string::npos) << w.output;
}

TEST_F(Distributed, BadInputsGiveAClearErrorAndStartNothing) {
  const auto bad = dir_ / "bad.yaml";
  std::ofstream(bad) << "include: " << testing::a4d("dobc.yaml") << "\ntime: {step: 0.001, duration: [1, 2}\n";
  const auto malformed = run({bad.string(), "--out", (dir_ / "m").string()}, "malformed.log");
  EXPECT_EQ(malformed.exit_code, 2) << malformed.output;
  EXPECT_NE(malformed.output.find("bad.yaml:2:"), std::string::npos) << malformed.output;
  EXPECT_NE(malformed.output.find("malformed YAML"), std::string::npos) << malformed.output;

  const auto missing = run({scenario("dobc.yaml", 1.0), "--out", (dir_ / "x").string(), "--bin-dir", "/nonexistent",
                            "--domain", "117"}, "missing.log");
  EXPECT_EQ(missing.exit_code, 3) << missing.output;
  EXPECT_NE(missing.output.find("/nonexistent/dobcsim-plant"), std::string::npos) << missing.output;

  const auto unknown = run({"--domain", "999", scenario("dobc.yaml", 1.0)}, "unknown.log");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  const auto help = run({"--help"}, "help.log");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("--in-process"), std::string::npos);
  for (const char* svc : {"dobcsim-plant", "dobcsim-disturbance", "dobcsim-observer", "dobcsim-controller"}) {
    const auto h = testing::run({kBin + "/" + svc, "--help"}, dir_ / "svc-help.log");
    EXPECT_EQ(h.exit_code, 0) << svc;
    EXPECT_NE(h.output.find("--scenario"), std::string::npos) << svc;
  }
}

}  // namespace
// Every catchable stop signal is a verdict (issue: a closed terminal's SIGHUP killed the runner with no verdict):
// SIGHUP, SIGQUIT and SIGPIPE to a runner in the middle of a run end it as SIGINT does — a named verdict, exit
// kExitInterrupted (130), run.json written, the rows recorded so far kept — and nothing is left running.
TEST_F(Distributed, SighupSigquitAndSigpipeEndARunWithAVerdictAsSigintDoes) {
  int domain = 119;
  for (const int sig : {SIGHUP, SIGQUIT, SIGPIPE}) {
    const std::string name = "sig" + std::to_string(sig);
    const auto s = scenario("dobc.yaml", 20.0);
    testing::Child runner({kBin + "/dobcsim-run", s, "--out", (dir_ / name).string(), "--domain", std::to_string(domain++),
                           "--no-plots", "-q"},
                          dir_ / (name + ".log"), false);
    const auto csv = dir_ / name / "recording.csv.partial";
    for (int i = 0; i < 200 && (!fs::exists(csv) || fs::file_size(csv) < 20000); ++i) std::this_thread::sleep_for(50ms);
    ASSERT_TRUE(fs::exists(csv)) << testing::read_file(dir_ / (name + ".log"));
    ::kill(runner.pid(), sig);
    EXPECT_EQ(runner.wait(30s), 130) << name << "\n" << testing::read_file(dir_ / (name + ".log"));
    const std::string log = testing::read_file(dir_ / (name + ".log"));
    EXPECT_NE(log.find("interrupted (signal " + std::to_string(sig) + " (SIG"), std::string::npos) << log;
    ASSERT_TRUE(fs::exists(dir_ / name / "run.json")) << log;
    const auto j = nlohmann::json::parse(testing::read_file(dir_ / name / "run.json"));
    EXPECT_NE(j["verdict"].get<std::string>().find("interrupted"), std::string::npos) << j.dump(1);
    EXPECT_GT(j["rows"].get<long>(), 0) << j.dump(1);
  }
}

}  // namespace dobcsim
