#pragma once
// Observer service: the Section 4 disturbance observer (13), sampled exactly (estimation::DisturbanceObserver).
//
//   Input:   dobcsim/plant/output  x_k and u_{k−1} (the input the plant actually held, so a held or switched
//                                  command is accounted for)
//   Output:  dobcsim/estimate      d̂_k = V ŵ_k, ŵ_k = v_k − L x_k, with x_k (as x_hat) for the controller,
//                                  for every sample it receives
//
// The first sample it receives (k₀, usually 0) sets v_{k₀} = ŵ(0) + L x_{k₀}; an observer started mid-run
// therefore begins with ŵ = ŵ(0) and converges at the rate of (14). Samples are processed strictly in order.
#include "dobcsim/config/scenario.h"
#include "dobcsim/estimation/disturbance_observer.h"
#include "dobcsim/runtime/component.h"

#include <map>
#include <optional>

namespace dobcsim::services {

class ObserverService final : public runtime::Component {
 public:
  ObserverService(const config::Scenario& scenario, const std::string& name, runtime::Endpoint& endpoint,
                  runtime::ComponentOptions options);

 private:
  void handle(const runtime::Delivery& delivery) override;
  void on_run_until(std::uint64_t, const runtime::RunCommand&) override {}
  void on_resend() override;
  void process(const runtime::PlantOutput& out);

  config::TimeSettings time_;
  estimation::DisturbanceObserver observer_;
  Eigen::VectorXd w_hat0_;
  std::optional<std::uint64_t> next_;  // next sample to process
  Eigen::VectorXd v_;
  runtime::PlantOutput previous_;
  runtime::Estimate last_;
  std::map<std::uint64_t, runtime::PlantOutput> pending_;
};

}  // namespace dobcsim::services
