#pragma once
// The life cycle shared by the plant, disturbance generator, observer and controller services: the state machine of
// lifecycle.h, whose table every change of state goes through (an event it refuses fails the component).
//
//   starting → ready (endpoints created, the service's configure(), heartbeat running) → running ⇄ paused → done
//   a stop request with steps before the hold left → draining → shutting down; Stop, Abort, a refusal → shutting down
//   → finalized (end()); any state → failed (an exception in the logic, a rejected sample).
//   Stop → exit 0; a stop request or Abort → kExitStopped; a refusal → kExitBadInput (util/exit_codes.h).
//   The service's shutdown() is called once, from end(), before the last record rows and status go out.
//
// Threads: the service's handlers run one at a time, never concurrently, each with the component's lock held.
// With a DDS endpoint (Endpoint::delivers_on_transport_threads) and `direct_dispatch` (the default), a data
// sample or a rejection is handled in the DDS thread that received it: a lockstep hop then costs no thread
// wake-up (docs/benchmarks.md). Run commands, liveliness changes, local events and the timers are handled by
// the caller of run(), which also takes whatever was queued: events pushed from inside a handler (a sample this
// process publishes to itself) are queued, never handled recursively, and so is everything until the component
// has been admitted and its data endpoints exist. Events are handled in arrival order (a sample that arrives
// while a command waits in the queue is queued behind it). No exception leaves a DDS callback.
//
// Status (state, last step, endpoint matches) is published on
// every change and every `status_period` as a heartbeat. If nothing arrives for `resend_period` while the
// component has published something, it re-sends its latest output (on_resend): this is how the lockstep
// recovers from a sample lost during discovery. Receivers ignore samples for steps they have completed,
// so a re-sent sample is harmless. The wall clock is used for these timeouts only, never for results.
//
// Stuck writers (DDS): a re-sent sample travels on the same reliable writer, so re-sending cannot help when that
// writer's protocol state with a reader has gone wrong. Fast DDS 2.9.1 has been seen to get there after a reader
// that matched the writer left (docs/protocol.md, "Stuck writers"): the reader then never takes another sample of
// it. So a running component that has made no progress for kRenewAfter (1.5 s), its step before the run's hold,
// replaces the writer of its lockstep output (the plant's output, an observer's estimate) with a new one
// and re-sends its latest output there; again every kRenewAgain (3 s) while it stays stuck. It says so on stderr.
// Results do not change: a renewal only changes which writer carries the same samples.
//
// Who may talk to it: every run command lists the members the runner admitted, each bound to the participant
// identity it was admitted as. A sample is handled only if its participant is a member whose role writes that
// topic; others are dropped and counted per topic (Status::drops). A malformed sample (Rejected) from such a
// member fails the component; from anyone else it is counted and dropped. Samples that arrive before the first
// run command are held until it comes. A participant the runner lists as refused (it claimed a member's name)
// that is this component itself stops at once with kExitStopped and says why. A component's data endpoints are
// opened (Endpoint::open_data) when a command first lists it as a member: a participant that is never admitted
// never matches a data topic, so it cannot disturb the run's readers and writers at the DDS level either.
//
// Timing (opt-in: ComponentOptions::timing_file, dobcsim-run --timing): each service times its compute of a step
// with time_step() (the plant's integrator step, the observer's estimate, the control law, the disturbance
// source's segment), into a fixed-size record::StepTiming; end() writes the figures to that file. Without a timing
// file no clock is read; with one, nothing measured reaches a message, the record or the status.
#include "dobcsim/record/step_timing.h"
#include "dobcsim/runtime/endpoint.h"
#include "dobcsim/runtime/lifecycle.h"
#include "dobcsim/util/exit_codes.h"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace dobcsim::runtime {

struct ComponentOptions {
  std::chrono::milliseconds status_period{200};
  std::size_t record_batch = 50;                   ///< rows per dobcsim/record message
  std::chrono::milliseconds record_latency{50};    ///< a partial batch is sent after this long
  std::chrono::duration<double> resend_period{0.05};  ///< first re-send; doubles up to 1 s while nothing arrives
  std::chrono::milliseconds drain_timeout{3000};       ///< a stop request waits at most this long for caught_up()
  /// Handle samples in the transport thread that delivered them (see above); false: always on run()'s thread.
  bool direct_dispatch = true;
  /// Opt-in timing (dobcsim-run --timing; record/step_timing.h): when set, the component measures its compute of
  /// each step (steady clock; never the wait for a message) and end() writes the figures to this file. Empty: no
  /// clock is read.
  std::filesystem::path timing_file;
};


