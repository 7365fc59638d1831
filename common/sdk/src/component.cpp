#include "dobcsim/runtime/component.h"

#include <unistd.h>

#include "dobcsim/record/atomic_file.h"
#include "dobcsim/runtime/wiring.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <thread>
#include <utility>

namespace dobcsim::runtime {
using Clock = std::chrono::steady_clock;
// The stuck-writer renewal (component.h): after this long without progress, and again every kRenewAgain.
constexpr auto kRenewAfter = std::chrono::milliseconds(1500);
constexpr auto kRenewAgain = std::chrono::milliseconds(3000);
// The lockstep outputs: one sample outstanding at a time, the latest re-sent (on_resend). Not the commands (their
// writer's liveliness is the controller's, for failover), the disturbance batches or the records (every sample
// of those is needed, not only the latest).
bool renewed_when_stuck(Topic t) { return t == Topic::PlantOutput || t == Topic::Estimate; }

namespace {
constexpr std::size_t kMaxHeld = 100000;  // data events held before the first run command (a few in practice)
// How many components' step() this thread is inside: an event pushed from inside one is queued (see deliver).
thread_local int t_stepping = 0;
struct Stepping {
  Stepping() { ++t_stepping; }
  ~Stepping() { --t_stepping; }
  Stepping(const Stepping&) = delete;
  Stepping& operator=(const Stepping&) = delete;
  Inbox::QueueOnly queue_only;  // pushes from inside the step take no handler's lock under the component's
};
static_assert(kTopicCount <= 32, "members_ holds a member's topics as the bits of a std::uint32_t");
}  // namespace

Component::Component(std::string name, Role role, Endpoint& endpoint, ComponentOptions options)
    : name_(std::move(name)), role_(role), endpoint_(endpoint), options_(std::move(options)) {
  if (!options_.timing_file.empty()) timing_ = std::make_unique<record::StepTiming>();
}

void Component::request_stop() { endpoint_.inbox().push(LocalEvent{LocalEvent::Kind::StopRequested, name_, 0, "stop requested"}); }

void Component::publish(const Message& message) {
  endpoint_.publish(message);
  mark_published();
}

void Component::publish(Message&& message) {
  endpoint_.publish_owned(std::move(message));
  mark_published();
}

void Component::record(const StepStamp& stamp, const Eigen::Ref<const Eigen::VectorXd>& row, const std::string& text) {
  const auto rows = static_cast<std::uint64_t>(record_count_);
  if (rows > 0 && (stamp.step != record_stamp_.step + rows || row.size() != record_width_)) flush_record();
  if (record_count_ == 0) {
    record_stamp_ = stamp;
    record_width_ = row.size();
    record_since_ = std::chrono::steady_clock::now();
  }
  record_rows_.insert(record_rows_.end(), row.data(), row.data() + row.size());  // capacity kept across batches
  if (record_text_.size() == record_count_) record_text_.emplace_back();
  record_text_[record_count_++] = text;  // assigned over the last batch's string: no allocation once long enough
  if (record_count_ >= options_.record_batch) flush_record();
}

void Component::flush_record() {
  if (record_count_ == 0) return;
  // The rows stay here until they are sent (a failed send leaves them for the next flush). The batch is built in
  // the same message every time, so a full batch of the same width allocates nothing.
  auto& batch = std::get<RecordBatch>(record_message_);
  batch.component = name_;
  batch.role = role_;
  batch.stamp = record_stamp_;
  batch.values = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      record_rows_.data(), static_cast<Eigen::Index>(record_count_), record_width_);
  batch.text.resize(record_count_);
  for (std::size_t i = 0; i < record_count_; ++i) batch.text[i] = record_text_[i];
  endpoint_.publish(record_message_);
  record_sent_ += record_count_;
  record_last_step_ = record_stamp_.step + record_count_ - 1;
  record_rows_.clear();
  record_count_ = 0;
}

void Component::set_state(ComponentState state, std::string message) {
  const ComponentState before = life_.reported();
  if (state == before && message == state_message_) return;
  life_.report(state);  // a transition the life cycle refuses throws here, before anything changes: the handler fails
  if (state != before && state != ComponentState::Running) flush_record();  // paused, done: send it all
  state_message_ = std::move(message);
  publish_status();
}

