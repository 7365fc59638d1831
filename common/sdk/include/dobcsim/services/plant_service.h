#pragma once
// Plant service: the plant (model (1), a user's model::PlantDynamics, or an FMU: sim::PlantSimulator) stepped sample
// by sample; the clock of the loop.
//
//   Inputs:  dobcsim/control      u_k from the controllers (all of them: ownership is decided here)
//            dobcsim/disturbance  batches of exosystem segments (W, V, w_k), ahead of time
//            dobcsim/run/command  RunUntil(S): publish samples k < S; the controllers it may obey
//   Output:  dobcsim/plant/output (x_k, y_k, u_{k−1}) for k = 0..N
//            dobcsim/record       [x_k, y_k, u_{k−1} applied, u_{k−1} commanded, d_k, w_k] and the owner of u_{k−1}
//
// Lockstep (deterministic): when segment k is there (and k < S), publish output k with
// y_k = C0 x_k + F02 f02 + D0 d_k; when the owner's command for k is there, integrate [t_k, t_{k+1}] with u_k held
// (sim::PlantStepper) and go to k + 1.
// Real time: sample k goes out at wall time T_k = T_0 + k h; the owner's command must arrive before T_{k+1}, or the
// step is a deadline miss and the previous input is held. The plant never waits longer than the step.
//
// Network (scenario `network:`, net/link.h): the owner's u_k goes through the link controller->plant
// and takes effect when it arrives, at t_k + τ_k, inside the interval if τ_k is not a whole number of steps (the
// integration stops there and switches); until the first command arrives the input is 0. A lost command leaves
// the input as it was. Output k then reports as u_{k−1} the input in effect at the end of [t_{k−1}, t_k).
// In real time (TimedLink) the owner's u_j is held from its reception r_j to r_j + τ_j on the monotonic clock, and
// interval k is integrated at T_{k+1} with u_j switched in at t_k + (r_j + τ_j − T_k). A deadline miss is still a
// command not received by T_{k+1} (the real network's part); the latency is to the reception.
// The link disturbance->plant makes the plant see the disturbance late, d(t − τ_k) on [t_k, t_{k+1}), or held at
// its last value over an interval whose segment was lost; y_k and the recording use the disturbance seen.
//
// Owner rule: of the controllers in the runner's latest list whose dobcsim/control writer is alive (MANUAL_BY_TOPIC
// liveliness), the one with the highest strength; ties go to the name that sorts first. When the owner changes,
// the jump u_new − u_applied is blended out linearly over run.bumpless_time (bumpless transfer), and the switch is
// logged with its wall-clock takeover time.
//
// Memory: what arrives ahead (commands, batches) is kept in runtime::Recycled pools and every per-step vector is a
// member assigned in place, so once the first steps have sized them a step allocates nothing on the heap (with
// model (1) or a plant that overrides PlantDynamics::output_into, and without a network link: the link's delay
// computes e^{−Wτ}). tests/runtime/allocation_test.cpp counts it.
#include "dobcsim/config/scenario.h"
#include "dobcsim/net/link.h"
#include "dobcsim/record/step_timing.h"
#include "dobcsim/runtime/component.h"
#include "dobcsim/runtime/recycled.h"
#include "dobcsim/services/timed_link.h"
#include "dobcsim/sim/plant_stepper.h"

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

namespace dobcsim::services {

class PlantService final : public runtime::Component {
 public:
  /// `plant`: the plant that runs (sdk::make_plant_simulator: model (1), a plant component, or an FMU).
  PlantService(const config::Scenario& scenario, std::unique_ptr<sim::PlantSimulator> plant, runtime::Endpoint& endpoint,
               runtime::ComponentOptions options);
  /// `dynamics` integrated by the scenario's integrator from the scenario's plant.x0.
  PlantService(const config::Scenario& scenario, std::shared_ptr<const model::PlantDynamics> dynamics,
               runtime::Endpoint& endpoint, runtime::ComponentOptions options);

  /// The controller the plant obeys now, if any.
  std::optional<std::string> owner() const;

 private:
  using Clock = std::chrono::steady_clock;
  void handle(const runtime::Delivery& delivery) override;
  void on_run_until(std::uint64_t until_step, const runtime::RunCommand& command) override;
  void on_writer_liveliness(const runtime::WriterLiveliness& change) override;
  void on_resend() override;
  std::string waiting_for() const override;
  runtime::LoopStats loop_stats() const override;
  std::vector<runtime::LinkReport> link_reports() const override;
  Clock::time_point wakeup_time() const override;
  void on_wakeup() override;

