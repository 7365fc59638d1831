#pragma once
// The messages components exchange, as the numerical core sees them (Eigen, no DDS). Each corresponds to
// one IDL type in idl/dobcsim.idl and one topic; the DDS adapter converts between the two in exactly one
// place per message (common/dds/src/convert.cpp). docs/protocol.md describes the protocol.
//
// Step convention: sample k is at t_k = k h, k = 0..N. The plant publishes PlantOutput k (x_k and the input
// u_{k−1} it held over [t_{k−1}, t_k)); observers answer with Estimate k; controllers with ControlCommand k;
// the plant then integrates [t_k, t_{k+1}] with u_k and the exosystem segment k, which came, ahead of time, in a
// Disturbance batch. Every component also reports what it did, a batch of steps at a time, as a RecordBatch.
#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace dobcsim::runtime {

/// The topic registry: one line per topic, X(id, core message type, IDL type in idl/dobcsim.idl, DDS topic name,
/// QoS profile in config/dds/dobcsim_qos.xml). Everything per topic is derived from it: the Topic enum, the Message
/// variant, topic_name(), topic_from_name(), qos_profile(), topic_of(), and in the DDS adapter the type support,
/// readers, writers and the conversion calls. A new topic is this line, its struct and check_finite() below, its IDL
/// struct, and its to_core()/to_dds() in common/sdk/src/dds/convert.cpp. Its QoS is the data_writer and data_reader
/// profiles named in the line; one that the XML file lacks is an error when the endpoint is made (never a fallback).
/// Who writes and reads it is the wiring (wiring.cpp).
#define DOBCSIM_TOPICS(X)                                                                          \
  X(PlantOutput, PlantOutput, PlantOutput, "dobcsim/plant/output", "dobcsim/data")                 \
  X(Disturbance, Disturbance, Disturbance, "dobcsim/disturbance", "dobcsim/data")                  \
  X(Estimate, Estimate, Estimate, "dobcsim/estimate", "dobcsim/data")                              \
  X(Control, ControlCommand, ControlCommand, "dobcsim/control", "dobcsim/control")                 \
  X(RunCommand, RunCommand, RunCommand, "dobcsim/run/command", "dobcsim/run/command")              \
  X(Status, Status, ComponentStatus, "dobcsim/run/status", "dobcsim/run/status")                   \
  X(Record, RecordBatch, RecordBatch, "dobcsim/record", "dobcsim/data")

#define DOBCSIM_TOPIC_ENUM_(id, core, idl, name, qos) id,
enum class Topic : std::uint8_t { DOBCSIM_TOPICS(DOBCSIM_TOPIC_ENUM_) };
#undef DOBCSIM_TOPIC_ENUM_
#define DOBCSIM_TOPIC_COUNT_(id, core, idl, name, qos) +1
inline constexpr std::size_t kTopicCount = 0 DOBCSIM_TOPICS(DOBCSIM_TOPIC_COUNT_);
#undef DOBCSIM_TOPIC_COUNT_

/// The DDS topic name, e.g. "dobcsim/plant/output".
std::string_view topic_name(Topic topic);
/// The QoS profile of the topic's writers and readers (the registry's last column).
std::string_view qos_profile(Topic topic);
/// The topic of a DDS topic name; std::nullopt for a name that is not in the registry.
std::optional<Topic> topic_from_name(std::string_view name);

enum class Role : std::uint8_t { Plant, Disturbance, Observer, Controller, Runner };
std::string_view role_name(Role role);
/// The member names of the roles a run has one of: the plant and the disturbance generator are always called so
/// (in run commands, statuses, the recording and the runner's supervision).
inline constexpr const char* kPlantName = "plant";
inline constexpr const char* kDisturbanceName = "disturbance";

struct StepStamp {
  std::uint64_t step = 0;  ///< k
  double t = 0.0;          ///< t_k [s]
};

/// dobcsim/plant/output — published by the plant at every sample.
struct PlantOutput {
  StepStamp stamp;
  Eigen::VectorXd x;          ///< x_k (the simulated truth; full-state observers and the recorder use it)
  Eigen::VectorXd y;          ///< y_k = C0 x_k + F02 f02(x_k, t_k) + D0 d_k
  Eigen::VectorXd u_applied;  ///< u_{k−1}, held over [t_{k−1}, t_k); empty at k = 0
  std::string u_source;       ///< the controller whose command that was ("" at k = 0)
};

