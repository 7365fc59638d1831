// The runner's pure parts, each transition alone: the Roster (roster.h), Admission (admission.h), the heartbeat
// and progress watches (watch.h) and the reports (run_report.h). No clock, no messages, no processes.
#include "dobcsim/orchestrator/admission.h"
#include "dobcsim/orchestrator/roster.h"
#include "dobcsim/orchestrator/run_report.h"
#include "dobcsim/orchestrator/watch.h"
#include "dobcsim/util/exit_codes.h"
#include "test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>

#include <filesystem>
#include <fstream>

namespace dobcsim::services {
namespace {
using runtime::Role;
using runtime::Topic;

// A4D with two observers (dob, and its standby dob2), a DOBC controller started with the run and reading
// [dob, dob2], a robust one the timeline starts, and a manual one.
config::Scenario roster_scenario() {
  const auto dir = std::filesystem::temp_directory_path() / "dobcsim-runner-parts";
  std::filesystem::create_directories(dir);
  const auto path = dir / "roster.yaml";
  std::ofstream(path) << "include: " << testing::a4d("a4d.yaml") << R"(
name: roster
observers:
  dob2: {kind: disturbance, L: [[0, 0.1255, 0.0008, 0], [0, 0.6470, -0.0019, 0]]}
controllers:
  dobc: {law: dobc, K: [[2.3165, 9.9455, 4.0004, 13.8525]], observer: [dob, dob2], strength: 20}
  late: {law: state_feedback, K: [[2.3165, 9.9455, 4.0004, 13.8525]], strength: 10, launch: timeline}
  hand: {law: state_feedback, K: [[2.3165, 9.9455, 4.0004, 13.8525]], strength: 30, launch: manual}
timeline:
  - {at: 1.0, start: late}
)";
  return config::load_scenario(path.string());
}

std::vector<std::string> member_names(const Roster& r) {
  std::vector<std::string> v;
  for (const auto& m : r.members()) v.push_back(m.name);
  return v;
}

TEST(Roster, StartsWithTheInitialComponentsAndTheControllersLaunchedWithThem) {
  const auto s = roster_scenario();
  const Roster r(s, LaunchKind::Process);
  EXPECT_TRUE(r.runs("plant") && r.runs("disturbance") && r.runs("dob") && r.runs("dob2") && r.runs("dobc"));
  EXPECT_FALSE(r.runs("late"));
  EXPECT_FALSE(r.runs("hand"));
  EXPECT_EQ(member_names(r), std::vector<std::string>{"dobc"});
  EXPECT_TRUE(r.members()[0].supervised);
  EXPECT_EQ(r.members()[0].strength, 20);
  EXPECT_TRUE(r.supervised("late"));
  EXPECT_FALSE(r.supervised("hand"));  // started by hand: fails over on its lease
  EXPECT_FALSE(Roster(s, LaunchKind::External).supervised("dobc"));
  EXPECT_TRUE(r.admissible("dobc") && r.admissible("hand"));
  EXPECT_FALSE(r.admissible("late"));  // not started yet
  EXPECT_FALSE(r.admissible("nobody"));
}

TEST(Roster, ATimelineStartJoinsAtTheResumeAndAStopIsJudgedBySignal) {
  const auto s = roster_scenario();
  Roster r(s, LaunchKind::Process);
  r.start(find_component(s, Role::Controller, "late"));
  EXPECT_TRUE(r.runs("late"));
  EXPECT_EQ(r.launched().count("late"), 1u);
  EXPECT_EQ(member_names(r), std::vector<std::string>{"dobc"});  // not before the resume
  r.admit_joiners();
  EXPECT_EQ(member_names(r), (std::vector<std::string>{"dobc", "late"}));
  r.admit_joiners();  // joining is cleared: nobody is added twice
  EXPECT_EQ(r.members().size(), 2u);

  r.end("late", /*kill=*/false);
  EXPECT_FALSE(r.runs("late"));
  EXPECT_EQ(member_names(r), std::vector<std::string>{"dobc"});
  EXPECT_FALSE(r.exits_done());
  auto out = r.exit("late", kExitStopped, false, false);
  EXPECT_EQ(out.kind, ExitKind::AsAsked);
  EXPECT_FALSE(out.killed_by_timeline);
  EXPECT_TRUE(r.exits_done());

  r.start(find_component(s, Role::Controller, "late"));
  r.end("late", /*kill=*/true);
  out = r.exit("late", kExitOk, false, false);  // a kill that ended with 0: said, not a fault
  EXPECT_EQ(out.kind, ExitKind::NotAsAsked);
  EXPECT_TRUE(out.killed_by_timeline);
  r.start(find_component(s, Role::Controller, "late"));  // a new process forgets the kill
  r.end("late", false);
  EXPECT_EQ(r.exit("late", 128 + SIGKILL, false, false).kind, ExitKind::NotAsAsked);
  EXPECT_EQ(r.exit("late", 0, false, false).kind, ExitKind::AsAsked);
  EXPECT_TRUE(Roster(s, LaunchKind::External).exits_done());
}

TEST(Roster, AStartAndAStopAtTheSameHoldNeverJoins) {
  const auto s = roster_scenario();
  Roster r(s, LaunchKind::Process);
  r.start(find_component(s, Role::Controller, "late"));
  r.end("late", false);
  r.admit_joiners();
  EXPECT_EQ(member_names(r), std::vector<std::string>{"dobc"});
}

TEST(Roster, AControllerThatDiesFailsOverOnlyWhileAnotherIsAliveAndReportedNoFailure) {
  const auto s = roster_scenario();
  {
    Roster r(s, LaunchKind::Process);
    r.start(find_component(s, Role::Controller, "late"));
    r.admit_joiners();
    const auto out = r.exit("dobc", 128 + SIGKILL, false, false);
    EXPECT_EQ(out.kind, ExitKind::ControllerFailedOver);
    EXPECT_EQ(member_names(r), std::vector<std::string>{"late"});  // its death is confirmed: dropped
    EXPECT_EQ(r.live_members(), 1u);
    const auto last = r.exit("late", 1, false, false);
    EXPECT_EQ(last.kind, ExitKind::Fatal);
    EXPECT_TRUE(last.no_controller_left);
  }
  {
    Roster r(s, LaunchKind::Process);
    r.start(find_component(s, Role::Controller, "late"));
    r.admit_joiners();
    EXPECT_EQ(r.exit("dobc", 1, false, /*reported_failure=*/true).kind, ExitKind::Fatal);
  }
  {
    Roster r(s, LaunchKind::Process);
    EXPECT_EQ(r.exit("dobc", 0, /*finishing=*/true, false).kind, ExitKind::AtFinish);
    EXPECT_EQ(r.exit("plant", 1, /*finishing=*/true, false).kind, ExitKind::Fatal);  // finishing, but not with 0
    EXPECT_FALSE(r.exit("plant", 1, true, false).no_controller_left);
  }
}

TEST(Roster, AnObserverThatDiesFailsOverOnlyIfEveryControllerReadingItHasAStandbyThatRuns) {
  const auto s = roster_scenario();
  Roster r(s, LaunchKind::Process);
  EXPECT_EQ(r.exit("dob", 128 + SIGKILL, false, false).kind, ExitKind::ObserverFailedOver);
  EXPECT_EQ(r.exit("dob2", 128 + SIGKILL, false, false).kind, ExitKind::Fatal);  // dobc has none left
  Roster q(s, LaunchKind::Process);
  EXPECT_EQ(q.exit("dob", 1, false, /*reported_failure=*/true).kind, ExitKind::Fatal);
  EXPECT_TRUE(q.ended_observers_of("dobc").empty());  // dob2 still runs
  q.exit("dob2", 9, false, false);
  EXPECT_EQ(q.ended_observers_of("dobc"), (std::vector<std::string>{"dob", "dob2"}));
  EXPECT_TRUE(q.ended_observers_of("late").empty());  // it reads no observer
}

TEST(Roster, AManualControllerAppearsOnceAndOthersNever) {
  const auto s = roster_scenario();
  Roster r(s, LaunchKind::Process);
  EXPECT_FALSE(r.appear("late"));  // launched by the timeline, not by hand
  EXPECT_FALSE(r.appear("dobc"));  // already running
  EXPECT_TRUE(r.appear("hand"));
  EXPECT_TRUE(r.runs("hand"));
  EXPECT_FALSE(r.appear("hand"));
  r.admit_joiners();
  ASSERT_EQ(member_names(r), (std::vector<std::string>{"dobc", "hand"}));
  EXPECT_FALSE(r.members()[1].supervised);
  r.exit("hand", 0, false, false);
  EXPECT_FALSE(r.appear("hand"));  // it has exited: it does not come back
  EXPECT_FALSE(r.admissible("hand"));
}

TEST(Admission, TheFirstStatusBindsAndEveryOtherClaimIsRefusedWithItsReason) {
  Admission a;
  auto r = a.admit("plant", Role::Plant, 100, "P1", true, 100);
  EXPECT_EQ(r.decision, AdmissionDecision::Admitted);
  EXPECT_EQ(a.admit("plant", Role::Plant, 100, "P1", true, 100).decision, AdmissionDecision::Member);
  r = a.admit("plant", Role::Plant, 101, "P2", true, 100);
  EXPECT_EQ(r.decision, AdmissionDecision::Refused);
  EXPECT_EQ(r.reason, RefusalReason::NameTaken);
  EXPECT_EQ(a.admit("plant", Role::Plant, 101, "P2", true, 100).decision, AdmissionDecision::Ignored);  // refused before
  r = a.admit("ghost", Role::Controller, 7, "P3", false, 0);
  EXPECT_EQ(r.reason, RefusalReason::NotWaiting);
  r = a.admit("dob", Role::Observer, 300, "P4", true, 200);
  EXPECT_EQ(r.reason, RefusalReason::NotTheProcess);
  EXPECT_EQ(r.launched_pid, 200);
  EXPECT_EQ(a.admit("dob", Role::Observer, 200, "P5", true, 200).decision, AdmissionDecision::Admitted);
  EXPECT_EQ(a.admit("hand", Role::Controller, 9, "P6", true, 0).decision, AdmissionDecision::Admitted);  // not launched: any pid
  ASSERT_EQ(a.refused().size(), 3u);
  EXPECT_EQ(a.refused()[0].identity, "P2");
  const auto b = a.bindings();
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[0].name, "dob");  // by name
  EXPECT_EQ(b[0].identity, "P5");
}

