// The lockstep protocol, one service at a time, driven from a test endpoint on an in-memory bus.
#include "dobcsim/runtime/realtime.h"
#include "dobcsim/sdk/disturbance.h"
#include "dobcsim/services/disturbance_service.h"
#include "dobcsim/services/plant_service.h"
#include "dobcsim/services/service_factory.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <thread>

namespace dobcsim {
namespace {
using namespace runtime;
using namespace std::chrono_literals;

// Runs one service in a thread; the test talks to it through `driver`.
class ServiceHarness {
 public:
  ServiceHarness(const config::Scenario& s, Role role, const std::string& name, std::vector<Topic> driver_writes,
                 std::vector<Topic> driver_reads, std::chrono::milliseconds drain_timeout = 3000ms)
      : scenario_(s) {
    driver_ = bus_.connect(EndpointSpec{"driver", std::move(driver_writes), std::move(driver_reads)});
    const auto planned = services::find_component(s, role, name);
    endpoint_ = bus_.connect(planned.endpoint());
    ComponentOptions opts;
    opts.resend_period = std::chrono::duration<double>(0.02);
    opts.drain_timeout = drain_timeout;
    service_ = services::make_service(scenario_, planned, *endpoint_, opts);
    thread_ = std::thread([this] {
      exit_code_ = service_->run();
      message_ = service_->state_message();
    });
  }
  ~ServiceHarness() {
    if (thread_.joinable()) {
      service_->request_stop();
      service_->request_stop();  // the second ends it at once, caught up or not
      thread_.join();
    }
  }
  void request_stop() { service_->request_stop(); }
  /// Waits for the service to end; its exit code.
  int join() {
    thread_.join();
    return exit_code_;
  }
  const std::string& final_message() const { return message_; }
  void send(const Message& m) { driver_->publish(m); }
  /// Another participant on the bus, not admitted by any run command.
  Endpoint& stranger() {
    if (!stranger_) stranger_ = bus_.connect(EndpointSpec{"stranger", {Topic::Control, Topic::Disturbance, Topic::PlantOutput}, {}});
    return *stranger_;
  }
  /// The next message of type T (skipping others), or nullopt after `timeout`.
  template <class T>
  std::optional<T> next(std::chrono::milliseconds timeout = 2000ms) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (auto ev = driver_->inbox().pop_until(deadline)) {
      if (const auto* d = std::get_if<Delivery>(&*ev)) {
        if (const auto* m = std::get_if<T>(&d->message)) return *m;
      }
    }
    return std::nullopt;
  }
  /// True if a PlantOutput for a step after `k` arrives within `window` (re-sends of k or earlier are skipped).
  bool output_after(std::uint64_t k, std::chrono::milliseconds window) {
    const auto deadline = std::chrono::steady_clock::now() + window;
    while (auto ev = driver_->inbox().pop_until(deadline)) {
      if (const auto* d = std::get_if<Delivery>(&*ev)) {
        if (const auto* m = std::get_if<PlantOutput>(&d->message); m && m->stamp.step > k) return true;
      }
    }
    return false;
  }
  /// The next PlantOutput for a step after `k`.
  std::optional<PlantOutput> output_beyond(std::uint64_t k) {
    for (auto o = next<PlantOutput>(); o; o = next<PlantOutput>()) {
      if (o->stamp.step > k) return o;
    }
    return std::nullopt;
  }
  int exit_code() const { return exit_code_; }

