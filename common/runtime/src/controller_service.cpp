#include "dobcsim/services/controller_service.h"

#include <stdexcept>

namespace dobcsim::services {
using namespace runtime;

namespace {
control::ControlLaw make_law(const config::ControllerSettings& c) {
  return control::ControlLaw(c.law == config::ControllerLaw::Dobc ? control::LawKind::Dobc : control::LawKind::StateFeedback, c.K);
}
}  // namespace

ControllerService::ControllerService(const config::Scenario& scenario, const std::string& name, Endpoint& endpoint,
                                     ComponentOptions options)
    : Component(name, Role::Controller, endpoint, options),
      time_(scenario.time),
      law_(make_law(scenario.controller(name))),
      observer_(scenario.controller(name).observer),
      strength_(scenario.controller(name).strength) {
  set_strength(strength_);
}

void ControllerService::handle(const Delivery& delivery) {
  if (const auto* out = std::get_if<PlantOutput>(&delivery.message)) {
    if (out->x.size() != law_.K().cols()) {
      throw std::invalid_argument("plant output " + std::to_string(out->stamp.step) + " has " +
                                  std::to_string(out->x.size()) + " states, expected " + std::to_string(law_.K().cols()));
    }
    if (!next_) next_ = out->stamp.step;
    if (out->stamp.step >= *next_) outputs_.emplace(out->stamp.step, *out);
  } else if (const auto* est = std::get_if<Estimate>(&delivery.message)) {
    if (est->observer != observer_ || !law_.needs_estimate()) return;
    if (est->d_hat.size() != law_.K().rows()) {
      throw std::invalid_argument("estimate from '" + est->observer + "' at step " + std::to_string(est->stamp.step) +
                                  " has " + std::to_string(est->d_hat.size()) + " entries, expected " +
                                  std::to_string(law_.K().rows()));
    }
    if (!next_ || est->stamp.step >= *next_) estimates_.emplace(est->stamp.step, *est);
  }
  drain();
}

void ControllerService::drain() {
  while (next_ && *next_ < time_.steps) {
    const auto out = outputs_.find(*next_);
    if (out == outputs_.end()) return;
    const auto est = estimates_.find(*next_);
    if (law_.needs_estimate() && est == estimates_.end()) return;
    last_.stamp = out->second.stamp;
    last_.controller = name();
    last_.strength = strength_;
    last_.u = law_.needs_estimate() ? law_.evaluate(out->second.x, est->second.d_hat)  // u = −d̂ + K x
                                    : law_.evaluate(out->second.x, Eigen::VectorXd());  // u = K x
    publish(last_);
    set_step(*next_);
    set_state(ComponentState::Running);
    outputs_.erase(outputs_.begin(), std::next(out));
    estimates_.erase(estimates_.begin(), estimates_.upper_bound(*next_));
    ++*next_;
  }
  if (next_ && *next_ >= time_.steps) set_state(ComponentState::Done);
}

void ControllerService::on_resend() { publish(last_); }

}  // namespace dobcsim::services
