// Live swap, standby failover, timelines, manual joins and the real-time mode, over Fast DDS on loopback.
#include "../runtime/test_support.h"
#include "process_test.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <sstream>

namespace dobcsim {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kBin = DOBCSIM_BIN_DIR;

class Swap : public testing::ProcessTest {
 protected:
  Swap() : ProcessTest("swap", false) {}
  std::string scenario(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  testing::Completed run(std::vector<std::string> args, const std::string& log) {
    args.insert(args.begin(), kBin + "/dobcsim-run");
    return testing::run(args, dir_ / log);
  }
  nlohmann::json json(const fs::path& p) { return nlohmann::json::parse(testing::read_file(p)); }
  std::size_t lines(const fs::path& p) {
    const auto s = testing::read_file(p);
    return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
  }
};

// The A4D timeline demo, shortened: robust from 0, DOBC joins at 2 s, DOBC killed at 4 s, robust takes over.
std::string short_timeline() {
  return "include: " + testing::a4d("timeline.yaml") +
         "\ntime: {duration: 6}\nmetrics: {window_start: 1, estimate_window: 1}\n"
         "timeline:\n  - {at: 2.0, start: dobc}\n  - {at: 4.0, kill: dobc}\n";
}

TEST_F(Swap, AScriptedSwapHappensAtTheDocumentedStepsAndRerunsAreByteIdentical) {
  const auto s = scenario("timeline.yaml", short_timeline());
  const auto a = run({s, "--out", (dir_ / "a").string(), "--domain", "130", "-q", "--no-plots"}, "a.log");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const auto b = run({s, "--out", (dir_ / "b").string(), "--domain", "130", "-q", "--no-plots"}, "b.log");
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const auto c = run({s, "--out", (dir_ / "c").string(), "--in-process", "-q", "--no-plots"}, "c.log");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  const auto csv = testing::read_file(dir_ / "a/recording.csv");
  EXPECT_EQ(csv, testing::read_file(dir_ / "b/recording.csv")) << "rerun differs";
  EXPECT_EQ(csv, testing::read_file(dir_ / "c/recording.csv")) << "distributed differs from in-process";
  const auto m = json(dir_ / "a/metrics.json");
  ASSERT_EQ(m["switches"].size(), 2u) << m.dump(1);
  EXPECT_EQ(m["switches"][0]["step"], 2000);
  EXPECT_EQ(m["switches"][0]["from"], "robust");
  EXPECT_EQ(m["switches"][0]["to"], "dobc");
  EXPECT_EQ(m["switches"][1]["step"], 4000);
  EXPECT_EQ(m["switches"][1]["to"], "robust");
  // Bumpless: the raw command jumps, the applied input does not (it is blended out over 0.2 s).
  EXPECT_GT(double(m["switches"][0]["raw_jump_u"]), 10.0);
  EXPECT_LT(double(m["switches"][0]["applied_jump_u"]), 1e-9);
  EXPECT_LT(double(m["switches"][0]["max_step_du_after"]), double(m["switches"][0]["raw_jump_u"]) / 50);
  // Every step is present, the controller column says who drove the plant.
  EXPECT_EQ(lines(dir_ / "a/recording.csv"), 6001u);
  EXPECT_NE(csv.find("\n1999,"), std::string::npos);
  const auto row = [&](int k) {
    const auto at = csv.find("\n" + std::to_string(k) + ",");
    return csv.substr(at + 1, csv.find('\n', at + 1) - at - 1);
  };
  EXPECT_NE(row(1999).find(",robust,"), std::string::npos) << row(1999);
  EXPECT_NE(row(2000).find(",dobc,"), std::string::npos) << row(2000);
  EXPECT_NE(row(3999).find(",dobc,"), std::string::npos) << row(3999);
  EXPECT_NE(row(4000).find(",robust,"), std::string::npos) << row(4000);
}

TEST_F(Swap, SigkillOfTheActiveControllerWithAStandbyLosesNoStep) {
  const auto s = scenario("standby.yaml", "include: " + testing::a4d("standby.yaml") +
                                              "\ntime: {duration: 6}\nmetrics: {window_start: 1, estimate_window: 1}\n");
  const auto r = run({s, "--out", (dir_ / "sb").string(), "--domain", "131", "-q", "--no-plots", "--fault", "kill:dobc@2000"},
                     "sb.log");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("failed over"), std::string::npos) << r.output;
  EXPECT_EQ(lines(dir_ / "sb/recording.csv"), 6001u);
  const auto m = json(dir_ / "sb/metrics.json");
  ASSERT_EQ(m["switches"].size(), 1u);
  EXPECT_EQ(m["switches"][0]["from"], "dobc");
  EXPECT_EQ(m["switches"][0]["to"], "robust");
  EXPECT_GE(int(m["switches"][0]["step"]), 2000);
  for (int i = 0; i < 4; ++i) EXPECT_LT(double(m["states"][i]["peak_abs_all"]), 100.0) << "x" << i + 1 << " bounded";
  const auto run_json = json(dir_ / "sb/run.json");
  EXPECT_EQ(run_json["plant_loop"]["owner_switches"], 1);
  EXPECT_GT(double(run_json["plant_loop"]["last_takeover_ms"]), 0.0);
}

// A standby observer (the same observer (13) as a second process, `observer: [dob, dob2]`): SIGKILL the one in use
// and the controller takes the standby's estimate of the same step. Both compute the same bits, so the loop (x, u) is
// that of the undisturbed run; dob's cells are empty from where it stopped; without a standby the run fails.
TEST_F(Swap, SigkillOfTheObserverInUseWithAStandbyKeepsTheLoopsBytes) {
  const std::string base = "include: " + testing::a4d("dobc.yaml") +
                           "\nname: obs\ntime: {duration: 4}\nmetrics: {window_start: 1, estimate_window: 1}\n"
                           "observers:\n  dob2: {kind: disturbance, L: [[0, 0.1255, 0.0008, 0], [0, 0.6470, -0.0019, 0]]}\n";
  const auto s = scenario("obs.yaml", base + "controllers:\n  dobc: {observer: [dob, dob2]}\n");
  const auto r = run({s, "--out", (dir_ / "killed").string(), "--domain", "121", "-q", "--no-plots", "--fault", "kill:dob@1500"},
                     "killed.log");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("fell over to their standby observers"), std::string::npos) << r.output;
  const auto clean = run({s, "--out", (dir_ / "clean").string(), "--domain", "121", "-q", "--no-plots"}, "clean.log");
  ASSERT_EQ(clean.exit_code, 0) << clean.output;
  const auto rows = [](const fs::path& p) {
    std::vector<std::string> out;
    std::istringstream in(testing::read_file(p));
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
  };
  const auto a = rows(dir_ / "killed/recording.csv"), b = rows(dir_ / "clean/recording.csv");
  ASSERT_EQ(a.size(), 4001u);
  ASSERT_EQ(b.size(), 4001u);
  // Columns: step, t, x1..x4, y1..y4, u1, ucmd1, controller, d1, w1, w2, dob.dhat1, dob.what1, dob.what2, dob2...
  const auto cells = [](const std::string& row) {
    std::vector<std::string> out;
    std::stringstream in(row);
    for (std::string c; std::getline(in, c, ',');) out.push_back(c);
    if (!row.empty() && row.back() == ',') out.push_back("");
    return out;
  };
  const auto header = cells(a[0]);
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  ASSERT_LT(col("dob2.dhat1"), header.size());
  std::size_t first_empty = 0;
  for (std::size_t k = 1; k < a.size(); ++k) {
    const auto ca = cells(a[k]), cb = cells(b[k]);
    for (const char* c : {"x1", "x2", "x3", "x4", "u1", "dob2.dhat1"}) ASSERT_EQ(ca[col(c)], cb[col(c)]) << c << " at row " << k;
    if (first_empty == 0 && ca[col("dob.dhat1")].empty()) first_empty = k;
    if (first_empty != 0) {
      EXPECT_EQ(ca[col("dob.dhat1")], "") << "row " << k << ": dob ended before it";
    }
  }
  EXPECT_GE(first_empty, 1500u) << "dob was killed once 1500 steps were recorded";
  const auto runj = json(dir_ / "killed/run.json");
  EXPECT_NE(runj.dump().find("fell over"), std::string::npos) << runj.dump(1);