TEST(Admission, ARetiredMembersSamplesStayItsOwnButItsStatusIsIgnored) {
  Admission a;
  a.admit("dob", Role::Observer, 200, "P1", true, 200);
  EXPECT_TRUE(a.bound_writer("P1", Topic::Estimate));
  EXPECT_FALSE(a.bound_writer("P1", Topic::Control));  // an observer does not write u
  EXPECT_FALSE(a.bound_writer("P9", Topic::Estimate));
  EXPECT_EQ(a.member_of("P1"), "dob");
  a.retire("dob");
  EXPECT_TRUE(a.bound_writer("P1", Topic::Estimate));  // its last rows, after its exit
  EXPECT_EQ(a.member_of("P1"), "?");
  EXPECT_EQ(a.admit("dob", Role::Observer, 200, "P1", true, 200).decision, AdmissionDecision::Ignored);
  EXPECT_EQ(a.admit("dob", Role::Observer, 201, "P2", true, 201).decision, AdmissionDecision::Admitted);  // a new start
  EXPECT_TRUE(a.bindings().size() == 1 && a.bindings()[0].identity == "P2");
}

TEST(HeartbeatWatch, ASilenceLongerThanTheTimeoutIsNamedUnlessTheRunnerWasNotListening) {
  HeartbeatWatch w(3.0, 0.0);
  const auto all = [](const std::string&) { return true; };
  w.heard("dob", 0.5);
  w.heard("plant", 1.0);
  for (double t = 0.0; t <= 3.5; t += 0.05) w.tick(t);
  EXPECT_FALSE(w.silent(3.5, all));
  w.tick(3.55);
  const auto s = w.silent(3.55, all);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->name, "dob");
  EXPECT_NEAR(s->seconds, 3.05, 1e-12);
  EXPECT_FALSE(w.silent(3.55, [](const std::string& n) { return n != "dob"; }));  // exited: not watched
  // The runner itself was stopped for 10 s: a tick after a gap > timeout / 3 restarts the listening.
  w.tick(13.6);
  EXPECT_FALSE(w.silent(13.6, all));
  EXPECT_FALSE(w.silent(16.5, all));
  const auto late = w.silent(16.61, all);
  ASSERT_TRUE(late);
  EXPECT_EQ(late->name, "dob");
  w.heard("dob", 16.6);
  EXPECT_EQ(w.silent(16.61, all)->name, "plant");
}

