// The runner's supervision driven by hand, without processes or services: a scripted launcher, and the test playing
// every component on an in-memory bus (statuses, exits). It checks the runner's decisions step by step: admission
// binds a name to the first participant that claims it and refuses an impostor; the start barrier releases the loop
// only when every member has reported and matched, and names who is missing when it times out; a failure or an
// unexpected exit ends the run with a verdict naming the component.
#include "dobcsim/services/service_factory.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <mutex>
#include <thread>

namespace dobcsim {
namespace {
using namespace runtime;
using namespace std::chrono_literals;

class ScriptedLauncher final : public services::Launcher {
 public:
  explicit ScriptedLauncher(Inbox& events) : events_(events) {}
  void start(const services::PlannedComponent& c) override {
    std::lock_guard lock(mutex_);
    started_.push_back(c.name);
  }
  void stop_all(std::chrono::milliseconds) override { stopped_all_ = true; }
  void signal(const std::string& name, int sig) override {
    std::lock_guard lock(mutex_);
    signals_.emplace_back(name, sig);
  }
  services::LaunchKind kind() const override { return services::LaunchKind::Process; }  // as processes the test plays
  std::string describe(const std::string&) const override { return "scripted"; }
  int pid_of(const std::string&) const override { return 0; }
  void exit(const std::string& name, int code, const std::string& text) {
    events_.push(LocalEvent{LocalEvent::Kind::ChildExited, name, code, text});
  }
  std::vector<std::string> started() const {
    std::lock_guard lock(mutex_);
    return started_;
  }
  bool stopped_all() const { return stopped_all_; }
  std::vector<std::pair<std::string, int>> signals() const {
    std::lock_guard lock(mutex_);
    return signals_;
  }

 private:
  Inbox& events_;
  mutable std::mutex mutex_;
  std::vector<std::string> started_;
  std::vector<std::pair<std::string, int>> signals_;
  std::atomic<bool> stopped_all_ = false;
};

// The runner of `s` in a thread, the test as every component.
class Supervision : public ::testing::Test {
 protected:
  void start(config::Scenario scenario, const std::string& discovery_server = {}) {
    s_ = std::move(scenario);
    runner_ep_ = bus_.connect(endpoint_spec(Role::Runner, "runner"));
    for (const auto& c : services::plan_components(s_)) parts_[c.name] = {c, bus_.connect(c.endpoint())};
    observer_ = bus_.connect(EndpointSpec{"test", {}, {Topic::RunCommand}});
    impostor_ = bus_.connect(EndpointSpec{"impostor", {Topic::Status}, {}});
    launcher_ = std::make_unique<ScriptedLauncher>(runner_ep_->inbox());
    services::RunnerOptions o;
    o.out_dir = testing::fresh_dir("supervision");
    o.progress = false;
    o.heartbeat_timeout = 30s;
    o.discovery_server = discovery_server;
    runner_ = std::make_unique<services::Runner>(s_, *runner_ep_, *launcher_, o);
    thread_ = std::thread([this] { result_ = runner_->run(); });
  }
  ~Supervision() override {
    if (thread_.joinable()) {
      runner_ep_->inbox().push(LocalEvent{LocalEvent::Kind::StopRequested, "runner", SIGINT, "test over"});
      thread_.join();
    }
  }
  void status(const std::string& name, ComponentState state, const std::string& message = {}, std::uint64_t step = 0) {
    auto& [c, ep] = parts_.at(name);
    Status st;
    st.name = name;
    st.role = c.role;
    st.state = state;
    st.matches = ep->matches();
    st.message = message;
    st.step = step;
    ep->publish(st);
  }
  /// The next run command after `seq` (skipping repeats), or nullopt after `timeout`.
  std::optional<RunCommand> command_after(std::uint64_t seq, std::chrono::milliseconds timeout = 3000ms) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (auto ev = observer_->inbox().pop_until(deadline)) {
      if (const auto* d = std::get_if<Delivery>(&*ev)) {
        if (const auto* c = std::get_if<RunCommand>(&d->message); c && c->seq > seq) return *c;
      }
    }
    return std::nullopt;
  }
  /// The next RunUntil after `seq` that releases the plant beyond step `hold` (Admit commands, repeats and re-sends
  /// of the current hold, e.g. on an admission, skipped); `seq` moves past what was read.
  std::optional<RunCommand> release_after(std::uint64_t& seq, std::uint64_t hold, std::chrono::milliseconds timeout = 3000ms) {
    while (const auto c = command_after(seq, timeout)) {
      seq = c->seq;
      if (c->kind == RunCommandKind::RunUntil && c->until_step > hold) return c;
    }
    return std::nullopt;
  }
  static std::vector<std::string> controllers(const RunCommand& c) {
    std::vector<std::string> out;
    for (const auto& m : c.controllers) out.push_back(m.name);
    std::sort(out.begin(), out.end());
    return out;
  }
  std::vector<std::string> started_sorted() const {
    auto out = launcher_->started();
    std::sort(out.begin(), out.end());
    return out;
  }
  services::RunResult finish() {
    thread_.join();
    return result_;
  }