namespace {
std::int64_t matched_total(const std::vector<EndpointMatch>& matches) {
  std::int64_t n = 0;
  for (const auto& m : matches) n += m.matched;
  return n;
}
}  // namespace

void Component::publish_status() {
  Status s;
  s.name = name_;
  s.role = role_;
  s.state = life_.reported();
  s.step = step_;
  s.strength = strength_;
  s.pid = static_cast<std::int32_t>(::getpid());
  s.matches = endpoint_.matches();
  status_matched_ = matched_total(s.matches);
  s.message = state_message_;
  if (s.message.empty() && s.state != ComponentState::Done) s.message = waiting_for();
  s.stats = loop_stats();
  s.drops = drops_;
  s.links = link_reports();
  endpoint_.publish_owned(std::move(s));
}

TopicDrops& Component::drops(Topic topic) {
  for (auto& d : drops_) {
    if (d.topic == topic) return d;
  }
  drops_.push_back({topic, 0, 0});
  return drops_.back();
}

bool Component::admitted(const std::string& participant, Topic topic) const {
  const auto it = members_.find(participant);
  return it != members_.end() && (it->second >> static_cast<unsigned>(topic) & 1u) != 0;
}

void Component::on_command(const RunCommand& cmd) {
  const std::string me = endpoint_.identity();
  for (const auto& r : cmd.refused) {
    if (r.identity == me) {
      finish(EndReason::Refused,  // its name is the input refused: kExitBadInput
             "refused by the runner: the run already has a " + std::string(role_name(r.role)) + " named '" + r.name +
                 "' (another process); start this one under another name");
      std::fprintf(stderr, "%s: %s\n", name_.c_str(), state_message_.c_str());
      return;
    }
  }
  members_.clear();
  for (const auto& m : cmd.members) {
    auto& topics = members_[m.identity];
    for (const Topic t : endpoint_spec(m.role, "").writes) topics |= 1u << static_cast<unsigned>(t);
  }
  if (!data_open_ && members_.count(me) != 0) {
    endpoint_.open_data();  // admitted: now (and only now) this participant matches the data topics
    data_open_ = true;
    direct_ready_.store(true, std::memory_order_release);  // no endpoint is created from here on (see deliver)
  }
  on_command_arrived(cmd);
  // Samples are held until the run starts (not at an Admit: the members are still being admitted, and a peer's
  // sample must not be dropped as a stranger's only because its admission is still on its way).
  if (!have_members_ && cmd.kind != RunCommandKind::Admit) {
    have_members_ = true;
    std::deque<Event> held;
    held.swap(held_);
    for (const auto& e : held) dispatch(e);  // now they can be checked
  }
}

void Component::dispatch(const Event& event) {
  if (const auto* d = std::get_if<Delivery>(&event)) {
    if (const auto* cmd = std::get_if<RunCommand>(&d->message)) {
      if (cmd->seq <= last_command_seq_) return;  // a repeat of a command already acted on
      last_command_seq_ = cmd->seq;
      on_command(*cmd);
      if (life_.finished()) return;
      switch (cmd->kind) {
        case RunCommandKind::RunUntil:
          until_ = cmd->until_step;
          on_run_until(cmd->until_step, *cmd);
          break;
        case RunCommandKind::Stop:
          finish(EndReason::EndOfRun, state_message_);  // its message stays
          break;
        case RunCommandKind::Admit: break;  // the members only (on_command)
        case RunCommandKind::Abort:
          finish(EndReason::Aborted, "aborted by the runner: " + cmd->reason);
          break;
      }
      return;
    }
    const Topic topic = topic_of(d->message);
    if (!have_members_) {
      if (held_.size() < kMaxHeld) held_.push_back(event);
      return;
    }
    if (!admitted(d->participant, topic)) {
      ++drops(topic).unbound;
      return;
    }
    handle(*d);
  } else if (const auto* r = std::get_if<Rejected>(&event)) {
    if (!have_members_) {
      if (held_.size() < kMaxHeld) held_.push_back(event);
      return;
    }
    if (!admitted(r->participant, r->topic)) {
      ++drops(r->topic).malformed;  // not a member's output: counted, never fatal
      return;
    }
    throw std::runtime_error("rejected a sample on " + std::string(topic_name(r->topic)) + " from writer " + r->writer +
                             ": " + r->reason);
  } else if (const auto* w = std::get_if<WriterLiveliness>(&event)) {
    on_writer_liveliness(*w);
  } else if (const auto* l = std::get_if<LocalEvent>(&event)) {
    if (l->kind == LocalEvent::Kind::TransportError) {
      throw std::runtime_error("the transport's callback for " + l->name + " failed (" + std::to_string(l->code) +
                               (l->code == 1 ? " error" : " errors") + " so far): " + l->text);
    }
    if (l->kind == LocalEvent::Kind::StopRequested) {
      if (life_.draining() || !have_members_ || until_ == 0 || caught_up(until_)) {
        finish(EndReason::Stopped, l->text);
      } else {  // finish the steps before the hold first (see request_stop)
        life_.apply(LifeEvent::Drain);
        drain_until_ = until_;
        drain_reason_ = l->text;
        drain_deadline_ = Clock::now() + options_.drain_timeout;
      }
    }
  }
}

