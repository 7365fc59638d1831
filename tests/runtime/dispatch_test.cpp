// Where a component handles its events (component.h, "Threads"): a sample pushed by a transport thread is handled
// in that thread (run.dispatch: callback) or on the component's own (thread); run commands always on its own; an
// event pushed from inside a handler is queued, never handled recursively. Both dispatches give the same outputs.
#include "dobcsim/runtime/component.h"
#include "dobcsim/services/service_factory.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <condition_variable>
#include <thread>

namespace dobcsim {
namespace {
using namespace runtime;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

Delivery from(const std::string& who, Message m) { return Delivery{std::move(m), who + "-writer", who}; }

TEST(Inbox, AHandlerTakesTheEventsItAcceptsAndTheOthersAreQueuedInOrder) {
  Inbox inbox;
  std::vector<std::uint64_t> handled;
  inbox.set_handler([&](Event& e) {
    const auto& cmd = std::get<RunCommand>(std::get<Delivery>(e).message);
    if (cmd.seq % 2 != 0) return false;
    handled.push_back(cmd.seq);
    return true;
  });
  for (std::uint64_t seq = 1; seq <= 6; ++seq) {
    RunCommand c;
    c.seq = seq;
    inbox.push(from("a", c));
  }
  RunCommand seven;
  seven.seq = 8;
  inbox.enqueue(from("a", seven));  // never offered to the handler
  EXPECT_EQ(handled, (std::vector<std::uint64_t>{2, 4, 6}));
  std::vector<std::uint64_t> queued;
  while (auto e = inbox.try_pop()) queued.push_back(std::get<RunCommand>(std::get<Delivery>(*e).message).seq);
  EXPECT_EQ(queued, (std::vector<std::uint64_t>{1, 3, 5, 8}));
  inbox.set_handler(nullptr);
  inbox.push(from("a", RunCommand{}));
  EXPECT_TRUE(inbox.try_pop()) << "without a handler every event is queued";
}

TEST(Inbox, WakeEndsAWaitEarlyWithNothingAndAlsoTheNextWaitIfNoneIsWaiting) {
  Inbox inbox;
  inbox.wake();  // before anyone waits: the next wait returns at once
  const auto t0 = Clock::now();
  EXPECT_FALSE(inbox.pop_until(t0 + 30s));
  std::thread waker([&] {
    std::this_thread::sleep_for(20ms);
    inbox.wake();
  });
  EXPECT_FALSE(inbox.pop_until(Clock::now() + 30s));
  waker.join();
  EXPECT_LT(Clock::now() - t0, 20s) << "wake() did not end the waits";
  inbox.push(from("a", RunCommand{}));
  inbox.wake();
  EXPECT_TRUE(inbox.pop_until(Clock::now() + 30s)) << "a woken wait still returns what is queued";
}

// An endpoint whose events a test thread pushes, as a DDS endpoint's transport threads do. It keeps what the
// component publishes with the thread that published it; with `loop_back`, like Fast DDS's intra-process delivery
// to a reader of one's own, it pushes every estimate back into its own inbox from inside the publish.
class TransportEndpoint final : public Endpoint {
 public:
  TransportEndpoint(EndpointSpec spec, bool loop_back) : Endpoint(std::move(spec)), loop_back_(loop_back) {}
  struct Sent {
    Message message;
    std::thread::id thread;
  };
  void publish(const Message& m) override {
    require_finite(m);
    {
      std::lock_guard lock(mutex_);
      sent_.push_back({m, std::this_thread::get_id()});
    }
    changed_.notify_all();
    if (loop_back_ && std::holds_alternative<Estimate>(m)) inbox_.push(from(identity(), m));  // its own: queued
  }
  std::vector<EndpointMatch> matches() const override { return {}; }
  void flush(Topic, std::chrono::milliseconds) override {}
  void assert_liveliness(Topic) override {}
  std::string identity() const override { return "observer-participant"; }
  bool delivers_on_transport_threads() const override { return true; }
  void open_data() override {  // the component was admitted: a DDS endpoint makes its readers and writers here
    {
      std::lock_guard lock(mutex_);
      open_data_thread_ = std::this_thread::get_id();
    }
    changed_.notify_all();
  }
  /// Waits (at most 10 s) for open_data(); the thread that called it.
  std::thread::id opened_by() {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, 10s, [&] { return open_data_thread_ != std::thread::id{}; });
    return open_data_thread_;
  }

