#pragma once
// Observer service, one of two kinds (scenario `observers.<name>.kind`):
//   disturbance — the Section 4 disturbance observer (13), full state measured (estimation::DisturbanceObserver)
//   full_order  — the Section 3 observer (4) of x and w from y only (estimation::FullOrderObserver)
// both sampled exactly.
//
//   Input:   dobcsim/plant/output  x_k (disturbance) or y_k (full order), and u_{k−1}, the input the plant held,
//                                  so a held or switched command is accounted for
//   Output:  dobcsim/estimate      d̂_k, ŵ_k and the state that goes with them: the measured x_k, or x̂_k
//            dobcsim/record        [d̂_k, ŵ_k, x̂_k]
//
// The first sample it receives (k₀, usually 0) starts it from ŵ(0) (and x̂(0)); an observer started mid-run
// converges at the rate of its error dynamics. Samples are processed strictly in order.
//
// Network (scenario `network:` link plant->observer, net/link.h): at t_k the observer uses the newest sample that
// has arrived as if it were sample k. When none has arrived since t_{k−1} it holds that one (on_missing: hold) or
// runs its model one step open loop (predict: ŵ_k = e^{Wh} ŵ_{k−1}, or ẑ_k with zero innovation). Before the first
// sample arrives it reports its initial estimate ŵ(0) (with x̂ = x̂(0), or 0 for the disturbance observer).
#include "dobcsim/config/scenario.h"
#include "dobcsim/net/link.h"
#include "dobcsim/estimation/disturbance_observer.h"
#include "dobcsim/estimation/full_order_observer.h"
#include "dobcsim/runtime/component.h"

#include <map>
#include <optional>
#include <variant>

namespace dobcsim::services {

class ObserverService final : public runtime::Component {
 public:
  ObserverService(const config::Scenario& scenario, const std::string& name, runtime::Endpoint& endpoint,
                  runtime::ComponentOptions options);

 private:
  void handle(const runtime::Delivery& delivery) override;
  void on_run_until(std::uint64_t, const runtime::RunCommand&) override {}
  void on_resend() override;
  /// Sample k, in order: through the link (if any) to update() or predict(), then publish and record.
  void receive(const runtime::PlantOutput& out);
  /// The estimate at `seen`'s stamp from the sample `seen` (sample k itself, or the newest that arrived).
  void update(const runtime::PlantOutput& seen);
  void predict(const runtime::StepStamp& stamp);
  void initial(const runtime::StepStamp& stamp);
  void finish_step(const runtime::StepStamp& stamp);

  config::TimeSettings time_;
  config::ObserverSettings settings_;
  std::variant<estimation::DisturbanceObserver, estimation::FullOrderObserver> observer_;
  std::optional<std::uint64_t> next_;  // next sample to process
  bool running_ = false;
  Eigen::VectorXd state_;              // v (disturbance observer) or ẑ (full order)
  runtime::PlantOutput previous_;
  runtime::Estimate last_;
  std::map<std::uint64_t, runtime::PlantOutput> pending_;
  std::optional<net::LinkQueue> link_;                       // plant->observer, when modelled
  net::OnMissing on_missing_ = net::OnMissing::Hold;
  std::map<std::uint64_t, runtime::PlantOutput> in_flight_;  // samples on the link, by step
};

}  // namespace dobcsim::services