void Component::finish(EndReason why, std::string message) {
  life_.apply(LifeEvent::Finish, why);
  state_message_ = std::move(message);
}

void Component::fail(const std::string& why) {
  if (!life_.allows(LifeEvent::Fail)) return;  // failed already: the first failure stands
  life_.apply(LifeEvent::Fail);
  state_message_ = why;
}

void Component::begin() {
  resend_first_ = std::chrono::duration_cast<Clock::duration>(options_.resend_period);
  resend_max_ = std::max<Clock::duration>(resend_first_, std::chrono::seconds(1));
  resend_after_ = resend_first_;
  const auto& writes = endpoint_.spec().writes;
  asserts_ = std::find(writes.begin(), writes.end(), Topic::Control) != writes.end();
  renews_ = std::any_of(writes.begin(), writes.end(), renewed_when_stuck);
  const auto now = Clock::now();
  next_status_ = now + options_.status_period;
  record_since_ = now;
  next_liveliness_ = now;
  const auto lease_quarter = endpoint_.liveliness_period(Topic::Control);  // the QoS profile's lease / 4
  liveliness_period_ = lease_quarter.count() > 0 ? std::chrono::duration_cast<Clock::duration>(lease_quarter)
                                                 : std::chrono::hours(24);  // no lease: asserting changes nothing
  last_input_ = now;
  progress_at_ = now;
  next_renewal_ = now + kRenewAfter;
  try {
    configure();
    life_.apply(LifeEvent::Configure);
    publish_status();
  } catch (const std::exception& e) {
    fail(e.what());
  } catch (...) {
    fail("an exception that is not a std::exception");
  }
}

Component::Clock::time_point Component::next_deadline() const {
  auto deadline = has_output_ ? std::min(next_status_, last_input_ + resend_after_) : next_status_;
  if (asserts_) deadline = std::min(deadline, next_liveliness_);
  if (record_count_ != 0) deadline = std::min(deadline, record_since_ + options_.record_latency);
  if (life_.draining()) deadline = std::min(deadline, drain_deadline_);
  return std::min(deadline, wakeup_time());
}

void Component::step(const Event* event, bool timers) {
  const Stepping stepping;
  try {
    if (event != nullptr) dispatch(*event);
    if (life_.finished()) return;
    const auto now = Clock::now();
    if (life_.draining() && (caught_up(drain_until_) || now >= drain_deadline_)) {
      finish(EndReason::Stopped, caught_up(drain_until_) ? drain_reason_
                                                         : drain_reason_ + " (gave up waiting for the steps before " +
                                                               std::to_string(drain_until_) + ")");
      return;
    }
    if (event != nullptr) {
      const auto* d = std::get_if<Delivery>(event);
      if (d != nullptr && !std::holds_alternative<RunCommand>(d->message)) {
        last_input_ = now;
        resend_after_ = resend_first_;
      }
    }
    if (!timers) return;
    if (now >= wakeup_time()) on_wakeup();
    housekeeping(now);
  } catch (const std::exception& e) {
    fail(e.what());
  } catch (...) {  // not a std::exception: still a failure with a message, never an escape into a DDS callback
    fail("an exception that is not a std::exception");
  }
}

