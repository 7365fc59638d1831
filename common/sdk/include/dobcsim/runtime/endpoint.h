#pragma once
// A component's connection to the others: a DDS DomainParticipant in the distributed build
// (dobcsim::dds::DdsEndpoint), or a port on an InMemoryBus when every component runs in one process.
// Services are written against this interface only, so the same code runs both ways.
//
// Incoming samples, rejections and liveliness changes arrive as Events in the endpoint's Inbox, in arrival
// order. The component that reads the inbox either takes them out on its own thread, or (Inbox::set_handler,
// DDS endpoints only) handles each in the transport thread that delivered it, serialized with its own thread.
#include "dobcsim/runtime/messages.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <deque>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <variant>
#include <vector>

namespace dobcsim::runtime {

/// A sample that arrived, with the writer that sent it and the participant (process) that writer belongs to:
/// `participant` is what Endpoint::identity() is on the sender's side, the identity the runner binds a member to.
struct Delivery {
  Message message;
  std::string writer;
  std::string participant;
  /// [s] from the sender's write to the reception here, from the transport's timestamps (DDS: the source and
  /// reception timestamps); 0 where unknown (the in-memory bus). Measurement only (real-time link reports).
  double transport = 0.0;
};
/// A sample that arrived but was refused (non-finite value, wrong shape); never reaches the component logic.
struct Rejected {
  Topic topic = Topic::Status;
  std::string writer;
  std::string reason;
  std::string participant;
};
/// A matched writer stopped asserting its liveliness (alive = false: for example it was killed) or
/// started again (alive = true).
struct WriterLiveliness {
  Topic topic = Topic::Status;
  std::string writer;
  bool alive = false;
};
/// Events raised inside the process (a signal, a child process that exited, an error inside a transport callback,
/// which cannot throw: `name` is the topic, `text` the error, `code` how many such errors the endpoint has counted).
struct LocalEvent {
  enum class Kind { StopRequested, ChildExited, TransportError } kind = Kind::StopRequested;
  std::string name;
  int code = 0;  ///< exit status (ChildExited) or signal number
  std::string text;
};
using Event = std::variant<Delivery, Rejected, WriterLiveliness, LocalEvent>;

/// A thread-safe FIFO of events; many producers, one consumer.
class Inbox {
 public:
  /// Takes an event at once, in the pushing thread; returns false to have it queued instead. Never throws.
  using Handler = std::function<bool(Event&)>;
  /// Offers every pushed event to `handler` first (nullptr: none). Clearing it waits for calls in progress.
  void set_handler(Handler handler);
  void push(Event event);
  /// push() of an event the caller keeps: the handler takes it by reference, and only if it declines is it moved
  /// into the queue. A transport that fills the same event for every sample so allocates nothing per sample.
  void offer(Event& event);
  /// push() without offering it to the handler: always queued.
  void enqueue(Event event);
  /// While one exists on a thread, that thread's pushes skip every inbox's handler (they are queued). A component's
  /// step holds one: what it publishes to a reader of its own is not handled inside it, and no handler's lock is
  /// taken under the component's.
  class QueueOnly {
   public:
    QueueOnly();
    ~QueueOnly();
    QueueOnly(const QueueOnly&) = delete;
    QueueOnly& operator=(const QueueOnly&) = delete;
  };
  /// The oldest event, waiting until `deadline` at most; std::nullopt on timeout or after wake().
  std::optional<Event> pop_until(std::chrono::steady_clock::time_point deadline);
  /// Waits until an event is queued, wake() is called or `deadline` passes; takes nothing.
  void wait_until(std::chrono::steady_clock::time_point deadline);
  /// Ends a pop_until or wait_until that is waiting (or the next one) early, with std::nullopt.
  void wake();
  /// Nothing is queued.
  bool empty();
  /// The oldest event if there is one, else std::nullopt at once (no wait, no system call).
  std::optional<Event> try_pop();

