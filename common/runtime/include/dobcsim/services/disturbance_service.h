#pragma once
// Disturbance generator service: the exosystem (2), ẇ = W w, d = V w, propagated exactly.
//
//   Inputs:  dobcsim/run/status   the plant's heartbeat: how far it has got (flow control only, not data)
//            dobcsim/run/command  publishing starts at the first RunUntil
//   Output:  dobcsim/disturbance  batches of `batch` consecutive samples k: (w_k = e^{W t_k} w(0), d_k = V w_k)
//                                 with W and V, for k = 0..N, at most `lookahead` samples ahead of the plant
//
// Its output depends on no input, so it runs ahead of the plant and stays off the loop's critical path; a batch
// costs one message for `batch` steps. w_k is computed from w(0) directly at every k, so no rounding accumulates.
#include "dobcsim/config/scenario.h"
#include "dobcsim/model/exosystem.h"
#include "dobcsim/runtime/component.h"

#include <cstdint>

namespace dobcsim::services {

class DisturbanceService final : public runtime::Component {
 public:
  DisturbanceService(const config::Scenario& scenario, runtime::Endpoint& endpoint, runtime::ComponentOptions options);

  /// The batch of samples [first, first + count) (pure: a function of the arguments and the scenario only).
  runtime::Disturbance batch(std::uint64_t first, std::uint64_t count) const;

 private:
  void handle(const runtime::Delivery& delivery) override;
  void on_run_until(std::uint64_t until_step, const runtime::RunCommand& command) override;
  void on_resend() override;
  void publish_ahead();
  std::uint64_t batch_start(std::uint64_t k) const { return k - k % batch_; }

  config::TimeSettings time_;
  model::Exosystem exo_;
  Eigen::VectorXd w0_;
  std::uint64_t lookahead_;
  std::uint64_t batch_;
  bool started_ = false;
  std::uint64_t next_ = 0;        // first sample not yet published
  std::uint64_t plant_step_ = 0;  // the plant has completed samples < plant_step_ (from its status)
};

}  // namespace dobcsim::services
