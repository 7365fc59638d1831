#pragma once
// Controller service: runs a control law of the SDK (sdk::ControlLaw: a built-in one or a user's) at every sample.
//
//   Input:   DOBC:           dobcsim/estimate      d̂_k with the state it goes with (x_k measured, or x̂_k), from
//                                                  the observer the scenario names
//            state feedback: dobcsim/plant/output  x_k
//            (a user component: the estimate if it names an observer, else the plant output)
//   Output:  dobcsim/control  u_k = law.update(k, t_k, x_k, d̂_k), e.g. −d̂_k + K x_k (DOBC) or K x_k (robust), with
//                             this controller's name and strength, for k = k₀..N−1
//
// It starts at the first sample it receives (k₀), so it can join a running loop, answers in step order and
// never skips a step.
//
// Standby observers (`observer: [dob, dob2]`): it takes step k's estimate from the first listed observer that has
// not ended, and waits for that one's (not a faster standby's). An observer has ended when the runner's command no
// longer lists it as a member after it was one (the runner confirms the death of a process it supervises); the
// controller then takes the next observer's estimate of the same step, so no step is lost.
//
// Life cycle of its law (sdk::ControlLaw's hooks, controller.h): on_configure in configure(); before update(k),
// on_activate or on_standby when the step's owner, as the runner's list says (controller_ownership.h), is another
// than at the step the law computed before (or at its first); on_shutdown in shutdown().
//
// Network (scenario `network:` links plant->controller or observer->controller, net/link.h): at t_k the law gets the
// newest sample that has arrived, as if current, and again the same one when nothing new has arrived (hold); before
// the first arrives the command is 0. In real time (TimedLink) the same rule runs on the monotonic clock: its
// instant is the real arrival of its input's sample k, and sample j is held until r_j + τ_j.
#include "dobcsim/config/scenario.h"
#include "dobcsim/net/link.h"
#include "dobcsim/sdk/controller.h"
#include "dobcsim/runtime/component.h"
#include "dobcsim/runtime/recycled.h"
#include "dobcsim/services/controller_ownership.h"
#include "dobcsim/services/timed_link.h"

#include <algorithm>
#include <map>
#include <set>
#include <memory>
#include <optional>

namespace dobcsim::services {

class ControllerService final : public runtime::Component {
 public:
  ControllerService(const config::Scenario& scenario, const std::string& name, std::unique_ptr<sdk::ControlLaw> law,
                    runtime::Endpoint& endpoint, runtime::ComponentOptions options);

 private:
  using Sample = std::pair<Eigen::VectorXd, Eigen::VectorXd>;  // (x or x̂, d̂)
  void configure() override;
  void shutdown(runtime::EndReason why, const std::string& message) override;
  void on_command_arrived(const runtime::RunCommand& command) override;
  void handle(const runtime::Delivery& delivery) override;
  void on_run_until(std::uint64_t, const runtime::RunCommand& command) override;
  /// The law's on_activate or on_standby if the owner of step in.k is another than at its last update (or it has
  /// had none): just before update(in).
  void hand_over(const sdk::ControlInput& in);
  /// Answers every step whose sample is there, in order.
  void drain();
  void on_resend() override;
  // Its commands for steps first_step_ … until_step − 1 are out (at most to the end of its lifetime; the last
  // command is for step time.steps − 1).
  bool caught_up(std::uint64_t until_step) const override {
    const auto last = std::min({until_step, end_step_, time_.steps});
    return next_ ? *next_ >= last : first_step_ >= last;
  }
  /// u_k from x and d̂ (d̂ ignored by state feedback).
  void answer(const runtime::StepStamp& stamp, const Eigen::VectorXd& x, const Eigen::VectorXd& d_hat);
  /// Step k's sample, in order: through the link (if any) to answer().
  void receive(const runtime::StepStamp& stamp, const Eigen::VectorXd& x, const Eigen::VectorXd& d_hat, double transport);
  std::vector<runtime::LinkReport> link_reports() const override;

  config::TimeSettings time_;
  std::unique_ptr<sdk::ControlLaw> law_;
  bool needs_estimate_;
  std::vector<std::string> observers_;  // in use first, then its standbys
  std::set<std::string> admitted_;      // observers the runner has listed as members
  std::set<std::string> ended_;         // … and no longer lists
  std::int32_t strength_;
  Eigen::Index n_, m_;  // states, inputs
  std::uint64_t first_step_;  // its first sample: 0, or its timeline start (Scenario::active_steps)
  std::uint64_t end_step_;    // one past its last sample: its timeline stop, or N + 1
  std::optional<std::uint64_t> next_;
  std::uint64_t start_step_ = 0;       // k₀: the first step it answers (set with next_)
  OwnershipSchedule ownership_;
  std::optional<bool> owned_;          // whether it owned the step of the law's last update(); none before the first
  /// A step's stamp and the sample of each source (the plant, or each of observers_, by index), kept in a pool
  /// whose entries keep their vectors: once sized, a step allocates nothing here.
  struct Source {
    bool has = false;
    Eigen::VectorXd x, d_hat;
    double transport = 0.0;  // [s] measured (Delivery::transport)
  };
  struct Pending {
    runtime::StepStamp stamp;
    std::vector<Source> sources;
  };
  runtime::Recycled<Pending> pending_;
  /// Step `stamp`'s entry, made (every source empty) if it is not there.
  Pending& slot(const runtime::StepStamp& stamp);
  std::optional<net::LinkQueue> link_;     // the link of its input, when modelled (lockstep)
  std::optional<TimedLink> timed_link_;    // … in real time
  std::map<std::uint64_t, Sample> in_flight_;
  std::optional<Sample> held_;             // the newest sample that arrived
  runtime::Message last_message_{runtime::ControlCommand{}};  // the latest command, re-sent as is
  runtime::ControlCommand& last_ = std::get<runtime::ControlCommand>(last_message_);
};

}  // namespace dobcsim::services