TEST(ProgressWatch, ProgressIsABatchOfRowsOrEveryRowLeftBeforeTheTarget) {
  ProgressWatch p(50);
  p.restart(1.0);
  p.observe(49, 1000, 2.0);
  EXPECT_DOUBLE_EQ(p.since(2.0), 1.0);  // 49 rows: a crawl, not progress
  p.observe(50, 1000, 3.0);
  EXPECT_DOUBLE_EQ(p.since(3.0), 0.0);
  p.observe(80, 70, 4.0);  // 20 left before the target (the hold at 70): they are progress
  EXPECT_DOUBLE_EQ(p.since(4.0), 0.0);
  p.observe(80, 70, 9.0);
  EXPECT_DOUBLE_EQ(p.since(9.0), 5.0);
  p.restart(9.5);  // a Resume
  EXPECT_DOUBLE_EQ(p.since(10.0), 0.5);
}

TEST(ProgressWatch, TheMinimumIsABatchInLockstepAndHalfTheStallTimeoutsStepsInRealTimeIfFewer) {
  auto s = config::load_scenario(testing::a4d("dobc.yaml"));
  EXPECT_EQ(min_progress_rows(s), 50u);
  s.run.mode = config::RunMode::Realtime;
  s.run.stall_timeout = 10;
  s.time.step = 1e-3;
  EXPECT_EQ(min_progress_rows(s), 50u);  // 5000 steps paced: a batch is fewer
  s.time.step = 0.5;
  EXPECT_EQ(min_progress_rows(s), 10u);  // 0.5 × 10 s / 0.5 s
  s.time.step = 100;
  EXPECT_EQ(min_progress_rows(s), 1u);
}

