#pragma once
// Disturbance generator service: the exosystem (2), ẇ = W w, d = V w, propagated exactly — piecewise, when the
// scenario's timeline changes W and V at a step (the timeline is known in advance, so nothing waits for it).
//
//   Inputs:  dobcsim/run/status   the plant's heartbeat: how far it has got (flow control only, not data)
//            dobcsim/run/command  publishing starts at the first RunUntil
//   Output:  dobcsim/disturbance  batches of `batch` consecutive samples k: w_k = e^{W_i (t_k − t_i)} w_i and
//                                 d_k = V_i w_k, with W_i and V_i, for k = 0..N, at most `lookahead` ahead of the plant
//
// Its output depends on no input, so it runs ahead of the plant and stays off the loop's critical path. w_k is
// computed from the piece's start state directly at every k, so no rounding accumulates.
#include "dobcsim/config/scenario.h"
#include "dobcsim/model/exosystem.h"
#include "dobcsim/runtime/component.h"

#include <cstdint>
#include <vector>

namespace dobcsim::services {

class DisturbanceService final : public runtime::Component {
 public:
  DisturbanceService(const config::Scenario& scenario, runtime::Endpoint& endpoint, runtime::ComponentOptions options);

  /// The samples [first, first + count) (pure: a function of the arguments and the scenario only). A batch never
  /// spans a change of model: it ends where the next piece starts.
  runtime::Disturbance batch(std::uint64_t first, std::uint64_t count) const;

 private:
  struct Piece {
    std::uint64_t from = 0;  // first sample of this piece
    model::Exosystem exo;
    Eigen::VectorXd w;  // w(t_from)
  };
  void handle(const runtime::Delivery& delivery) override;
  void on_run_until(std::uint64_t until_step, const runtime::RunCommand& command) override;
  void on_resend() override;
  void publish_ahead();
  const Piece& piece_of(std::uint64_t k) const;
  std::uint64_t batch_end(std::uint64_t first) const;  // one past the last sample of the batch starting at `first`
  std::uint64_t batch_start(std::uint64_t k) const;

  config::TimeSettings time_;
  std::vector<Piece> pieces_;
  std::uint64_t lookahead_;
  std::uint64_t batch_;
  bool started_ = false;
  std::uint64_t next_ = 0;        // first sample not yet published
  std::uint64_t plant_step_ = 0;  // the plant has completed samples < plant_step_ (from its status)
};

}  // namespace dobcsim::services
