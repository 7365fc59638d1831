#pragma once
// Plant service: model (1) integrated sample by sample; the clock of the lockstep loop.
//
//   Inputs:  dobcsim/control      u_k from the owning controller
//            dobcsim/disturbance  batches of exosystem segments (W, V, w_k), ahead of time
//            dobcsim/run/command  RunUntil(S): publish samples k < S; the controllers it may obey
//   Output:  dobcsim/plant/output (x_k, y_k, u_{k−1}) for k = 0..N
//            dobcsim/record       [x_k, y_k, u_{k−1}, d_k, w_k] and the controller of u_{k−1}
//
// Step k: when segment k is there (and k < S), publish output k with y_k = C0 x_k + F02 f02 + D0 d_k; when the
// owner's command for k is there, integrate [t_k, t_{k+1}] with u_k held (sim::PlantStepper) and go to k + 1.
// Owner rule: of the controllers the runner listed that are still alive, the one with the highest ownership
// strength (ties: the name that sorts first). Commands from others are kept for the record but not applied.
// A controller is dropped while its writer has lost liveliness; the plant then waits for the next owner.
#include "dobcsim/config/scenario.h"
#include "dobcsim/runtime/component.h"
#include "dobcsim/sim/plant_stepper.h"

#include <map>
#include <optional>
#include <set>
#include <string>

namespace dobcsim::services {

class PlantService final : public runtime::Component {
 public:
  PlantService(const config::Scenario& scenario, runtime::Endpoint& endpoint, runtime::ComponentOptions options);

  /// The controller the plant obeys now, if any.
  std::optional<std::string> owner() const;

 private:
  void handle(const runtime::Delivery& delivery) override;
  void on_run_until(std::uint64_t until_step, const runtime::RunCommand& command) override;
  void on_writer_liveliness(const runtime::WriterLiveliness& change) override;
  void on_resend() override;
  std::string waiting_for() const override;
  void advance();
  void record_output(const Eigen::VectorXd& d, const Eigen::VectorXd& w);

  config::TimeSettings time_;
  sim::PlantStepper stepper_;
  std::uint64_t k_ = 0;
  Eigen::VectorXd x_;
  bool published_ = false;       // output k_ has been published
  std::uint64_t until_ = 0;      // may publish samples k < until_
  runtime::PlantOutput last_output_;  // the latest published sample, re-sent as is
  Eigen::VectorXd u_prev_;            // u_{k−1} and its controller, for output k
  std::string u_prev_source_;
  std::map<std::uint64_t, runtime::Disturbance> batches_;  // by first sample
  /// The batch holding segment k, or nullptr.
  const runtime::Disturbance* batch_for(std::uint64_t k) const;
  std::map<std::uint64_t, std::map<std::string, runtime::ControlCommand>> commands_;
  std::vector<runtime::RunCommand::Member> members_;
  std::set<std::string> lost_;                      // controllers whose writer lost liveliness
  std::map<std::string, std::string> writer_owner_;  // DDS writer id → controller name
};

}  // namespace dobcsim::services