  /// Waits until `pred(sent)` holds (false after 10 s).
  template <class P>
  bool wait(P pred) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, 10s, [&] { return pred(sent_); });
  }
  std::vector<Sent> sent() {
    std::lock_guard lock(mutex_);
    return sent_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<Sent> sent_;
  std::thread::id open_data_thread_;
  bool loop_back_ = false;
};

bool has_estimate(const std::vector<TransportEndpoint::Sent>& sent, std::uint64_t k) {
  return std::any_of(sent.begin(), sent.end(), [k](const auto& x) {
    const auto* e = std::get_if<Estimate>(&x.message);
    return e != nullptr && e->stamp.step == k;
  });
}

PlantOutput sample_at(const config::Scenario& s, std::uint64_t k) {
  PlantOutput p;
  p.stamp = {k, s.time.time_of(k)};
  p.x = s.plant.x0 * (1.0 + 0.1 * static_cast<double>(k));
  p.y = s.plant.model.C0 * p.x;
  p.u_applied = Eigen::VectorXd::Constant(1, 0.01 * static_cast<double>(k));
  return p;
}

// No re-send and no heartbeat within a test: every estimate is the answer to a sample.
ComponentOptions quiet_options(bool direct) {
  ComponentOptions opts;
  opts.direct_dispatch = direct;
  opts.resend_period = std::chrono::duration<double>(60.0);
  opts.status_period = std::chrono::milliseconds(60000);
  return opts;
}

RunCommand run_command(std::uint64_t seq, std::vector<RunCommand::Binding> members) {
  RunCommand go;
  go.seq = seq;
  go.until_step = 1000;
  go.members = std::move(members);
  return go;
}

struct DispatchRun {
  std::vector<Estimate> estimates;
  std::vector<std::thread::id> estimate_threads;
  std::thread::id open_data_thread;
  std::thread::id service_thread, transport_thread;
};

// The Section 4 observer of the A4D DOBC scenario, driven by this thread as its transport: a RunUntil, then the
// plant's samples 0..9, each once the previous estimate is out.
DispatchRun drive_observer(bool direct, bool loop_back = false) {
  const auto s = testing::with_duration(config::load_scenario(testing::a4d("dobc.yaml")), 1.0);
  const auto planned = services::find_component(s, Role::Observer, "dob");
  TransportEndpoint ep(planned.endpoint(), loop_back);
  auto service = services::make_service(s, planned, ep, quiet_options(direct));
  DispatchRun out;
  out.transport_thread = std::this_thread::get_id();
  std::thread loop([&] { service->run(); });
  out.service_thread = loop.get_id();
  EXPECT_TRUE(ep.wait([](const auto& sent) {
    return std::any_of(sent.begin(), sent.end(), [](const auto& x) {
      const auto* st = std::get_if<Status>(&x.message);
      return st != nullptr && st->state == ComponentState::Ready;
    });
  })) << "the component did not say it is ready";
  ep.inbox().push(from("runner", run_command(1, {{"plant", Role::Plant, "plant-participant"}, {"dob", Role::Observer, ep.identity()}})));
  out.open_data_thread = ep.opened_by();  // the command is being handled: the samples below find the members known
  EXPECT_NE(out.open_data_thread, std::thread::id{}) << "the run command was not acted on";
  for (std::uint64_t k = 0; k < 10; ++k) {
    ep.inbox().push(from("plant-participant", sample_at(s, k)));
    EXPECT_TRUE(ep.wait([k](const auto& sent) { return has_estimate(sent, k); })) << "no estimate for sample " << k;
  }
  service->request_stop();
  service->request_stop();
  loop.join();
  for (const auto& x : ep.sent()) {
    if (const auto* e = std::get_if<Estimate>(&x.message)) {
      out.estimates.push_back(*e);
      out.estimate_threads.push_back(x.thread);
    }
  }
  return out;
}

