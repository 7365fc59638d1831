#include "dobcsim/services/observer_service.h"

#include <stdexcept>

namespace dobcsim::services {
using namespace runtime;

ObserverService::ObserverService(const config::Scenario& scenario, const std::string& name, Endpoint& endpoint,
                                 ComponentOptions options)
    : Component(name, Role::Observer, endpoint, options),
      time_(scenario.time),
      observer_(scenario.plant.model, scenario.disturbance.W, scenario.disturbance.V, scenario.observer(name).L,
                scenario.time.step, scenario.observer(name).discretization),
      w_hat0_(scenario.observer(name).w_hat0) {}

void ObserverService::handle(const Delivery& delivery) {
  const auto* out = std::get_if<PlantOutput>(&delivery.message);
  if (out == nullptr) return;
  if (out->x.size() != observer_.L().cols()) {
    throw std::invalid_argument("plant output " + std::to_string(out->stamp.step) + " has " + std::to_string(out->x.size()) +
                                " states, expected " + std::to_string(observer_.L().cols()));
  }
  if (!next_) next_ = out->stamp.step;  // the first sample received starts the observer
  if (out->stamp.step < *next_) return;
  pending_.emplace(out->stamp.step, *out);
  for (auto it = pending_.find(*next_); it != pending_.end(); it = pending_.find(*next_)) {
    process(it->second);
    pending_.erase(it);
  }
}

void ObserverService::process(const PlantOutput& out) {
  if (!v_.size()) {
    v_ = observer_.initial_v(out.x, w_hat0_);  // ŵ_{k₀} = ŵ(0)
    set_state(ComponentState::Running);
  } else {
    // v_k from v_{k−1} with x_{k−1}, f01(x_{k−1}, t_{k−1}) and the u_{k−1} the plant held, all over [t_{k−1}, t_k)
    v_ = observer_.next_v(previous_.stamp.t, v_, previous_.x, out.u_applied);
  }
  last_.stamp = out.stamp;
  last_.observer = name();
  last_.w_hat = observer_.w_hat(v_, out.x);  // ŵ_k = v_k − L x_k
  last_.d_hat = observer_.d_hat(last_.w_hat);
  last_.x_hat = out.x;  // the Section 4 observer measures x: the estimate goes with x_k itself
  publish(last_);
  Eigen::VectorXd row(last_.d_hat.size() + last_.w_hat.size() + last_.x_hat.size());
  row << last_.d_hat, last_.w_hat, last_.x_hat;  // [d̂_k, ŵ_k, x̂_k]
  record(last_.stamp, row);
  set_step(out.stamp.step);
  previous_ = out;
  *next_ = out.stamp.step + 1;
  if (out.stamp.step >= time_.steps) set_state(ComponentState::Done);
}

void ObserverService::on_resend() { publish(last_); }

}  // namespace dobcsim::services