void Component::housekeeping(Clock::time_point now) {
  if (step_ != progress_step_ || !has_output_ || life_.state() != LifeState::Running) {
    progress_step_ = step_;
    progress_at_ = now;
    next_renewal_ = now + kRenewAfter;
  } else if (now >= next_renewal_ && step_ < until_ && renews_ && endpoint_.delivers_on_transport_threads()) {
    renew_due_ = true;
    next_renewal_ = now + kRenewAgain;
  }
  if (has_output_ && now >= last_input_ + resend_after_) {
    on_resend();
    last_input_ = now;
    resend_after_ = std::min(resend_after_ * 2, resend_max_);
  }
  if (record_count_ != 0 && now - record_since_ >= options_.record_latency) flush_record();
  if (asserts_ && now >= next_liveliness_) {
    endpoint_.assert_liveliness(Topic::Control);
    next_liveliness_ = now + liveliness_period_;
  }
  const bool before_run = life_.state() == LifeState::Starting || life_.state() == LifeState::Ready;
  if (now >= next_status_ || (before_run && matched_total(endpoint_.matches()) != status_matched_)) {
    publish_status();
    next_status_ = now + options_.status_period;
  }
}

bool Component::poll(Clock::time_point now) {
  bool worked = false;
  while (!life_.finished()) {
    const auto event = endpoint_.inbox().try_pop();
    if (!event) break;
    step(&*event);  // the timers too
    worked = true;
  }
  if (!worked && !life_.finished() && now >= next_deadline()) {
    step(nullptr);
    worked = true;
  }
  return worked;
}

int Component::end() {
  const bool had_failed = life_.failed();
  try {
    shutdown(life_.end_reason().value_or(EndReason::EndOfRun), state_message_);  // a live one ends with the run
  } catch (const std::exception& e) {
    if (!had_failed) fail(e.what());
  } catch (...) {
    if (!had_failed) fail("an exception that is not a std::exception");
  }
  if (!life_.failed()) {
    try {
      flush_record();
      life_.apply(LifeEvent::Close);  // reports done if it ended with the run (EndOfRun)
      publish_status();
    } catch (const std::exception& e) {
      fail(e.what());
    }
  }
  if (life_.failed()) {
    try {
      flush_record();
    } catch (...) {
    }
    try {
      publish_status();
    } catch (...) {
    }
  }
  try {
    // The last record rows and status must reach the runner before the participant goes: a component stopped
    // mid-run (an observer leaving on the timeline) sends its last rows here, and the recorder waits for them.
    // Under load an acknowledgment can take well over 0.5 s (the container CI lost an observer's last batch so);
    // the wait ends as soon as the runner has acknowledged, so only a loaded or missing runner makes it long.
    endpoint_.flush(Topic::Record, std::chrono::milliseconds(5000));
    endpoint_.flush(Topic::Status, std::chrono::milliseconds(1000));
  } catch (...) {
  }
  write_timing();
  const int exit_code = life_.exit_code();
  if (exit_code == kExitStopped) {  // stopped (a timeline stop, a signal, the runner's abort): say where it ended
    std::fprintf(stderr, "%s: %s; at step %llu, record rows sent: %s\n", name_.c_str(), state_message_.c_str(),
                 static_cast<unsigned long long>(step_),
                 record_sent_ == 0 ? "none" : ("to step " + std::to_string(record_last_step_)).c_str());
  }
  return exit_code;
}

void Component::write_timing() const {
  if (!timing_) return;
  // Figures about the run, not of it: a file that cannot be written is said, and changes neither the component's
  // exit code nor anything of the run (the runner lists the component under timing.json's "missing").
  try {
    const std::string role(role_name(role_));
    record::write_file_atomic(options_.timing_file,
                              record::timing_component_json(record::summarize(name_, role, record::timing_measures(role), *timing_)));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: could not write its timing: %s\n", name_.c_str(), e.what());
  }
}