  const auto lone = scenario("lone.yaml", base);  // dobc reads dob only
  const auto f = run({lone, "--out", (dir_ / "lone").string(), "--domain", "121", "-q", "--no-plots", "--fault", "kill:dob@1500"},
                     "lone.log");
  EXPECT_NE(f.exit_code, 0) << f.output;
  EXPECT_NE(f.output.find("observer 'dob'"), std::string::npos) << f.output;
}

TEST_F(Swap, WithoutAStandbyTheRunnerStopsWithAVerdict) {
  const auto s = scenario("dobc.yaml", "include: " + testing::a4d("dobc.yaml") +
                                           "\ntime: {duration: 6}\nmetrics: {window_start: 1, estimate_window: 1}\n");
  const auto r = run({s, "--out", (dir_ / "ns").string(), "--domain", "132", "-q", "--no-plots", "--fault", "kill:dobc@1000"},
                     "ns.log");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("controller 'dobc'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no other controller is alive"), std::string::npos) << r.output;
}

// The observer dies while only the robust law drives (nobody reads it: the run goes on, with a note); the timeline
// then starts DOBC, which reads it: the run fails at once, naming the controller and the observer it lacks, not
// after a stall waiting for DOBC's first command (found by scripts/chaos, seed 11).
TEST_F(Swap, ATimelineStartOfAControllerWhoseObserverHasEndedFailsAtOnceNamingBoth) {
  const auto s = scenario("late.yaml", "include: " + testing::a4d("timeline.yaml") +
                                           "\ntime: {duration: 4}\nmetrics: {window_start: 1, estimate_window: 1}\n"
                                           "timeline:\n  - {at: 2.0, start: dobc}\n");
  const auto r = run({s, "--out", (dir_ / "late").string(), "--domain", "218", "-q", "--no-plots", "--fault", "kill:dob@500"},
                     "late.log");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("the timeline starts controller 'dobc' at step 2000 (t = 2 s), but no observer it reads runs any "
                          "more ('dob' has ended)"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("no progress"), std::string::npos) << r.output;
  const auto j = json(dir_ / "late/run.json");
  EXPECT_EQ(j["status"], "failed");
}