 private:
  config::Scenario scenario_;
  InMemoryBus bus_;
  std::unique_ptr<Endpoint> driver_;
  std::unique_ptr<Endpoint> stranger_;
  std::unique_ptr<Endpoint> endpoint_;
  std::unique_ptr<Component> service_;
  std::thread thread_;
  int exit_code_ = -1;
  std::string message_;
};

RunCommand run_until(std::uint64_t seq, std::uint64_t until, std::vector<RunCommand::Member> members) {
  RunCommand c;
  c.seq = seq;
  c.kind = RunCommandKind::RunUntil;
  c.until_step = until;
  c.controllers = std::move(members);
  // The test's driver endpoint plays the plant, the generator and the controllers: admit it as all of them.
  for (const Role role : {Role::Plant, Role::Disturbance, Role::Observer, Role::Controller}) c.members.push_back({"driver", role, "driver"});
  return c;
}

ControlCommand command(std::uint64_t k, const std::string& who, double u) {
  ControlCommand c;
  c.stamp = {k, static_cast<double>(k) * 0.001};
  c.controller = who;
  c.u = Eigen::VectorXd::Constant(1, u);
  return c;
}

class PlantProtocol : public ::testing::Test {
 protected:
  config::Scenario s = testing::with_duration(config::load_scenario(testing::a4d("dobc.yaml")), 0.01);
  // The built-in exosystem's segment of sample k alone, as a one-sample batch (the source is a pure function of k).
  Disturbance segment(std::uint64_t k) const {
    const auto seg = sdk::make_disturbance(sdk::builtin_disturbances(), s)->segment(k, s.time.time_of(k));
    Disturbance d;
    d.stamp = {k, s.time.time_of(k)};
    d.W = seg.W;
    d.V = seg.V;
    d.w = seg.w;
    d.d = seg.V * seg.w;
    return d;
  }
};

TEST_F(PlantProtocol, WaitsForRunUntilAndTheSegmentThenObeysTheStrongestMember) {
  ServiceHarness h(s, Role::Plant, "plant", {Topic::Control, Topic::Disturbance, Topic::RunCommand}, {Topic::PlantOutput});
  h.send(segment(0));
  EXPECT_FALSE(h.next<PlantOutput>(100ms)) << "published before the runner released it";
  ASSERT_TRUE(h.next<PlantOutput>(0ms) == std::nullopt);
  h.send(run_until(1, 2, {{"weak", 10}, {"strong", 20}}));
  const auto out0 = h.next<PlantOutput>();
  ASSERT_TRUE(out0);
  EXPECT_EQ(out0->stamp.step, 0u);
  EXPECT_EQ(out0->x, s.plant.x0);
  EXPECT_EQ(out0->u_applied.size(), 0);
  h.send(segment(1));
  h.send(command(0, "weak", 1.0));
  h.send(command(0, "stranger", 2.0));  // not in the list of controllers: ignored
  EXPECT_FALSE(h.output_after(0, 100ms)) << "stepped without the owner's command";
  h.send(command(0, "strong", 3.0));
  const auto out1 = h.output_beyond(0);
  ASSERT_TRUE(out1);
  EXPECT_EQ(out1->stamp.step, 1u);
  EXPECT_EQ(out1->u_source, "strong");
  EXPECT_EQ(out1->u_applied[0], 3.0);
  // Held at RunUntil(2): step 1's command integrates, but sample 2 is not published until released.
  h.send(segment(2));
  h.send(command(1, "strong", 0.0));
  EXPECT_FALSE(h.output_after(1, 150ms)) << "published past the hold";
  h.send(run_until(2, 100, {{"weak", 10}, {"strong", 20}}));
  const auto out2 = h.output_beyond(1);
  ASSERT_TRUE(out2);
  EXPECT_EQ(out2->stamp.step, 2u);
}

TEST_F(PlantProtocol, SamplesFromAParticipantThatWasNotAdmittedAreDroppedAndCounted) {
  ServiceHarness h(s, Role::Plant, "plant", {Topic::Control, Topic::Disturbance, Topic::RunCommand},
                   {Topic::PlantOutput, Topic::Status});
  h.send(segment(0));
  h.send(run_until(1, 100, {{"c", 1}}));
  ASSERT_TRUE(h.next<PlantOutput>());
  h.send(segment(1));
  // A participant the runner never admitted claims to be controller "c", with a valid and a malformed command.
  h.stranger().publish(command(0, "c", 1000.0));
  ControlCommand two = command(0, "c", 1.0);
  two.u = Eigen::VectorXd::Zero(2);
  h.stranger().publish(two);
  EXPECT_FALSE(h.output_after(0, 150ms)) << "the plant stepped on a stranger's command";
  h.send(command(0, "c", 3.0));
  const auto out1 = h.output_beyond(0);
  ASSERT_TRUE(out1);
  EXPECT_EQ(out1->u_applied[0], 3.0) << "the admitted controller's command, not the stranger's";
  for (auto st = h.next<Status>(); st; st = h.next<Status>()) {
    if (st->drops.empty()) continue;
    ASSERT_EQ(st->drops.size(), 1u);
    EXPECT_EQ(st->drops[0].topic, Topic::Control);
    EXPECT_EQ(st->drops[0].unbound, 2u);
    EXPECT_EQ(st->state, ComponentState::Running) << "a stranger's malformed sample is never fatal";
    return;
  }
  FAIL() << "no status reported the dropped samples";
}

TEST_F(PlantProtocol, ReSendsItsLatestSampleWhileWaiting) {
  ServiceHarness h(s, Role::Plant, "plant", {Topic::Control, Topic::Disturbance, Topic::RunCommand}, {Topic::PlantOutput});
  h.send(segment(0));
  h.send(run_until(1, 100, {{"c", 1}}));
  const auto first = h.next<PlantOutput>();
  ASSERT_TRUE(first);
  const auto again = h.next<PlantOutput>(500ms);  // nobody answered: the same sample comes again
  ASSERT_TRUE(again);
  EXPECT_EQ(again->stamp.step, first->stamp.step);
  EXPECT_EQ(again->x, first->x);
}

TEST_F(PlantProtocol, WrongSizedCommandFailsThePlantWithAMessage) {
  ServiceHarness h(s, Role::Plant, "plant", {Topic::Control, Topic::Disturbance, Topic::RunCommand},
                   {Topic::PlantOutput, Topic::Status});
  h.send(segment(0));
  h.send(run_until(1, 100, {{"c", 1}}));
  ControlCommand bad = command(0, "c", 1.0);
  bad.u = Eigen::VectorXd::Zero(3);
  h.send(bad);
  for (auto st = h.next<Status>(); st; st = h.next<Status>()) {
    if (st->state == ComponentState::Failed) {
      EXPECT_NE(st->message.find("has 3 entries, expected 1"), std::string::npos) << st->message;
      return;
    }
  }
  FAIL() << "the plant did not report a failure";
}

TEST(DisturbanceProtocol, PublishesBatchesAheadOfThePlantAndNoFurther) {
  auto s = testing::with_duration(config::load_scenario(testing::a4d("dobc.yaml")), 1.0);
  s.disturbance.lookahead = 20;
  s.disturbance.batch = 10;
  ServiceHarness h(s, Role::Disturbance, "disturbance", {Topic::Status, Topic::RunCommand}, {Topic::Disturbance});
  h.send(run_until(1, 1000, {}));
  for (std::uint64_t first : {0u, 10u}) {
    const auto d = h.next<Disturbance>();
    ASSERT_TRUE(d);
    EXPECT_EQ(d->stamp.step, first);
    EXPECT_EQ(d->count(), 10u);
  }
  for (auto again = h.next<Disturbance>(100ms); again; again = h.next<Disturbance>(100ms)) {
    EXPECT_LT(again->stamp.step, 20u) << "ran further ahead than the lookahead";  // re-sends of what it had are fine
  }
  Status plant;
  plant.name = "plant";
  plant.role = Role::Plant;
  plant.step = 5;  // the plant has got to sample 5: samples up to 24 may now be out
  h.send(plant);
  auto d = h.next<Disturbance>();
  while (d && d->stamp.step < 20) d = h.next<Disturbance>();
  ASSERT_TRUE(d);
  EXPECT_EQ(d->stamp.step, 20u);
  // w_k = e^{W t_k} w(0) exactly: the harmonic closed form at t_25 = 0.025.
  EXPECT_NEAR(d->w(0, 5), std::cos(5.0 * 0.025), 1e-15);
  EXPECT_NEAR(d->w(1, 5), -std::sin(5.0 * 0.025), 1e-15);
  EXPECT_DOUBLE_EQ(d->d(0, 5), 25.0 * d->w(0, 5));
}

TEST(ObserverProtocol, StartsAtTheFirstSampleItSeesAndIgnoresStaleOnes) {
  const auto s = testing::with_duration(config::load_scenario(testing::a4d("dobc.yaml")), 1.0);
  ServiceHarness h(s, Role::Observer, "dob", {Topic::PlantOutput, Topic::RunCommand}, {Topic::Estimate});
  h.send(run_until(1, 1000, {}));
  PlantOutput p;
  p.stamp = {7, 0.007};
  p.x = s.plant.x0;
  p.y = s.plant.model.C0 * s.plant.x0;  // every plant output carries y (an observer may use either)
  p.u_applied = Eigen::VectorXd::Zero(1);
  h.send(p);
  const auto e7 = h.next<Estimate>();
  ASSERT_TRUE(e7);
  EXPECT_EQ(e7->stamp.step, 7u);
  EXPECT_EQ(e7->w_hat, s.observer("dob").values.vector("w_hat0"));  // ŵ starts at ŵ(0)
  p.stamp = {3, 0.003};
  h.send(p);
  p.stamp = {8, 0.008};
  h.send(p);
  const auto e8 = h.next<Estimate>();
  ASSERT_TRUE(e8);
  EXPECT_EQ(e8->stamp.step, 8u);
}

// A source of one's own (sdk/disturbance.h): held values for k < 3, a harmonic segment from k = 3, and a segment of
// the wrong size at k = 7.
class Scripted final : public sdk::DisturbanceSource {
 public:
  sdk::DisturbanceSegment segment(std::uint64_t k, double) override {
    if (k < 3) return sdk::held(Eigen::VectorXd::Constant(1, static_cast<double>(k)), 2);
    sdk::DisturbanceSegment s{Eigen::MatrixXd{{0, 1}, {-1, 0}}, Eigen::MatrixXd{{25, 0}}, Eigen::Vector2d(1, 0)};
    if (k == 7) s.w = Eigen::Vector3d(1, 0, 0);
    return s;
  }
};

TEST(DisturbanceSource, BatchesEndWhereTheModelChangesAndABadSegmentNamesItsSample) {
  const auto s = testing::with_duration(config::load_scenario(testing::a4d("dobc.yaml")), 0.01);
  InMemoryBus bus;
  auto ep = bus.connect(endpoint_spec(Role::Disturbance, "disturbance"));
  services::DisturbanceService gen(s, std::make_unique<Scripted>(), *ep, {});
  const auto first = gen.next_batch();
  EXPECT_EQ(first.stamp.step, 0u);
  ASSERT_EQ(first.count(), 3u);  // k = 3 has another W: the batch ends before it
  EXPECT_EQ(first.W, Eigen::MatrixXd::Zero(2, 2));
  for (Eigen::Index k = 0; k < 3; ++k) {
    EXPECT_EQ(first.d(0, k), static_cast<double>(k));  // d = V w = [1 0] [d_k; 0]
    EXPECT_EQ(first.w(1, k), 0.0);
  }
  try {
    gen.next_batch();  // 3..6, then 7 is read ahead
    FAIL() << "a segment of the wrong size passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "the disturbance segment's w at sample 7 is 3×1, expected 2×1 (q = the scenario's disturbance.W "
                           "size, m = the plant's inputs)");
  }
  EXPECT_THROW(sdk::held(Eigen::VectorXd::Zero(3), 2), std::invalid_argument);
}

