// The SDK's life-cycle hooks (sdk::ControlLaw, sdk::Observer; hooks.h) in an in-process run of the A4D timeline:
// the robust controller starts the loop, the stronger DOBC joins at a timeline step and overtakes it, the DOBC is
// killed at a later step and the robust standby takes over. Each hook comes once where the headers say, with the
// step k, just before that step's update(); the laws and observer are the built-ins wrapped by a recorder, so the
// recording is that of the same run without it.
#include "dobcsim/services/service_factory.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace dobcsim {
namespace {
using testing::a4d;

/// One line per hook and per first update() after a hook: "robust activate start 0", "robust update 0", ...
struct HookLog {
  std::vector<std::string> lines;
  std::vector<std::string> of(const std::string& who) const {
    std::vector<std::string> out;
    for (const auto& l : lines) {
      if (l.rfind(who + " ", 0) == 0) out.push_back(l.substr(who.size() + 1));
    }
    return out;
  }
};

std::string cause_name(sdk::HandoverCause c) {
  switch (c) {
    case sdk::HandoverCause::Start: return "start";
    case sdk::HandoverCause::Join: return "join";
    case sdk::HandoverCause::Takeover: return "takeover";
    case sdk::HandoverCause::Overtaken: return "overtaken";
  }
  return "?";
}

std::string shutdown_line(const sdk::Shutdown& s) {
  return "shutdown " + std::string(runtime::end_reason_name(s.reason)) + " " + (s.last_k ? std::to_string(*s.last_k) : "none");
}

class RecordedLaw final : public sdk::ControlLaw {
 public:
  RecordedLaw(std::string name, std::unique_ptr<sdk::ControlLaw> law, std::shared_ptr<HookLog> log)
      : name_(std::move(name)), law_(std::move(law)), log_(std::move(log)) {}
  void on_configure(const sdk::Configuration& c) override { say("configure " + std::to_string(c.first_step)); }
  void on_activate(const sdk::Handover& h) override { hook("activate", h); }
  void on_standby(const sdk::Handover& h) override { hook("standby", h); }
  void on_shutdown(const sdk::Shutdown& s) override { say(shutdown_line(s)); }
  Eigen::VectorXd update(const sdk::ControlInput& in) override {
    updated(in.k);
    return law_->update(in);
  }
  void update_into(const sdk::ControlInput& in, Eigen::VectorXd& u) override {
    updated(in.k);
    law_->update_into(in, u);
  }

 private:
  void hook(const char* what, const sdk::Handover& h) {
    say(std::string(what) + " " + cause_name(h.cause) + " " + std::to_string(h.in.k) + (h.first() ? " first" : ""));
    after_hook_ = true;
  }
  void updated(std::uint64_t k) {
    if (after_hook_) say("update " + std::to_string(k));
    after_hook_ = false;
  }
  void say(const std::string& line) { log_->lines.push_back(name_ + " " + line); }
  std::string name_;
  std::unique_ptr<sdk::ControlLaw> law_;
  std::shared_ptr<HookLog> log_;
  bool after_hook_ = false;
};

class RecordedObserver final : public sdk::Observer {
 public:
  RecordedObserver(std::string name, std::unique_ptr<sdk::Observer> observer, std::shared_ptr<HookLog> log)
      : name_(std::move(name)), observer_(std::move(observer)), log_(std::move(log)) {}
  void on_configure(const sdk::Configuration& c) override { say("configure " + std::to_string(c.first_step)); }
  void on_activate(const sdk::ObserverStart& a) override {
    say("activate " + std::to_string(a.k) + (a.join ? " join" : ""));
    after_hook_ = true;
  }
  void on_shutdown(const sdk::Shutdown& s) override { say(shutdown_line(s)); }
  sdk::EstimateValue initial() const override { return observer_->initial(); }
  sdk::EstimateValue update(const sdk::ObserverInput& in) override {
    updated(in.k);
    return observer_->update(in);
  }
  void update_into(const sdk::ObserverInput& in, sdk::EstimateValue& out) override {
    updated(in.k);
    observer_->update_into(in, out);
  }