  void advance();
  /// Real time: reports the hold (state paused) if sample k may not be published yet (k ≥ the runner's RunUntil);
  /// true if held. (In lockstep, advance() stops at the hold by itself.)
  bool pause_if_held();
  bool publish_output();  // output k_, if its segment is there; false otherwise
  /// Integrates [t_k, t_{k+1}] with the command `cmd` from `who` (nullptr: hold the previous input) and moves on.
  void integrate(const runtime::ControlCommand* cmd, const std::string& who);
  const runtime::Disturbance* batch_for(std::uint64_t k) const;
  /// seen_ := the exosystem segment the plant is subject to over step k (the generator's, or as the network
  /// delivers it).
  void see_segment(const runtime::Disturbance& batch, std::uint64_t k);
  const std::string* owner_name() const;  // owner() without a copy
  /// Integrates [t_k, t_{k+1}] from the owner's (blended) u_k: held, or through the actuator link.
  void integrate_interval(const Eigen::VectorXd& u);
  const runtime::ControlCommand* owner_command() const;  // the owner's command for k_, if it is there
  Clock::time_point deadline(std::uint64_t k) const { return t0_ + std::chrono::duration_cast<Clock::duration>(step_ * static_cast<double>(k)); }

  config::TimeSettings time_;
  std::unique_ptr<sim::PlantSimulator> plant_;
  bool realtime_;
  std::uint64_t blend_steps_;
  double divergence_limit_;
  std::uint64_t k_ = 0;
  Eigen::VectorXd x_;
  bool published_ = false;   // output k_ has been published
  std::uint64_t until_ = 0;  // may publish samples k < until_
  bool started_ = false;
  runtime::Message last_message_{runtime::PlantOutput{}};  // the latest published sample, re-sent as is
  runtime::PlantOutput& last_output_ = std::get<runtime::PlantOutput>(last_message_);
  Eigen::VectorXd d_k_, row_, u_;  // per-step scratch: d_k, the record row, u_k as applied
  Eigen::VectorXd u_prev_, u_cmd_prev_;  // u_{k−1} applied and as commanded, and its owner, for output k
  std::string u_prev_source_;
  runtime::Recycled<runtime::Disturbance> batches_;  // up to lookahead / batch of them (500 by default): scanned per batch, not per step
  std::uint64_t release_at_ = 0;  // the earliest end (first sample + count) of a batch in batches_: none ends before
  mutable const runtime::Disturbance* hint_ = nullptr;  // batch_for's last answer; null after batches_ changes
  mutable std::uint64_t hint_next_ = 0;                 // the earliest first sample of a batch after hint_'s
  sim::ExosystemSegment seen_;                              // the segment of step k_, once output k_ is published
  bool seen_shifted_ = false;                               // seen_ is not the generator's (delayed or held)
  // Network (lockstep): the actuator link and the commands in flight on it; the disturbance link.
  std::optional<net::LinkQueue> actuator_;
  std::optional<TimedLink> timed_actuator_;  // … in real time
  std::map<std::uint64_t, Eigen::VectorXd> in_flight_;
  Eigen::VectorXd u_in_effect_;
  std::optional<net::LinkModel> disturbance_link_;
  runtime::Recycled<runtime::ControlCommand> commands_;  // for steps ≥ k_, one per (step, controller)
  std::vector<runtime::RunCommand::Member> members_;
  std::set<std::string> lost_;                      // controllers whose writer lost liveliness
  std::map<std::string, std::string> writer_owner_;  // DDS writer id → controller name
  // Bumpless transfer
  std::string applied_owner_;
  Eigen::VectorXd blend_offset_;
  std::uint64_t blend_left_ = 0;
  // Wall-clock measurement and real-time pacing (never inputs to a result)
  std::chrono::duration<double> step_;
  Clock::time_point t0_;
  Clock::time_point published_at_;
  Clock::time_point last_command_at_;
  bool missed_ = false;                   // the last step went out with the input held
  Clock::time_point missed_published_at_;  // when its sample was published
  // Each step's latency from publishing x_k to the owner's u_k [s], in a fixed-size histogram (record/step_timing.h:
  // quantiles within 0.78 %, count and max exact): its memory does not grow with the run.
  record::StepTiming latencies_;
  runtime::LoopStats stats_;
};

}  // namespace dobcsim::services