class Component {
 public:
  Component(std::string name, Role role, Endpoint& endpoint, ComponentOptions options);
  virtual ~Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  using Clock = std::chrono::steady_clock;
  /// Runs the event loop until Stop, Abort, a failure or request_stop(); returns an ExitCode. It is
  /// begin(), then step() on each event or deadline, then end(); a scheduler that runs several components on one
  /// thread (services::InlineLauncher) calls the same pieces through poll().
  int run();
  void begin();
  /// Handles every event queued now (and after each, the timers that are due); with none queued, the timers due at
  /// `now` (the caller's clock reading, one for several components). Never blocks. True if it did anything.
  bool poll(Clock::time_point now);
  /// When the component next has something to do if no event arrives (a re-send, a heartbeat, real-time pacing).
  Clock::time_point next_deadline() const;
  bool finished() const { return life_.finished(); }
  /// The last status and the record flushed; returns the ExitCode.
  int end();
  /// Thread-safe and async-signal-safe-adjacent (it only pushes an event): ends run() with kExitStopped, once the
  /// component has done its work for every step before the run's current hold (caught_up), or after drain_timeout.
  /// A component stopped at a hold (a timeline stop) so leaves no hole in the record however far it lagged; a
  /// second request ends it at once.
  void request_stop();

  const std::string& name() const { return name_; }
  /// What its state says (why it stopped or failed, once run() has returned).
  const std::string& state_message() const { return state_message_; }
  ComponentState state() const { return life_.reported(); }
  const Lifecycle& lifecycle() const { return life_; }
  std::uint64_t step() const { return step_; }
  /// The compute time of its steps so far; nullptr unless ComponentOptions::timing_file is set.
  const record::StepTiming* timing() const { return timing_.get(); }

 protected:
  /// Times one step's compute while it lives, into timing() (a scope around the law's update, the integrator's step):
  /// `const auto timed = time_step();`. Without timing it reads no clock.
  class TimedStep {
   public:
    explicit TimedStep(record::StepTiming* timing) : timing_(timing) {
      if (timing_ != nullptr) start_ = Clock::now();
    }
    ~TimedStep() {
      if (timing_ != nullptr) timing_->add(std::chrono::duration<double>(Clock::now() - start_).count());
    }
    TimedStep(const TimedStep&) = delete;
    TimedStep& operator=(const TimedStep&) = delete;

   private:
    record::StepTiming* timing_;
    Clock::time_point start_{};
  };
  TimedStep time_step() { return TimedStep(timing_.get()); }

  /// begin(), before the component reports ready: the service's configure hook (its user component's on_configure).
  /// Throwing fails the component.
  virtual void configure() {}
  /// end(), once, when its loop is over (`why`; `message`: the stop, abort or failure message), before its last
  /// record rows and status go out. Throwing fails a component that had not failed.
  virtual void shutdown(EndReason /*why*/, const std::string& /*message*/) {}
  /// Every new run command, as soon as it arrives: before the samples it releases (those held until the run
  /// started) are handled, and before on_run_until. The controller reads whom the plant obeys here.
  virtual void on_command_arrived(const RunCommand&) {}
  /// A data sample (any topic but RunCommand, which the base handles).
  virtual void handle(const Delivery& delivery) = 0;
  virtual void on_run_until(std::uint64_t until_step, const RunCommand& command) = 0;
  /// A matched writer lost (or regained) liveliness.
  virtual void on_writer_liveliness(const WriterLiveliness&) {}
  /// Re-send the latest output(s); called after resend_period without input.
  virtual void on_resend() = 0;
  /// What the component waits for now, for the status heartbeat ("" if nothing). Called on the loop thread.
  virtual std::string waiting_for() const { return {}; }
  /// Loop statistics for the status (the plant reports them).
  virtual LoopStats loop_stats() const { return {}; }
  /// Real time: the modelled links it receives on, as measured so far (for the status; net::TimedLinkQueue).
  virtual std::vector<LinkReport> link_reports() const { return {}; }
  /// A wall-clock wake-up the component wants (real-time pacing): on_wakeup() runs at or after this time.
  virtual std::chrono::steady_clock::time_point wakeup_time() const { return std::chrono::steady_clock::time_point::max(); }
  virtual void on_wakeup() {}
  /// Its work for every step before `until_step` (the run's hold) is done: a stop request waits for this.
  virtual bool caught_up(std::uint64_t /*until_step*/) const { return true; }

  void publish(const Message& message);
  void publish(Message&& message);  ///< a message made to be sent (a temporary) is handed over, not copied
  /// Adds step `stamp`'s row to this component's record (see RecordBatch for each role's columns). Rows go out
  /// in batches; a batch is also sent when the component pauses, finishes or fails, so the recorder has every
  /// step a component completed unless the process is killed (then it loses at most one batch).
  void record(const StepStamp& stamp, const Eigen::Ref<const Eigen::VectorXd>& row, const std::string& text = {});
  void set_state(ComponentState state, std::string message = {});
  void set_step(std::uint64_t step) { step_ = step; }
  void set_strength(std::int32_t strength) { strength_ = strength; }
  /// Marks that this component has output worth re-sending.
  void mark_published() { has_output_ = true; }
  /// The last step it published an output for (set_step after a publish); none before its first.
  std::optional<std::uint64_t> last_output_step() const {
    return has_output_ ? std::optional<std::uint64_t>(step_) : std::nullopt;
  }
  Endpoint& endpoint() { return endpoint_; }