TEST(Dispatch, InCallbackModeASampleIsHandledInTheThreadThatDeliveredItAndACommandOnTheComponentsOwn) {
  const auto run = drive_observer(true);
  ASSERT_EQ(run.estimates.size(), 10u);
  // Sample 0 may find the component still finishing the command (then it is queued); every later one is pushed
  // once the previous estimate is out, so it is handled where it was pushed.
  for (std::size_t k = 1; k < run.estimates.size(); ++k) {
    EXPECT_EQ(run.estimate_threads[k], run.transport_thread) << "estimate " << k << " was not made in the delivering thread";
  }
  EXPECT_EQ(run.open_data_thread, run.service_thread) << "a run command (it makes DDS entities) must be handled on the "
                                                          "component's thread, not in a DDS callback";
}

TEST(Dispatch, InThreadModeEverythingIsHandledOnTheComponentsThreadAndTheEstimatesAreTheSame) {
  const auto queued = drive_observer(false);
  const auto direct = drive_observer(true);
  ASSERT_EQ(queued.estimates.size(), 10u);
  ASSERT_EQ(direct.estimates.size(), 10u);
  for (std::size_t k = 0; k < queued.estimates.size(); ++k) {
    EXPECT_EQ(queued.estimate_threads[k], queued.service_thread) << k;
    EXPECT_EQ(queued.open_data_thread, queued.service_thread);
    EXPECT_EQ(queued.estimates[k].stamp.step, k);
    EXPECT_EQ(queued.estimates[k].d_hat, direct.estimates[k].d_hat) << k;  // bit for bit
    EXPECT_EQ(queued.estimates[k].w_hat, direct.estimates[k].w_hat) << k;
    EXPECT_EQ(queued.estimates[k].x_hat, direct.estimates[k].x_hat) << k;
  }
}

// A sample the component publishes to a reader of its own from inside a handler (Fast DDS's intra-process delivery)
// is queued: handled recursively it would take the component's lock twice (a hang, which the test's timeout ends).
TEST(Dispatch, ASampleAComponentSendsItselfFromInsideAHandlerIsQueuedNotHandledThere) {
  const auto run = drive_observer(true, true);
  ASSERT_EQ(run.estimates.size(), 10u);
  for (std::size_t k = 0; k < run.estimates.size(); ++k) EXPECT_EQ(run.estimates[k].stamp.step, k);
}

// Arrival order: a run command that admits a new member is queued (it is handled on the component's thread); that
// member's first sample, pushed right after it, must be handled after it, not before (as a stranger's, dropped).
TEST(Dispatch, ASampleThatArrivesWhileACommandWaitsInTheQueueIsHandledAfterIt) {
  const auto s = testing::with_duration(config::load_scenario(testing::a4d("dobc.yaml")), 1.0);
  const auto planned = services::find_component(s, Role::Observer, "dob");
  for (int round = 0; round < 20; ++round) {
    TransportEndpoint ep(planned.endpoint(), false);
    auto service = services::make_service(s, planned, ep, quiet_options(true));
    std::thread loop([&] { service->run(); });
    ASSERT_TRUE(ep.wait([](const auto& sent) {
      return std::any_of(sent.begin(), sent.end(), [](const auto& x) { return std::holds_alternative<Status>(x.message); });
    }));
    ep.inbox().push(from("runner", run_command(1, {{"dob", Role::Observer, ep.identity()}})));  // no plant yet
    ASSERT_NE(ep.opened_by(), std::thread::id{});
    std::this_thread::sleep_for(20ms);  // the first command is done: samples may now be handled in this thread
    ep.inbox().push(from("runner", run_command(2, {{"plant", Role::Plant, "plant-participant"}, {"dob", Role::Observer, ep.identity()}})));
    ep.inbox().push(from("plant-participant", sample_at(s, 0)));  // right behind the command that admits its sender
    const bool answered = ep.wait([](const auto& sent) { return has_estimate(sent, 0); });
    service->request_stop();
    service->request_stop();
    loop.join();
    ASSERT_TRUE(answered) << "round " << round << ": the sample was handled before the command that admits its sender";
  }
}

}  // namespace
}  // namespace dobcsim