TEST(Quality, LockstepIsAlwaysOkAndRealTimeNamesEachThresholdItBreaks) {
  auto s = config::load_scenario(testing::a4d("dobc.yaml"));
  runtime::LoopStats st;
  st.deadline_misses = 30;
  st.samples = 1000;
  st.latency_p99_ms = 0.9;
  st.latency_max_ms = 2.0;
  Recorder::HeldInputs h;
  h.rows = 1000;
  h.started_up = true;
  h.longest = 7;
  h.longest_at = 400;
  EXPECT_FALSE(judge_quality(s, st, h, 1000).degraded);  // lockstep
  s.run.mode = config::RunMode::Realtime;
  s.run.quality.max_miss_fraction = 0.01;
  s.run.quality.max_held_steps = 5;
  s.run.quality.max_latency_p99 = 0.5e-3;
  const auto q = judge_quality(s, st, h, 1000);
  EXPECT_TRUE(q.degraded);
  ASSERT_EQ(q.reasons.size(), 3u);
  EXPECT_NE(q.reasons[0].find("deadline misses 3 % of steps (30 of 1000"), std::string::npos) << q.reasons[0];
  EXPECT_NE(q.reasons[1].find("an input held for 7 consecutive steps from step 400"), std::string::npos) << q.reasons[1];
  EXPECT_NE(q.reasons[2].find("latency p99 0.9 ms"), std::string::npos) << q.reasons[2];
  EXPECT_EQ(q.figures, q.reasons[0] + "; " + q.reasons[1] + "; " + q.reasons[2]);
  s.run.quality = {};
  s.run.quality.max_latency_p99 = 1e-3;
  s.run.quality.max_miss_fraction = 0.05;
  s.run.quality.max_held_steps = 10;
  EXPECT_FALSE(judge_quality(s, st, h, 1000).degraded);
  h.started_up = false;  // no row in time at all
  const auto none = judge_quality(s, st, h, 1000);
  ASSERT_EQ(none.reasons.size(), 1u);
  EXPECT_EQ(none.reasons[0], "no command came in time: every one of the 1000 steps recorded held its input");
}

