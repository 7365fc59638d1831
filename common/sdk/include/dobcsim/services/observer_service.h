#pragma once
// Observer service: runs an sdk::Observer (the built-in ones of sdk::builtin_observers(), or a user's) in the loop.
//
//   Input:   dobcsim/plant/output  x_k, y_k and u_{k−1}, the input the plant held, so a held or switched command is
//                                  accounted for
//   Output:  dobcsim/estimate      d̂_k, ŵ_k and the state that goes with them: the measured x_k, or x̂_k
//            dobcsim/record        [d̂_k, ŵ_k, x̂_k] (ŵ_k left out by an observer with no model of w)
//
// The first sample it receives (k₀, usually 0) starts it from ŵ(0) (and x̂(0)); an observer started mid-run
// converges at the rate of its error dynamics. Samples are processed strictly in order.
//
// Life cycle of its observer (sdk::Observer's hooks, observer.h): on_configure in configure(), on_activate at the
// first sample it receives (k₀) before anything is computed for it, on_shutdown in shutdown().
//
// Network (scenario `network:` link plant->observer, net/link.h): at t_k the observer uses the newest sample that
// has arrived as if it were sample k. When none has arrived since t_{k−1} it holds that one (on_missing: hold) or
// runs its model one step open loop (predict: Observer::predict, e.g. ŵ_k = e^{Wh} ŵ_{k−1}; an observer that cannot
// predict holds). Before the first sample arrives it reports Observer::initial(). In real time (TimedLink) the same
// rule runs on the monotonic clock: its instant is the real arrival of sample k, and sample j is held until r_j + τ_j.
#include "dobcsim/config/scenario.h"
#include "dobcsim/net/link.h"
#include "dobcsim/runtime/component.h"
#include "dobcsim/services/timed_link.h"
#include "dobcsim/sdk/observer.h"

#include "dobcsim/runtime/recycled.h"

#include <algorithm>
#include <map>
#include <memory>
#include <optional>

namespace dobcsim::services {

class ObserverService final : public runtime::Component {
 public:
  ObserverService(const config::Scenario& scenario, const std::string& name, std::unique_ptr<sdk::Observer> observer,
                  runtime::Endpoint& endpoint, runtime::ComponentOptions options);

 private:
  void configure() override;
  void shutdown(runtime::EndReason why, const std::string& message) override;
  void handle(const runtime::Delivery& delivery) override;
  void on_run_until(std::uint64_t, const runtime::RunCommand&) override {}
  void on_resend() override;
  // Its estimates for steps first_step_ … until_step − 1 are out (at most to the end of its lifetime).
  bool caught_up(std::uint64_t until_step) const override {
    const auto last = std::min(until_step, end_step_);
    return next_ ? *next_ >= last : first_step_ >= last;
  }
  std::vector<runtime::LinkReport> link_reports() const override;
  /// Sample k, in order: through the link (if any) to update() or predict(), then publish and record. `transport`:
  /// the delivery's measured transport [s] (a real-time link's report).
  void receive(const runtime::PlantOutput& out, double transport);
  /// The estimate at `seen`'s stamp from the sample `seen` (sample k itself, or the newest that arrived).
  void update(const runtime::PlantOutput& seen);
  void predict(const runtime::StepStamp& stamp);
  /// last_ = the observer's estimate at `stamp`, its sizes and values checked.
  void take(const runtime::StepStamp& stamp, const sdk::EstimateValue& value);
  void finish_step(const runtime::StepStamp& stamp);
  const runtime::PlantOutput* next_pending() const;  // the kept sample that is next, if any
  runtime::PlantOutput held(const runtime::StepStamp& stamp) const;  // the last sample again, at `stamp`

  config::TimeSettings time_;
  std::unique_ptr<sdk::Observer> observer_;
  Eigen::Index n_, m_, p_, q_;
  std::uint64_t first_step_;           // its first sample: 0, or its timeline start (Scenario::active_steps)
  std::uint64_t end_step_;             // one past its last sample: its timeline stop, or N + 1
  std::optional<std::uint64_t> next_;  // next sample to process
  bool running_ = false;               // it has answered its first sample (k₀): on_activate was called
  bool started_ = false;               // the observer has had its first sample
  runtime::PlantOutput previous_;      // the last sample given to the observer
  runtime::Message last_message_{runtime::Estimate{}};  // the latest estimate, re-sent as is
  runtime::Estimate& last_ = std::get<runtime::Estimate>(last_message_);
  sdk::EstimateValue value_;  // the observer's output, filled in place (update_into)
  Eigen::VectorXd row_;       // the record row (scratch)
  // Samples that came ahead of the next one (out of order), kept until their turn. Sample k itself, the usual
  // case, is handled straight from the delivery: no copy, and with update_into no allocation per step.
  runtime::Recycled<runtime::PlantOutput> pending_;
  std::optional<net::LinkQueue> link_;                       // plant->observer, when modelled (lockstep)
  std::optional<TimedLink> timed_link_;                      // … in real time
  net::OnMissing on_missing_ = net::OnMissing::Hold;
  std::map<std::uint64_t, runtime::PlantOutput> in_flight_;  // samples on the link, by step
};

}  // namespace dobcsim::services