PlantOutput output_at(const config::Scenario& s, std::uint64_t k) {
  PlantOutput p;
  p.stamp = {k, 0.001 * static_cast<double>(k)};
  p.x = s.plant.x0;
  p.y = s.plant.model.C0 * s.plant.x0;
  p.u_applied = Eigen::VectorXd::Zero(1);
  return p;
}

// A stop at a hold (the timeline's, SIGTERM) lets a lagging observer finish the steps before the hold: its record
// has no hole. It then ends (kExitStopped, it was stopped) without answering anything at or after the hold.
TEST(ObserverProtocol, AStopRequestFinishesTheStepsBeforeTheHoldFirst) {
  const auto s = testing::with_duration(config::load_scenario(testing::a4d("dobc.yaml")), 1.0);
  ServiceHarness h(s, Role::Observer, "dob", {Topic::PlantOutput, Topic::RunCommand}, {Topic::Estimate});
  h.send(run_until(1, 5, {}));  // the plant holds before sample 5
  for (std::uint64_t k : {0u, 1u}) h.send(output_at(s, k));
  for (std::uint64_t k : {0u, 1u}) {
    const auto e = h.next<Estimate>();
    ASSERT_TRUE(e);
    EXPECT_EQ(e->stamp.step, k);
  }
  h.request_stop();  // samples 2–4 are still on their way
  for (std::uint64_t k : {2u, 3u, 4u, 5u}) h.send(output_at(s, k));
  std::uint64_t last = 0;
  for (auto e = h.next<Estimate>(1000ms); e; e = h.next<Estimate>(200ms)) last = std::max(last, e->stamp.step);
  EXPECT_EQ(last, 4u) << "the steps before the hold are answered, none after";
  EXPECT_EQ(h.join(), kExitStopped);
  EXPECT_EQ(h.final_message(), "stop requested");
}

