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

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace dobcsim::runtime {

enum class Topic : std::uint8_t { PlantOutput, Disturbance, Estimate, Control, RunCommand, Status, Record };
inline constexpr Topic kAllTopics[] = {Topic::PlantOutput, Topic::Disturbance, Topic::Estimate, Topic::Control,
                                       Topic::RunCommand,  Topic::Status,      Topic::Record};
/// The DDS topic name, e.g. "dobcsim/plant/output".
std::string_view topic_name(Topic topic);

enum class Role : std::uint8_t { Plant, Disturbance, Observer, Controller, Runner };
std::string_view role_name(Role role);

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

enum class RunCommandKind : std::uint8_t { RunUntil, Stop, Abort };

/// dobcsim/run/command — published by the runner. RunUntil(S): the plant may publish samples k < S.
struct RunCommand {
  std::uint64_t seq = 0;  ///< increases with every new command; repeats are the same command
  RunCommandKind kind = RunCommandKind::RunUntil;
  std::uint64_t until_step = 0;
  struct Member {
    std::string name;
    std::int32_t strength = 0;
  };
  std::vector<Member> controllers;  ///< the controllers the plant may take commands from
  std::string reason;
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
  double latency_p50_ms = 0.0;      ///< from publishing x_k to receiving the owner's u_k
  double latency_p99_ms = 0.0;
  double latency_max_ms = 0.0;
  std::uint64_t deadline_misses = 0;  ///< real-time mode: steps that went out with the previous command held
  std::uint64_t owner_switches = 0;
  double last_takeover_ms = 0.0;    ///< wall time from the old owner's last command to the new owner's first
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

using Message = std::variant<PlantOutput, Disturbance, Estimate, ControlCommand, RunCommand, Status, RecordBatch>;
Topic topic_of(const Message& message);

/// Throws std::invalid_argument naming the first non-finite field ("x[2] = nan"). Used on every sample that
/// arrives from a topic and on every sample before it is published.
void require_finite(const Message& message);

}  // namespace dobcsim::runtime