TEST_F(Swap, AControllerStartedByHandJoinsAtAStepBoundary) {
  const auto s = scenario("manual.yaml", "include: " + testing::a4d("timeline.yaml") +
                                             "\ntime: {duration: 25}\nmetrics: {window_start: 1, estimate_window: 1}\n"
                                             "timeline: null\ncontrollers: {dobc: {launch: manual}}\n");
  const auto out = dir_ / "man";
  testing::Child runner({kBin + "/dobcsim-run", s, "--out", out.string(), "--domain", "134", "--run-id", "manual-join", "-q",
                         "--no-plots"},
                        dir_ / "man.log");
  // Wait until the run is under way (the resolved scenario is written before the components start; the recording
  // is recording.csv.partial until the run ends).
  for (int i = 0; i < 100 && !fs::exists(out / "recording.csv.partial"); ++i) std::this_thread::sleep_for(100ms);
  std::this_thread::sleep_for(2s);
  testing::Child joiner({kBin + "/dobcsim-controller", "--scenario", (out / "scenario.yaml").string(), "--name", "dobc",
                         "--domain", "134", "--run-id", "manual-join"},
                        dir_ / "joiner.log");
  EXPECT_EQ(runner.wait(120s), 0) << testing::read_file(dir_ / "man.log");
  EXPECT_EQ(joiner.wait(10s), 0) << "the joiner exits when the run stops";
  const auto m = json(out / "metrics.json");
  ASSERT_EQ(m["switches"].size(), 1u) << m.dump(1);
  EXPECT_EQ(m["switches"][0]["to"], "dobc");
  const auto log = testing::read_file(dir_ / "man.log");
  EXPECT_NE(log.find("joins at the next step boundary"), std::string::npos);
  EXPECT_NE(log.find("--name dobc --domain 134 --run-id manual-join"), std::string::npos) << "the runner prints the join command";
}