  config::Scenario s_;
  InMemoryBus bus_;
  std::unique_ptr<Endpoint> runner_ep_, observer_, impostor_;
  std::map<std::string, std::pair<services::PlannedComponent, std::unique_ptr<Endpoint>>> parts_;
  std::unique_ptr<ScriptedLauncher> launcher_;
  std::unique_ptr<services::Runner> runner_;
  std::thread thread_;
  services::RunResult result_;
};

config::Scenario dobc(double start_timeout = 10.0) {
  auto s = testing::with_duration(config::load_scenario(testing::a4d("dobc.yaml")), 1.0);
  s.metrics.window_start = 0.5;
  s.metrics.estimate_window = 0.5;
  s.run.start_timeout = start_timeout;
  return s;
}

TEST_F(Supervision, AdmissionBindsTheFirstClaimRefusesAnImpostorAndTheBarrierOpensWhenAllHaveMatched) {
  start(dobc());
  for (int i = 0; i < 100 && launcher_->started().size() < 4; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(launcher_->started().size(), 4u);  // plant, disturbance, dob, dobc: all launch at the start
  for (const char* c : {"plant", "disturbance", "dob"}) status(c, ComponentState::Ready);
  // Three have reported: admitted one by one (Admit commands), and the loop is not released without the fourth.
  std::uint64_t seq = 0;
  for (auto c = command_after(seq, 500ms); c; c = command_after(seq, 500ms)) {
    EXPECT_EQ(c->kind, RunCommandKind::Admit) << "released before every member reported";
    seq = c->seq;
  }
  status("dobc", ComponentState::Ready);
  Status fake;
  fake.name = "dobc";
  fake.role = Role::Controller;
  fake.state = ComponentState::Ready;
  impostor_->publish(fake);  // a second participant claiming dobc's name
  std::optional<RunCommand> run;
  while (!run) {
    const auto c = command_after(seq);
    if (!c) break;
    seq = c->seq;
    if (c->kind == RunCommandKind::RunUntil && !c->refused.empty()) run = c;
  }
  ASSERT_TRUE(run) << "no RunUntil listing the impostor as refused";
  EXPECT_EQ(run->until_step, s_.time.steps + 1) << "no timeline: the loop runs to the end";
  ASSERT_EQ(run->members.size(), 4u);
  for (const auto& m : run->members) EXPECT_EQ(m.identity, parts_.at(m.name).second->identity()) << m.name;
  ASSERT_EQ(run->refused.size(), 1u);
  EXPECT_EQ(run->refused[0].name, "dobc");
  EXPECT_EQ(run->refused[0].identity, "impostor");
  ASSERT_EQ(run->controllers.size(), 1u);
  EXPECT_EQ(run->controllers[0].name, "dobc");
  // A failure ends the run, naming the component and its message; the others are stopped.
  status("dob", ComponentState::Failed, "L made the estimate diverge");
  const auto r = finish();
  EXPECT_EQ(r.exit_code, kExitFailed);
  EXPECT_NE(r.verdict.find("observer 'dob' (scripted) failed: L made the estimate diverge; no step was recorded"),
            std::string::npos) << r.verdict;
  EXPECT_TRUE(launcher_->stopped_all());
}

TEST_F(Supervision, TheStartBarrierTimesOutNamingWhoNeverReported) {
  start(dobc(0.3));
  for (const char* c : {"plant", "disturbance", "dobc"}) status(c, ComponentState::Ready);
  const auto r = finish();
  EXPECT_EQ(r.exit_code, kExitFailed);
  EXPECT_NE(r.verdict.find("the components did not start within 0.3 s: observer 'dob' (scripted): no status received"),
            std::string::npos) << r.verdict;
}

// Whom an endpoint has not matched: every peer of the topic when it matched none; when it matched some, the peers
// that reported nothing or are short themselves if they account for the missing ones, else every peer of the topic.
TEST(Wiring, AnEndpointShortOfPeersNamesWhomItHasNotMatched) {
  const std::vector<EndpointSpec> all = {endpoint_spec(Role::Plant, "plant"), endpoint_spec(Role::Observer, "dob"),
                                         endpoint_spec(Role::Observer, "spare"), endpoint_spec(Role::Controller, "dobc", true),
                                         endpoint_spec(Role::Runner, "runner")};
  std::map<std::string, std::vector<EndpointMatch>> reported;
  for (const auto& e : all) reported[e.name] = expected_matches(e, all);  // everyone matched everyone
  const auto have = [&](const std::string& name) -> const std::vector<EndpointMatch>* {
    const auto it = reported.find(name);
    return it == reported.end() ? nullptr : &it->second;
  };
  const auto label = [](const std::string& name) { return "<" + name + ">"; };
  const auto set = [&](const std::string& name, Topic t, bool writer, std::int32_t n) {
    for (auto& m : reported[name]) {
      if (m.topic == t && m.writer == writer) m.matched = n;
    }
  };
  EXPECT_TRUE(unmatched_peers(all[0], all, have, label).empty());
  set("plant", Topic::PlantOutput, true, 1);  // of dob and spare; spare's reader is short too
  set("spare", Topic::PlantOutput, false, 0);
  EXPECT_EQ(unmatched_peers(all[0], all, have, label),
            std::vector<std::string>{"writer dobcsim/plant/output: 1 of 2 matched, not with <spare>"});
  reported.erase("spare");  // one that reported nothing is as good a suspect
  EXPECT_EQ(unmatched_peers(all[0], all, have, label),
            std::vector<std::string>{"writer dobcsim/plant/output: 1 of 2 matched, not with <spare>"});
  reported["spare"] = expected_matches(all[2], all);  // nobody else is short: every peer of the topic
  EXPECT_EQ(unmatched_peers(all[0], all, have, label),
            std::vector<std::string>{"writer dobcsim/plant/output: 1 of 2 matched, expected <dob> and <spare>"});
  set("plant", Topic::PlantOutput, true, 0);  // none matched: all of them
  set("plant", Topic::Control, false, 0);
  EXPECT_EQ(unmatched_peers(all[0], all, have, label),
            (std::vector<std::string>{"writer dobcsim/plant/output: 0 of 2 matched, not with <dob> and <spare>",
                                      "reader dobcsim/control: 0 of 1 matched, not with <dobc>"}));
  set("runner", Topic::Record, false, 1);  // of plant, dob, spare, dobc
  set("dob", Topic::Record, true, 0);
  set("dobc", Topic::Record, true, 0);
  EXPECT_EQ(unmatched_peers(all[4], all, have, label),
            std::vector<std::string>{"reader dobcsim/record: 1 of 4 matched, expected <plant>, <dob>, <spare> and <dobc>"})
      << "the plant is short elsewhere, not on record: 2 suspects for 3 missing";
  reported.erase("dobc");
  EXPECT_TRUE(unmatched_peers(all[3], all, have, label).empty()) << "reported nothing: said as such by the runner";
}

// The start timeout says whom a component has not matched, and through which discovery server it waited.
TEST_F(Supervision, TheStartTimeoutSaysWhomAComponentHasNotMatchedAndNamesTheDiscoveryServer) {
  start(dobc(0.3), "10.0.0.9:11811");
  for (const char* c : {"disturbance", "dob", "dobc"}) status(c, ComponentState::Ready);
  auto& [c, ep] = parts_.at("plant");
  Status st;
  st.name = "plant";
  st.role = c.role;
  st.state = ComponentState::Ready;
  st.matches = ep->matches();
  for (auto& m : st.matches) {
    if (m.topic == Topic::Control && !m.writer) m.matched = 0;  // as if the controller's writer were not discovered
  }
  ep->publish(st);
  const auto r = finish();
  EXPECT_EQ(r.exit_code, kExitFailed);
  EXPECT_NE(r.verdict.find("the components did not start within 0.3 s: plant (scripted): reader dobcsim/control: 0 of 1 "
                           "matched, not with controller 'dobc'; discovery is through the server 10.0.0.9:11811 "
                           "(--discovery-server)"),
            std::string::npos) << r.verdict;
  EXPECT_EQ(r.verdict.find("no participant of the run was discovered"), std::string::npos) << "some were: " << r.verdict;
}

TEST_F(Supervision, AnUnexpectedExitWhileRunningEndsTheRunNamingItsCause) {
  start(dobc());
  for (const char* c : {"plant", "disturbance", "dob", "dobc"}) status(c, ComponentState::Ready);
  std::uint64_t seq = 0;
  bool released = false;
  while (!released) {
    const auto c = command_after(seq);
    if (!c) break;
    seq = c->seq;
    released = c->kind == RunCommandKind::RunUntil;
  }
  ASSERT_TRUE(released);
  launcher_->exit("disturbance", 139, "was killed by signal 11 (Segmentation fault)");
  const auto r = finish();
  EXPECT_EQ(r.exit_code, kExitFailed);
  EXPECT_NE(r.verdict.find("disturbance (scripted) was killed by signal 11 (Segmentation fault)"), std::string::npos)
      << r.verdict;
}

// scenarios/a4d/timeline.yaml: robust from 0 s, dobc started at 10 s, killed at 15 s. The runner releases the loop to
// the first event's step, acts only when the plant reports that it holds there, and releases the next stretch only
// when the joiner has reported (start) or the killed process has exited (kill).
TEST_F(Supervision, TheTimelineActsAtEachHoldAndReleasesTheNextStretchOnlyWhenTheChangeIsComplete) {
  auto s = config::load_scenario(testing::a4d("timeline.yaml"));
  s.run.start_timeout = 10.0;
  start(s);
  const auto steps = s_.time.steps;
  ASSERT_EQ(steps, 20000u);
  for (const char* c : {"plant", "disturbance", "dob", "robust"}) status(c, ComponentState::Ready);
  std::uint64_t seq = 0;
  auto run = release_after(seq, 0);
  ASSERT_TRUE(run);
  EXPECT_EQ(run->until_step, 10000u) << "the loop runs to the first event's step, no further";
  EXPECT_EQ(controllers(*run), (std::vector<std::string>{"robust"}));
  EXPECT_EQ(started_sorted(), (std::vector<std::string>{"disturbance", "dob", "plant", "robust"}));

  status("plant", ComponentState::Running, {}, 5000);  // on its way: nothing happens yet
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(launcher_->started().size(), 4u) << "dobc started before the plant held at step 10000";
  status("plant", ComponentState::Paused, "hold", 9999);  // sample 9999 published; holds before 10000
  for (int i = 0; i < 300 && launcher_->started().size() < 5; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_EQ(launcher_->started().size(), 5u);
  EXPECT_EQ(launcher_->started().back(), "dobc");
  const auto early = release_after(seq, 10000, 500ms);
  EXPECT_FALSE(early) << "resumed (to " << early->until_step << ") before dobc reported";
  status("dobc", ComponentState::Ready);
  run = release_after(seq, 10000);
  ASSERT_TRUE(run);
  EXPECT_EQ(run->until_step, 15000u);
  EXPECT_EQ(controllers(*run), (std::vector<std::string>{"dobc", "robust"}));

  status("plant", ComponentState::Paused, "hold", 14999);
  for (int i = 0; i < 300 && launcher_->signals().empty(); ++i) std::this_thread::sleep_for(10ms);
  ASSERT_EQ(launcher_->signals(), (std::vector<std::pair<std::string, int>>{{"dobc", SIGKILL}}));
  EXPECT_FALSE(release_after(seq, 15000, 500ms)) << "resumed before the killed dobc had exited";
  launcher_->exit("dobc", 137, "was killed by signal 9 (Killed)");
  run = release_after(seq, 15000);
  ASSERT_TRUE(run);
  EXPECT_EQ(run->until_step, steps + 1) << "no event left: to the end";
  EXPECT_EQ(controllers(*run), (std::vector<std::string>{"robust"})) << "the killed controller is no longer a member";
}

}  // namespace
}  // namespace dobcsim