 private:
  void publish_status();
  void dispatch(const Event& event);
  /// One turn of the loop: the event (if any), then, if `timers`, the timers. Never throws.
  void step(const Event* event, bool timers = true);
  /// The wall-clock upkeep among the timers, driven by time, not by steps: the re-send, the flush of a partial
  /// record batch (record_latency), the liveliness assertion, the status heartbeat; and before the run, a status
  /// as soon as its endpoints' matches change (the runner releases the run once every member reports all its
  /// matches: it need not wait for the next heartbeat). It may allocate (a status is
  /// built afresh; a partial batch has another size); the step path does not (tests/system/allocation_test.cpp).
  void housekeeping(Clock::time_point now);
  /// The stuck-writer renewal (above), from run()'s thread without the component's lock: it suspends direct
  /// dispatch and waits until no transport thread is inside deliver(), then renews under the lock.
  void renew_stuck_writers();
  /// Inbox::Handler of run(): handles a transport thread's event at once, or returns false to have it queued.
  bool deliver(Event& event);
  /// Fails it (never throws: called from the handlers' catch blocks). A failed component stays failed.
  void fail(const std::string& why);
  /// Its loop ends for `why` with `message` as its state message.
  void finish(EndReason why, std::string message);
  void flush_record();
  /// ComponentOptions::timing_file: the figures of timing_, written at the end (never fails the component).
  void write_timing() const;
  void on_command(const RunCommand& command);
  /// The member bound to `participant` may write `topic`.
  bool admitted(const std::string& participant, Topic topic) const;
  TopicDrops& drops(Topic topic);

  std::string name_;
  Role role_;
  Endpoint& endpoint_;
  ComponentOptions options_;
  Lifecycle life_;
  std::string state_message_;
  std::uint64_t step_ = 0;
  std::int32_t strength_ = 0;
  std::uint64_t last_command_seq_ = 0;
  bool has_output_ = false;
  StepStamp record_stamp_;                // of the first row not sent yet
  std::uint64_t record_sent_ = 0;         // rows sent so far (a stopped component says where its record ends)
  std::uint64_t record_last_step_ = 0;    // the step of the last row sent
  std::vector<std::string> record_text_;  // a text per row: the first record_count_ are this batch's
  std::size_t record_count_ = 0;          // rows not sent yet
  std::vector<double> record_rows_;       // row-major, record_width_ per row
  Message record_message_{RecordBatch{}};  // the batch is built here (storage reused)
  Eigen::Index record_width_ = 0;
  std::chrono::steady_clock::time_point record_since_;
  std::uint64_t until_ = 0;                 // of the last RunUntil
  // Draining (a stop requested): it finishes the steps before drain_until_, or gives up at drain_deadline_.
  std::uint64_t drain_until_ = 0;
  std::string drain_reason_;
  Clock::time_point drain_deadline_ = Clock::time_point::max();
  // Loop timers (wall clock; never used for results).
  Clock::duration resend_first_{}, resend_max_{}, resend_after_{};
  bool asserts_ = false;  // writes dobcsim/control: asserts its liveliness
  Clock::time_point next_status_, next_liveliness_, last_input_;
  std::int64_t status_matched_ = -1;  // the peers matched over every topic, as the last status reported them
  Clock::duration liveliness_period_{};  ///< from the endpoint: a quarter of the control writer's lease
  bool have_members_ = false;                        // a run command with the members has arrived
  bool data_open_ = false;                           // this component was admitted: its data endpoints exist
  std::map<std::string, std::uint32_t> members_;     // participant identity → the topics its roles write (bit t)
  std::deque<Event> held_;                           // data events that came before the members were known
  std::vector<TopicDrops> drops_;
  std::mutex loop_mutex_;                            // held by whichever thread runs step()
  std::atomic<bool> direct_ready_{false};            // the data endpoints exist: deliver() may handle events
  std::atomic<int> in_deliver_{0};                   // transport threads inside deliver() (renew_stuck_writers)
  std::uint64_t progress_step_ = 0;                  // step_ when it last changed, and when that was seen:
  Clock::time_point progress_at_, next_renewal_;     // the stuck-writer renewal's clock
  bool renew_due_ = false;                           // housekeeping found it stuck: run() renews
  bool renews_ = false;                              // it writes a lockstep output (renewed_when_stuck)
  Clock::time_point waiting_until_ = Clock::time_point::max();  // the deadline run()'s thread waits for
  std::unique_ptr<record::StepTiming> timing_;       // options_.timing_file set: the steps' compute times
};

}  // namespace dobcsim::runtime