/// dobcsim/disturbance — published by the disturbance generator in batches of consecutive samples, up to
/// `lookahead` samples ahead of the plant. Over [t_k, t_{k+1}) the disturbance is d(t_k + τ) = V e^{Wτ} w_k:
/// the plant integrates it continuously. The stamp is that of the batch's first sample k₀.
struct Disturbance {
  StepStamp stamp;
  Eigen::MatrixXd w;  ///< q × count: column j is w_{k₀+j}
  Eigen::MatrixXd d;  ///< m × count: column j is d_{k₀+j} = V w_{k₀+j}
  Eigen::MatrixXd W;
  Eigen::MatrixXd V;
  std::uint64_t count() const { return static_cast<std::uint64_t>(w.cols()); }
  bool covers(std::uint64_t k) const { return k >= stamp.step && k < stamp.step + count(); }
};

/// dobcsim/estimate — published by each observer at every sample.
struct Estimate {
  StepStamp stamp;
  std::string observer;
  Eigen::VectorXd d_hat;  ///< d̂_k
  Eigen::VectorXd w_hat;  ///< ŵ_k
  Eigen::VectorXd x_hat;  ///< the state the estimate goes with: x̂_k (full-order observer) or the measured x_k
};

/// dobcsim/control — published by each controller at every sample it computes.
struct ControlCommand {
  StepStamp stamp;
  std::string controller;
  std::int32_t strength = 0;
  Eigen::VectorXd u;  ///< u_k
};

/// Admit: sent before the start whenever the members change (their data endpoints open once they are admitted).
enum class RunCommandKind : std::uint8_t { RunUntil, Stop, Abort, Admit };

/// dobcsim/run/command — published by the runner. RunUntil(S): the plant may publish samples k < S.
struct RunCommand {
  std::uint64_t seq = 0;  ///< increases with every new command; repeats are the same command
  RunCommandKind kind = RunCommandKind::RunUntil;
  std::uint64_t until_step = 0;
  struct Member {
    std::string name;
    std::int32_t strength = 0;
    /// Started by the runner, which sees its exit and then drops it from this list: in lockstep the plant does not
    /// fail over on a lost liveliness lease alone (a starved process is not a dead one). Others (started by hand
    /// or elsewhere) fail over on the lease.
    bool supervised = false;
  };
  std::vector<Member> controllers;  ///< the controllers the plant may take commands from
  std::string reason;
  /// A member of the run and the participant identity it was admitted as (Endpoint::identity()).
  struct Binding {
    std::string name;
    Role role = Role::Plant;
    std::string identity;
  };
  std::vector<Binding> members;  ///< every admitted member; samples from other participants are dropped
  std::vector<Binding> refused;  ///< participants that claimed a member's name; each must leave (exit 2)
};


enum class ComponentState : std::uint8_t { Starting, Ready, Running, Paused, Done, Failed };
std::string_view state_name(ComponentState state);

struct EndpointMatch {
  Topic topic = Topic::Status;
  bool writer = false;
  std::int32_t matched = 0;  ///< peers currently matched
};

/// The plant's wall-clock figures of the loop (measurement only, never an input to a result).
struct LoopStats {
  std::uint64_t samples = 0;        ///< steps measured
  double latency_p50_ms = 0.0;      ///< from publishing x_k to receiving the owner's u_k (p50, p99: nearest rank,
  double latency_p99_ms = 0.0;      ///< within 0.78 %, from a fixed-size histogram, record/step_timing.h; max exact)
  double latency_max_ms = 0.0;
  std::uint64_t deadline_misses = 0;  ///< real-time mode: steps that went out with the previous command held
  std::uint64_t owner_switches = 0;
  double last_takeover_ms = 0.0;    ///< wall time from the old owner's last command to the new owner's first
};

/// Samples a component dropped on one topic (counted, never acted on).
struct TopicDrops {
  Topic topic = Topic::Status;
  std::uint64_t unbound = 0;    ///< from a participant that is not an admitted member writing this topic
  std::uint64_t malformed = 0;  ///< refused on receipt (shape, non-finite, enum) from a non-member
};

/// One link as its receiver measured it in real time (net::TimedLinkQueue; measurement only, never an input to a
/// result): the counts, and the delay from the sender's write to the use of the samples used (ms).
struct LinkReport {
  std::string link;  ///< the instance, "plant->dob"
  std::uint64_t sent = 0, delivered = 0, lost = 0, late = 0, unarrived = 0;
  double delay_mean_ms = 0.0, delay_p50_ms = 0.0, delay_p99_ms = 0.0, delay_max_ms = 0.0;
  double transport_mean_ms = 0.0;  ///< the real transport's part of the mean (DDS source timestamp to reception)
};

