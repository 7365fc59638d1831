#include "dobcsim/services/observer_service.h"

#include <stdexcept>

namespace dobcsim::services {
using namespace runtime;

namespace {
std::variant<estimation::DisturbanceObserver, estimation::FullOrderObserver> make(const config::Scenario& s,
                                                                                   const config::ObserverSettings& o) {
  if (o.kind == config::ObserverKind::FullOrder) {
    return estimation::FullOrderObserver(s.plant.model, s.disturbance.W, s.disturbance.V, o.L, s.time.step);
  }
  return estimation::DisturbanceObserver(s.plant.model, s.disturbance.W, s.disturbance.V, o.L, s.time.step, o.discretization);
}
}  // namespace

ObserverService::ObserverService(const config::Scenario& scenario, const std::string& name, Endpoint& endpoint,
                                 ComponentOptions options)
    : Component(name, Role::Observer, endpoint, options),
      time_(scenario.time),
      settings_(scenario.observer(name)),
      observer_(make(scenario, settings_)) {}

void ObserverService::handle(const Delivery& delivery) {
  const auto* out = std::get_if<PlantOutput>(&delivery.message);
  if (out == nullptr) return;
  const bool full = settings_.kind == config::ObserverKind::FullOrder;
  const auto want = full ? std::get<1>(observer_).C().rows() : std::get<0>(observer_).L().cols();
  const auto got = full ? out->y.size() : out->x.size();
  if (got != want) {
    throw std::invalid_argument("plant output " + std::to_string(out->stamp.step) + " has " + std::to_string(got) + " " +
                                (full ? "outputs" : "states") + ", expected " + std::to_string(want));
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
  const bool first = state_.size() == 0;
  last_.stamp = out.stamp;
  last_.observer = name();
  if (auto* dob = std::get_if<estimation::DisturbanceObserver>(&observer_)) {
    // v_k from v_{k−1} with x_{k−1}, f01(x_{k−1}, t_{k−1}) and the u_{k−1} the plant held, over [t_{k−1}, t_k)
    state_ = first ? dob->initial_v(out.x, settings_.w_hat0) : dob->next_v(previous_.stamp.t, state_, previous_.x, out.u_applied);
    last_.w_hat = dob->w_hat(state_, out.x);  // ŵ_k = v_k − L x_k
    last_.d_hat = dob->d_hat(last_.w_hat);
    last_.x_hat = out.x;  // x is measured: the estimate goes with x_k itself
  } else {
    auto& fo = std::get<estimation::FullOrderObserver>(observer_);
    // ẑ_k from ẑ_{k−1} with u_{k−1} and y_{k−1} held over [t_{k−1}, t_k)
    state_ = first ? fo.initial_z(settings_.x_hat0, settings_.w_hat0) : fo.next_z(previous_.stamp.t, state_, out.u_applied, previous_.y);
    last_.x_hat = fo.x_hat(state_);
    last_.w_hat = fo.w_hat(state_);
    last_.d_hat = fo.d_hat(state_);
  }
  if (first) set_state(ComponentState::Running);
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