TEST(ObserverProtocol, AStopRequestGivesUpWaitingAfterTheDrainTimeoutAndSaysSo) {
  const auto s = testing::with_duration(config::load_scenario(testing::a4d("dobc.yaml")), 1.0);
  ServiceHarness h(s, Role::Observer, "dob", {Topic::PlantOutput, Topic::RunCommand}, {Topic::Estimate}, 100ms);
  h.send(run_until(1, 5, {}));
  h.send(output_at(s, 0));
  ASSERT_TRUE(h.next<Estimate>());
  h.request_stop();  // samples 1–4 never come
  EXPECT_EQ(h.join(), kExitStopped);
  EXPECT_EQ(h.final_message(), "stop requested (gave up waiting for the steps before 5)");
}

// Real-time setup: nothing asked, nothing done; an impossible request is refused with the reason, never fatal.
TEST(Realtime, NothingAskedIsNothingDoneAndARefusalSaysWhy) {
  const auto none = enter_realtime(0, false);
  EXPECT_FALSE(none.fifo);
  EXPECT_FALSE(none.locked);
  EXPECT_TRUE(none.text.empty());
  const auto bad = enter_realtime(1000, false);  // beyond SCHED_FIFO's 1..99: refused by the kernel (EINVAL)
  EXPECT_FALSE(bad.fifo);
  EXPECT_NE(bad.text.find("SCHED_FIFO priority 1000 refused (Invalid argument): running with the default scheduler"),
            std::string::npos) << bad.text;
}

}  // namespace
}  // namespace dobcsim