TEST(RunJson, SaysWhatTheRunWasAndNamesEveryColumn) {
  const auto s = config::load_scenario(testing::a4d("dobc.yaml"));
  RunResult result;
  result.status = "failed";
  result.verdict = "plant failed: x";
  result.rows = 120;
  result.wall_seconds = 2.0;
  result.partial_metrics = true;
  RunReport report;
  report.result = &result;
  report.failed = true;
  report.fail_step = 121;
  report.run_id = "r1";
  report.notes = {"a note"};
  report.dropped.add({{Topic::Control, 3, 0}, {Topic::Estimate, 0, 2}});
  report.dropped.add({{Topic::Control, 1, 0}});
  report.refused = {{"dobc", Role::Controller, "P9"}};
  const auto j = nlohmann::json::parse(run_json(s, report));
  EXPECT_EQ(j["status"], "failed");
  EXPECT_EQ(j["metrics"], "metrics.partial.json");
  EXPECT_EQ(j["failed_at"]["step"], 121);
  EXPECT_DOUBLE_EQ(j["failed_at"]["t"].get<double>(), 121 * s.time.step);
  EXPECT_EQ(j["quality"]["verdict"], "ok");
  EXPECT_EQ(j["mode"], "lockstep");
  EXPECT_EQ(j["security"]["enabled"], false);
  EXPECT_DOUBLE_EQ(j["steps_per_second"].get<double>(), 60.0);
  EXPECT_EQ(j["dropped"]["unbound"]["dobcsim/control"], 4);
  EXPECT_EQ(j["dropped"]["malformed"]["dobcsim/estimate"], 2);
  EXPECT_FALSE(j["dropped"]["unbound"].contains("dobcsim/estimate"));
  EXPECT_EQ(j["refused"][0]["role"], "controller");
  EXPECT_EQ(j["signals"]["x2"]["name"], "α");
  EXPECT_EQ(j["signals"]["x2"]["unit"], "rad");
  EXPECT_EQ(j["signals"]["ucmd1"]["name"], "δe commanded");
  EXPECT_EQ(j["signals"]["dob.dhat1"]["name"], "d estimate (dob)");
  EXPECT_EQ(j["signals"].size(), 2u + 4 + 4 + 1 + 1 + 1 + 1 + 2 + 1 + 2);  // step t x y u ucmd controller d w d̂ ŵ
  EXPECT_FALSE(j.contains("network"));
  result.status = "ok";
  report.failed = false;
  const auto ok = nlohmann::json::parse(run_json(s, report));
  EXPECT_EQ(ok["metrics"], "metrics.json");
  EXPECT_FALSE(ok.contains("failed_at"));
}

TEST(PartialMetrics, ARunThatFailedBeforeItsWindowHasNullWindowFigures) {
  const auto s = config::load_scenario(testing::a4d("dobc.yaml"));
  record::MetricsAccumulator none(s.time.duration, s.metrics.window_start, s.metrics.estimate_window, 0.0, {"dob"}, false);
  auto j = nlohmann::json::parse(partial_metrics_json(s, none, 0, 0, "why"));
  EXPECT_EQ(j["samples"], 0);
  EXPECT_EQ(j["complete"], false);
  EXPECT_TRUE(j["recorded"]["t"].is_null());
  EXPECT_TRUE(j["window_recorded"].is_null());
  EXPECT_EQ(j["verdict"], "why");
}

}  // namespace
}  // namespace dobcsim::services
