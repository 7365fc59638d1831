#pragma once
// Disturbance generator service: the exosystem (2), ẇ = W w, d = V w, propagated exactly.
//
//   Inputs:  dobcsim/plant/output (only to know how far the plant has got: flow control, not data)
//            dobcsim/run/command  (starts publishing at the first RunUntil)
//   Output:  dobcsim/disturbance  segment k = (t_k, w_k = e^{W t_k} w(0), d_k = V w_k, W, V), k = 0..N
//
// It has no inputs that change its output, so it runs up to `lookahead` samples ahead of the plant and is
// off the loop's critical path. w_k is computed from w(0) directly at every k, so no rounding accumulates.
#include "dobcsim/config/scenario.h"
#include "dobcsim/model/exosystem.h"
#include "dobcsim/runtime/component.h"

#include <cstdint>

namespace dobcsim::services {

class DisturbanceService final : public runtime::Component {
 public:
  DisturbanceService(const config::Scenario& scenario, runtime::Endpoint& endpoint, runtime::ComponentOptions options);

  /// Segment k (pure: a function of k and the scenario only).
  runtime::Disturbance segment(std::uint64_t k) const;

 private:
  void handle(const runtime::Delivery& delivery) override;
  void on_run_until(std::uint64_t until_step, const runtime::RunCommand& command) override;
  void on_resend() override;
  void publish_ahead();

  config::TimeSettings time_;
  model::Exosystem exo_;
  Eigen::VectorXd w0_;
  std::uint64_t lookahead_;
  bool started_ = false;
  std::uint64_t next_ = 0;        // next segment to publish
  std::uint64_t plant_step_ = 0;  // 1 + the latest plant sample seen (0: none yet)
};

}  // namespace dobcsim::services
