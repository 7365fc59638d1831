#pragma once
// Disturbance generator service: publishes the segments of a disturbance source (sdk/disturbance.h) ahead of the
// plant: by default the exosystem (2), ẇ = W w, d = V w, propagated exactly, piecewise where the timeline changes
// W and V (the timeline is known in advance, so nothing waits for it).
//
//   Inputs:  dobcsim/run/status   the plant's heartbeat: how far it has got (flow control only, not data)
//            dobcsim/run/command  publishing starts at the first RunUntil
//   Output:  dobcsim/disturbance  batches of at most `batch` consecutive samples k with one W_k, V_k:
//                                 w_k and d_k = V_k w_k, for k = 0..N, at most `lookahead` ahead of the plant
//
// Its output depends on no input, so it runs ahead of the plant and stays off the loop's critical path. The source
// is asked for each sample once, in order; the batches the plant may still need are kept for re-sending.
#include "dobcsim/config/scenario.h"
#include "dobcsim/runtime/component.h"
#include "dobcsim/sdk/disturbance.h"

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

namespace dobcsim::services {

class DisturbanceService final : public runtime::Component {
 public:
  DisturbanceService(const config::Scenario& scenario, std::unique_ptr<sdk::DisturbanceSource> source,
                     runtime::Endpoint& endpoint, runtime::ComponentOptions options);

  /// The next batch from the source: samples from next() on, while W_k and V_k stay the same, at most `batch`.
  /// Checks each segment's sizes and values (std::invalid_argument naming the sample).
  runtime::Disturbance next_batch();
  std::uint64_t next() const { return next_; }

 private:
  void handle(const runtime::Delivery& delivery) override;
  void on_run_until(std::uint64_t until_step, const runtime::RunCommand& command) override;
  void on_resend() override;
  /// Publishes up to kBatchesPerTurn batches of what may go ahead; more_ says if there is more, for the next turn
  /// of the loop (wakeup_time: now), so that a long lookahead never keeps the heartbeat and the other timers waiting
  /// (25,000 samples under load took over the runner's heartbeat timeout in one go).
  void publish_ahead();
  std::chrono::steady_clock::time_point wakeup_time() const override {
    return more_ ? std::chrono::steady_clock::time_point::min() : std::chrono::steady_clock::time_point::max();
  }
  void on_wakeup() override { publish_ahead(); }
  static constexpr int kBatchesPerTurn = 16;
  sdk::DisturbanceSegment checked_segment(std::uint64_t k);

  config::TimeSettings time_;
  std::unique_ptr<sdk::DisturbanceSource> source_;
  Eigen::Index m_, q_;
  std::uint64_t lookahead_;
  std::uint64_t batch_;
  bool started_ = false;
  std::uint64_t next_ = 0;                                // first sample not yet taken from the source
  std::optional<sdk::DisturbanceSegment> ahead_;          // sample next_'s segment, taken but not yet batched
  std::map<std::uint64_t, runtime::Disturbance> sent_;    // first sample → batch, while the plant may need it
  std::uint64_t plant_step_ = 0;  // the plant has completed samples < plant_step_ (from its status)
  bool more_ = false;             // publish_ahead stopped at kBatchesPerTurn with more allowed
};

}  // namespace dobcsim::services