 private:
  std::optional<Event> take_locked();
  std::mutex mutex_;
  std::condition_variable ready_;
  // A queue in a vector: events_[head_..] are pending. Emptied (capacity kept) whenever it drains, so a lockstep,
  // which drains every inbox at every step, allocates nothing here (a deque of events this size allocates a block
  // per event).
  std::vector<Event> events_;
  std::size_t head_ = 0;
  bool woken_ = false;
  std::atomic<bool> has_handler_{false};
  std::shared_mutex handler_mutex_;  // shared by pushes calling handler_, exclusive to change it
  Handler handler_;
};

/// Which topics an endpoint writes and reads.
struct EndpointSpec {
  std::string name;
  std::vector<Topic> writes;
  std::vector<Topic> reads;
};

class Endpoint {
 public:
  virtual ~Endpoint() = default;
  Endpoint() = default;
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;

  /// Sends to every matched reader of the message's topic. The topic must be in spec().writes. Throws
  /// std::invalid_argument for a non-finite sample (nothing is sent) and std::runtime_error if sending fails.
  virtual void publish(const Message& message) = 0;
  /// publish() of a message the caller gives away: the in-memory bus hands it to its last reader instead of
  /// copying it (others send it as publish() does).
  virtual void publish_owned(Message&& message) { publish(message); }
  /// Current matched-peer counts of every reader and writer.
  virtual std::vector<EndpointMatch> matches() const = 0;
  /// Waits (at most `timeout`) until every matched reader acknowledged what was sent on `topic`.
  virtual void flush(Topic topic, std::chrono::milliseconds timeout) = 0;
  /// Tells readers that this endpoint's writer on `topic` is alive (MANUAL_BY_TOPIC liveliness).
  virtual void assert_liveliness(Topic topic) = 0;
  /// How often a component asserts the liveliness of its writer on `topic`: a quarter of the lease its QoS declares
  /// (the XML profile is the one declaration of the lease), or zero where the transport has no lease (the in-memory
  /// bus: a writer that leaves is announced at once).
  virtual std::chrono::nanoseconds liveliness_period(Topic) const { return std::chrono::nanoseconds{0}; }
  /// Who this endpoint is on the wire: the DDS participant's GUID prefix (24 hex digits), or the port's name on
  /// the in-memory bus. Receivers see it as Delivery::participant.
  virtual std::string identity() const = 0;
  /// Creates the data readers and writers of an endpoint made with them deferred (a component's DDS endpoint has
  /// only dobcsim/run/status and dobcsim/run/command until the runner admits it: a participant that is never
  /// admitted never matches a data topic). Idempotent; a no-op for endpoints that have them all.
  virtual void open_data() {}
  /// Events are pushed by transport threads that hold no lock of the endpoint's (DDS): a component may handle them
  /// in those threads (Inbox::set_handler). False for the in-memory bus, which pushes from the publisher's thread
  /// under its own lock.
  virtual bool delivers_on_transport_threads() const { return false; }
  /// Replaces this endpoint's writer on `topic` by a new one with the same QoS profile: a new GUID, which every
  /// matched reader meets afresh, with no protocol state from the old one. What the old writer had not delivered
  /// is dropped with it, so this is only for a topic whose latest sample the caller sends again at once (a
  /// lockstep output: Component's stuck-writer renewal). A no-op where a writer cannot get stuck (the in-memory
  /// bus). The caller must ensure that no transport thread waits for a lock it holds (creating a DDS writer takes
  /// Fast DDS's locks, which such a thread holds: Component::renew_stuck_writers).
  virtual void renew_writer(Topic /*topic*/) {}

  const EndpointSpec& spec() const { return spec_; }
  Inbox& inbox() { return inbox_; }

 protected:
  explicit Endpoint(EndpointSpec spec) : spec_(std::move(spec)) {}
  EndpointSpec spec_;
  Inbox inbox_;
};

}  // namespace dobcsim::runtime