TEST_F(Swap, AShortRealTimeRunCompletesAndReportsItsLatency) {
  const auto s = scenario("rt.yaml", "include: " + testing::a4d("dobc.yaml") +
                                         "\ntime: {duration: 2}\nmetrics: {window_start: 1, estimate_window: 0.5}\n");
  // Its quality depends on the shared machine: judged and reported (run.json "quality"), accepted here.
  const auto r = run({s, "--out", (dir_ / "rt").string(), "--domain", "133", "--realtime", "--no-plots", "--accept-degraded"}, "rt.log");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(lines(dir_ / "rt/recording.csv"), 2001u);
  const auto j = json(dir_ / "rt/run.json");
  EXPECT_EQ(j["mode"], "realtime");
  EXPECT_TRUE(j["quality"]["verdict"] == "ok" || j["quality"]["verdict"] == "degraded") << j["quality"].dump(1);
  EXPECT_NE(r.output.find(j["quality"]["verdict"] == "ok" ? "[a4d-dobc] OK: " : "[a4d-dobc] DEGRADED (accepted): "), std::string::npos)
      << r.output;
  // Figures are reported (the benchmark judges them; the machine is shared, so no timing is asserted here).
  EXPECT_GT(int(j["plant_loop"]["samples"]), 0);
  EXPECT_GT(double(j["plant_loop"]["latency_ms"]["p50"]), 0.0);
  EXPECT_GE(double(j["plant_loop"]["latency_ms"]["max"]), double(j["plant_loop"]["latency_ms"]["p99"]));
  EXPECT_NE(r.output.find("latency p50"), std::string::npos) << "the live view shows the latency";
  // Paced by the wall clock at 1/h: 2000 steps cannot take much less than 2 s.
  EXPECT_GT(double(j["wall_seconds"]), 1.9);
  // The loop's own time (release to the last row) is as paced, and part of the run's: the exit and files follow.
  EXPECT_GT(double(j["loop_seconds"]), 1.9);
  EXPECT_LE(double(j["loop_seconds"]), double(j["wall_seconds"]));
  EXPECT_NEAR(double(j["loop_steps_per_second"]), double(j["rows"]) / double(j["loop_seconds"]), 1e-9 * double(j["rows"]));
}

// run.priority and run.lock_memory: every component process tries SCHED_FIFO and mlockall before it makes its
// participant, and says what it got. As root it gets both; without the privilege it says what was refused and why,
// and runs on (a container without CAP_SYS_NICE): either way the run completes and each component's log says which.
TEST_F(Swap, ARealTimeRunWithSchedFifoAndLockedMemorySaysWhatItGot) {
  const auto s = scenario("fifo.yaml", "include: " + testing::a4d("dobc.yaml") +
                                           "\ntime: {duration: 1}\nmetrics: {window_start: 0.5, estimate_window: 0.5}\n"
                                           "run: {mode: realtime, priority: 10, lock_memory: on}\n");
  const auto r = run({s, "--out", (dir_ / "fifo").string(), "--domain", "122", "--no-plots", "-q", "--accept-degraded"}, "fifo.log");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* c : {"plant", "disturbance", "dob", "dobc"}) {
    const auto log = testing::read_file(dir_ / "fifo/logs" / (std::string(c) + ".log"));
    const bool granted = log.find("real time: SCHED_FIFO priority 10; memory locked") != std::string::npos;
    const bool refused = log.find("refused (") != std::string::npos;
    EXPECT_TRUE(granted || refused) << c << ": " << log;
  }
}

}  // namespace
}  // namespace dobcsim

namespace dobcsim {
namespace {

// In real time the plant must report its hold at a timeline step also when the last command came in time (no
// wake-up is due then): the run holds and the scripted start happens at its step (before the fix: no hold, and the
// run failed after the stall timeout).
TEST_F(Swap, ATimelineHoldsAndSwapsInRealTimeToo) {
  const auto s = scenario("rt-swap.yaml", "include: " + testing::a4d("timeline.yaml") +
                                              "\ntime: {duration: 3}\nmetrics: {window_start: 1, estimate_window: 1}\n"
                                              "timeline: [{at: 1.0, start: dobc}]\n");
  const auto r = run({s, "--out", (dir_ / "rt-swap").string(), "--domain", "135", "--realtime", "-q", "--no-plots", "--accept-degraded"},
                     "rt-swap.log");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = json(dir_ / "rt-swap/metrics.json");
  // The hold and the start are at the timeline's step; in real time the first commands of the newcomer may miss
  // their deadlines (the input is held), so the applied owner changes at that step or a few later.
  EXPECT_NE(r.output.find("(step 1000): start dobc"), std::string::npos) << r.output;
  ASSERT_GE(m["switches"].size(), 1u) << m.dump(1);
  EXPECT_EQ(m["switches"][0]["to"], "dobc");
  EXPECT_GE(m["switches"][0]["step"], 1000);
  EXPECT_LT(m["switches"][0]["step"], 1500);
}

}  // namespace
}  // namespace dobcsim