/// dobcsim/run/status — each component's state, published on change and as a heartbeat.
struct Status {
  std::string name;
  Role role = Role::Plant;
  ComponentState state = ComponentState::Starting;
  std::uint64_t step = 0;  ///< the last sample this component completed
  std::int32_t strength = 0;
  std::int32_t pid = 0;
  std::vector<EndpointMatch> matches;
  std::string message;  ///< why it failed, or what it waits for
  LoopStats stats;      ///< the plant's; zero for the others
  std::vector<TopicDrops> drops;  ///< what it dropped so far, per topic (only topics with drops)
  std::vector<LinkReport> links;  ///< real time: the modelled links it receives on, as measured so far
};

/// dobcsim/record — what a component did, for the recorder, `count` consecutive steps at a time (one message
/// per batch keeps the recorder off the loop's critical path). Row j is step first_step + j:
///   plant:      [x_k, y_k, u_{k−1}, d_k, w_k]   text: the controller u_{k−1} came from
///   observer:   [d̂_k, ŵ_k, x̂_k]
///   controller: [u_k]
struct RecordBatch {
  std::string component;
  Role role = Role::Plant;
  StepStamp stamp;         ///< of the first row
  Eigen::MatrixXd values;  ///< count × width
  std::vector<std::string> text;
  std::uint64_t count() const { return static_cast<std::uint64_t>(values.rows()); }
};

/// Every message, in the registry's order: a Message's index() is its Topic.
namespace detail {
template <class... T>
struct TypeList {};
template <class List>
struct VariantOfTail;
template <class First, class... Rest>
struct VariantOfTail<TypeList<First, Rest...>> {
  using type = std::variant<Rest...>;
};
}  // namespace detail
#define DOBCSIM_TOPIC_TYPE_(id, core, idl, name, qos) , core
using Message = detail::VariantOfTail<detail::TypeList<void DOBCSIM_TOPICS(DOBCSIM_TOPIC_TYPE_)>>::type;
#undef DOBCSIM_TOPIC_TYPE_
static_assert(std::variant_size_v<Message> == kTopicCount);

/// The topic of a message type, at compile time: topic_of_type<ControlCommand>() == Topic::Control.
template <class M>
constexpr Topic topic_of_type() {
  constexpr std::size_t index = []<std::size_t... I>(std::index_sequence<I...>) {
    std::size_t found = kTopicCount;
    ((std::is_same_v<M, std::variant_alternative_t<I, Message>> ? void(found = I) : void()), ...);
    return found;
  }(std::make_index_sequence<kTopicCount>{});
  static_assert(index < kTopicCount, "not a message type of the topic registry");
  return static_cast<Topic>(index);
}
/// The topic of a message: static_cast<Topic>(message.index()).
Topic topic_of(const Message& message);

/// Throw std::invalid_argument naming the field and entry ("x[2] = nan is not finite"); entries count column-major
/// from 1 (for a vector: its index).
void check_finite_field(const Eigen::Ref<const Eigen::MatrixXd>& m, const char* field);
void check_finite_time(const StepStamp& stamp);

/// Finiteness of the numbers a message carries, one overload per message type (a topic without one does not
/// compile): throws std::invalid_argument naming the first non-finite field.
inline void check_finite(const PlantOutput& m) {
  check_finite_time(m.stamp);
  check_finite_field(m.x, "x");
  check_finite_field(m.y, "y");
  check_finite_field(m.u_applied, "u_applied");
}
inline void check_finite(const Disturbance& m) {
  check_finite_time(m.stamp);
  check_finite_field(m.w, "w");
  check_finite_field(m.d, "d");
  check_finite_field(m.W, "W");
  check_finite_field(m.V, "V");
}
inline void check_finite(const Estimate& m) {
  check_finite_time(m.stamp);
  check_finite_field(m.d_hat, "d_hat");
  check_finite_field(m.w_hat, "w_hat");
  check_finite_field(m.x_hat, "x_hat");
}
inline void check_finite(const ControlCommand& m) {
  check_finite_time(m.stamp);
  check_finite_field(m.u, "u");
}
inline void check_finite(const RunCommand&) {}
inline void check_finite(const Status&) {}
inline void check_finite(const RecordBatch& m) {
  check_finite_time(m.stamp);
  check_finite_field(m.values, "values");
}

/// check_finite() of whatever message it holds. Used on every sample that arrives from a topic and on every sample
/// before it is published.
void require_finite(const Message& message);

}  // namespace dobcsim::runtime