bool Component::deliver(Event& event) {
  // Queued (false), and so handled by run()'s thread:
  // - anything pushed from inside a step (this process's own sample, another component's publish in the same
  //   thread), so that no lock is taken twice and no handler runs inside another;
  // - everything until the data endpoints exist: a DDS thread must not wait for the component's lock while the
  //   component creates readers and writers under it (Fast DDS takes the receiver's lock to register them, which
  //   the waiting thread holds);
  // - run commands (they may create those endpoints) and what comes on the control topics;
  // - liveliness changes (Fast DDS's timer thread, which may hold its locks; a failover may publish) and local
  //   events (this process's own).
  if (t_stepping > 0) return false;
  // Counted before direct_ready_ is read (both sequentially consistent): once renew_stuck_writers has cleared
  // direct_ready_ and then seen no thread here, none can be inside a step, nor wait for the lock.
  in_deliver_.fetch_add(1);
  struct Leave {
    std::atomic<int>& n;
    ~Leave() { n.fetch_sub(1); }
  } leave{in_deliver_};
  if (!direct_ready_.load()) return false;
  if (std::holds_alternative<LocalEvent>(event) || std::holds_alternative<WriterLiveliness>(event)) return false;
  if (const auto* d = std::get_if<Delivery>(&event); d != nullptr && std::holds_alternative<RunCommand>(d->message)) return false;
  if (const auto* r = std::get_if<Rejected>(&event); r != nullptr && (r->topic == Topic::RunCommand || r->topic == Topic::Status)) {
    return false;
  }
  try {
    std::lock_guard lock(loop_mutex_);
    auto& inbox = endpoint_.inbox();
    // Arrival order: an event queued before this one (a run command) is handled first. Events leave the queue
    // only under this lock, so an empty queue here means every earlier one has been handled.
    if (life_.finished() || !inbox.empty()) {
      inbox.enqueue(std::move(event));
      return true;
    }
    step(&event, false);  // the event only: the timers are run()'s thread's
    // run()'s thread sleeps until waiting_until_: wake it if it must do something sooner, or stop.
    if (life_.finished() || next_deadline() < waiting_until_) inbox.wake();
    return true;
  } catch (...) {  // the lock or the queue failed (step() catches everything): let push() queue it
    return false;
  }
}

void Component::renew_stuck_writers() {
  // Creating a DDS writer takes Fast DDS's locks, which a transport thread waiting in deliver() for loop_mutex_
  // holds: so direct dispatch is suspended first (new events are queued), and the lock is taken only once no
  // transport thread is inside deliver() any more.
  const bool direct = direct_ready_.exchange(false);
  while (in_deliver_.load() != 0) std::this_thread::yield();
  {
    std::lock_guard lock(loop_mutex_);
    const double stuck_s = std::chrono::duration<double>(Clock::now() - progress_at_).count();
    try {
      if (!life_.finished()) {
        for (const Topic t : endpoint_.spec().writes) {
          if (!renewed_when_stuck(t)) continue;
          endpoint_.renew_writer(t);
          std::fprintf(stderr, "%s: no progress for %.1f s at step %llu: renewed its %s writer (docs/protocol.md, \"Stuck writers\")\n",
                       name_.c_str(), stuck_s, static_cast<unsigned long long>(step_), std::string(topic_name(t)).c_str());
        }
        on_resend();  // its latest output again, on the new writer
      }
    } catch (const std::exception& e) {
      fail(std::string("renewing a stuck writer: ") + e.what());
    }
  }
  if (direct) direct_ready_.store(true);
  endpoint_.inbox().wake();  // what was queued meanwhile is run()'s to take
}

int Component::run() {
  auto& inbox = endpoint_.inbox();
  // The handler is removed however run() ends (calls in progress are waited for): no DDS thread may call into a
  // component that is gone.
  struct Handler {
    Inbox* inbox = nullptr;
    ~Handler() { clear(); }
    void clear() {
      if (inbox != nullptr) inbox->set_handler(nullptr);
      inbox = nullptr;
    }
  } handler;
  if (options_.direct_dispatch && endpoint_.delivers_on_transport_threads()) {
    inbox.set_handler([this](Event& e) { return deliver(e); });
    handler.inbox = &inbox;
  }
  {
    std::lock_guard lock(loop_mutex_);
    begin();
  }
  for (;;) {
    {
      std::lock_guard lock(loop_mutex_);
      if (life_.finished()) break;
      waiting_until_ = next_deadline();
    }
    inbox.wait_until(waiting_until_);  // an event queued, a wake(), or the deadline; waiting_until_ is this thread's
    bool renew = false;
    {
      std::lock_guard lock(loop_mutex_);
      if (life_.finished()) break;  // a transport thread's event ended it while this one waited
      const auto event = inbox.try_pop();  // taken under the lock: see deliver()
      step(event ? &*event : nullptr);
      renew = std::exchange(renew_due_, false);
    }
    if (renew) renew_stuck_writers();
  }
  handler.clear();  // later events are queued, unread
  return end();
}

}  // namespace dobcsim::runtime