 private:
  void updated(std::uint64_t k) {
    if (after_hook_) say("update " + std::to_string(k));
    after_hook_ = false;
  }
  void say(const std::string& line) { log_->lines.push_back(name_ + " " + line); }
  std::string name_;
  std::unique_ptr<sdk::Observer> observer_;
  std::shared_ptr<HookLog> log_;
  bool after_hook_ = false;
};

/// The built-in kinds, each made object wrapped in a recorder writing to `log`.
services::Catalog recorded(const std::shared_ptr<HookLog>& log) {
  services::Catalog c;
  for (auto& law : c.controllers) {
    law.make = [make = law.make, log](const sdk::ControllerContext& ctx) -> std::unique_ptr<sdk::ControlLaw> {
      return std::make_unique<RecordedLaw>(ctx.settings.name, make(ctx), log);
    };
  }
  for (auto& obs : c.observers) {
    obs.make = [make = obs.make, log](const sdk::ObserverContext& ctx) -> std::unique_ptr<sdk::Observer> {
      return std::make_unique<RecordedObserver>(ctx.settings.name, make(ctx), log);
    };
  }
  return c;
}

services::RunResult run(const config::Scenario& s, const std::filesystem::path& out, services::Catalog catalog) {
  runtime::InMemoryBus bus;
  auto ep = bus.connect(runtime::endpoint_spec(runtime::Role::Runner, "runner"));
  services::InlineLauncher launcher(s, bus, ep->inbox(), std::move(catalog));
  services::RunnerOptions options;
  options.out_dir = out;
  options.progress = false;
  services::Runner runner(s, *ep, launcher, options);
  return runner.run();
}

std::string joined(const std::vector<std::string>& lines) {
  std::ostringstream o;
  for (const auto& l : lines) o << l << "\n";
  return o.str();
}

// robust (strength 10) from 0; dobc (20) joins at 0.5 s = step 500, overtaking it; dobc killed at 1.0 s = step 1000,
// robust takes over; N = 1500 (commands for 0 … 1499).
config::Scenario timeline() {
  return config::parse_scenario(config::ConfigNode::parse("include: " + a4d("timeline.yaml") + R"(
time: {duration: 1.5}
metrics: {window_start: 0.5, estimate_window: 0.5}
timeline:
  - {at: 0.5, start: dobc}
  - {at: 1.0, kill: dobc}
)", "hooks.yaml"), "hooks.yaml");
}

TEST(LifecycleHooks, AJoinerOvertakesTheOwnerWhichTakesOverAgainAtTheDocumentedStepsJustBeforeEachUpdate) {
  const auto s = timeline();
  auto log = std::make_shared<HookLog>();
  const auto out = testing::fresh_dir("hooks");
  const auto r = run(s, out, recorded(log));
  ASSERT_EQ(r.exit_code, 0) << r.verdict;

  EXPECT_EQ(joined(log->of("robust")), joined({"configure 0", "activate start 0 first", "update 0", "standby overtaken 500",
                                               "update 500", "activate takeover 1000", "update 1000",
                                               "shutdown end of run 1499"}));
  EXPECT_EQ(joined(log->of("dobc")), joined({"configure 500", "activate join 500 first", "update 500", "shutdown stopped 999"}));
  EXPECT_EQ(joined(log->of("dob")), joined({"configure 0", "activate 0", "update 0", "shutdown end of run 1500"}));

  // The recorders change nothing: the same run on the plain built-ins records the same bytes.
  const auto plain = testing::fresh_dir("hooks-plain");
  ASSERT_EQ(run(s, plain, services::Catalog{}).exit_code, 0);
  EXPECT_EQ(testing::slurp(out / "recording.csv"), testing::slurp(plain / "recording.csv"));
  EXPECT_EQ(testing::slurp(out / "metrics.json"), testing::slurp(plain / "metrics.json"));
}

TEST(LifecycleHooks, AStandbyFromTheStartIsToldSoAndNeverActivatedWhileTheStrongerOneRuns) {
  auto s = config::parse_scenario(config::ConfigNode::parse("include: " + a4d("standby.yaml") + R"(
time: {duration: 0.5}
metrics: {window_start: 0.2, estimate_window: 0.2}
)", "standby.yaml"), "standby.yaml");
  auto log = std::make_shared<HookLog>();
  const auto r = run(s, testing::fresh_dir("hooks-standby"), recorded(log));
  ASSERT_EQ(r.exit_code, 0) << r.verdict;
  EXPECT_EQ(joined(log->of("dobc")), joined({"configure 0", "activate start 0 first", "update 0", "shutdown end of run 499"}));
  EXPECT_EQ(joined(log->of("robust")), joined({"configure 0", "standby start 0 first", "update 0", "shutdown end of run 499"}));
}

}  // namespace
}  // namespace dobcsim
