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
      observer_(make(scenario, settings_)) {
  if (auto model = net::link_model(scenario.network, net::LinkKind::PlantToObserver, "plant", name)) {
    on_missing_ = model->spec().on_missing;
    link_.emplace(std::move(*model), scenario.time.step, net::LinkQueue::Receiver::SampleInstants);
  }
}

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
    receive(it->second);
    pending_.erase(it);
  }
}

void ObserverService::receive(const PlantOutput& out) {
  if (!link_) {
    update(out);
  } else {
    const std::uint64_t k = out.stamp.step;
    if (link_->send(k)) in_flight_.emplace(k, out);
    if (const auto j = link_->take(k)) {
      const auto it = in_flight_.find(*j);
      PlantOutput seen = std::move(it->second);
      in_flight_.erase(in_flight_.begin(), std::next(it));
      seen.stamp = out.stamp;  // used at t_k as if it were current (zero-order hold at the receiver)
      update(seen);
    } else if (state_.size() == 0) {
      initial(out.stamp);  // nothing has arrived yet
    } else if (on_missing_ == net::OnMissing::Predict) {
      predict(out.stamp);
    } else {
      PlantOutput held = previous_;
      held.stamp = out.stamp;
      update(held);
    }
  }
  finish_step(out.stamp);
}

void ObserverService::initial(const StepStamp& stamp) {
  last_.stamp = stamp;
  last_.observer = name();
  last_.w_hat = settings_.w_hat0;
  if (const auto* dob = std::get_if<estimation::DisturbanceObserver>(&observer_)) {
    last_.d_hat = dob->d_hat(last_.w_hat);
    last_.x_hat = Eigen::VectorXd::Zero(dob->L().cols());
  } else {
    const auto& fo = std::get<estimation::FullOrderObserver>(observer_);
    const Eigen::VectorXd z0 = fo.initial_z(settings_.x_hat0, settings_.w_hat0);
    last_.d_hat = fo.d_hat(z0);
    last_.x_hat = settings_.x_hat0;
  }
}

void ObserverService::predict(const StepStamp& stamp) {
  last_.stamp = stamp;
  if (const auto* dob = std::get_if<estimation::DisturbanceObserver>(&observer_)) {
    last_.w_hat = dob->predict_w(last_.w_hat);  // ŵ_k = e^{Wh} ŵ_{k−1}
    last_.d_hat = dob->d_hat(last_.w_hat);
    state_ = last_.w_hat + dob->L() * previous_.x;  // v_k consistent with ŵ_k = v_k − L x for the held x
  } else {
    const auto& fo = std::get<estimation::FullOrderObserver>(observer_);
    state_ = fo.predict_z(previous_.stamp.t, state_, previous_.u_applied);
    last_.x_hat = fo.x_hat(state_);
    last_.w_hat = fo.w_hat(state_);
    last_.d_hat = fo.d_hat(state_);
  }
  previous_.stamp = stamp;
}

void ObserverService::update(const PlantOutput& out) {
  const bool first = state_.size() == 0;  // the first sample (that arrived) starts the observer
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
  previous_ = out;
}

void ObserverService::finish_step(const StepStamp& stamp) {
  if (!running_) set_state(ComponentState::Running);
  running_ = true;
  publish(last_);
  Eigen::VectorXd row(last_.d_hat.size() + last_.w_hat.size() + last_.x_hat.size());
  row << last_.d_hat, last_.w_hat, last_.x_hat;  // [d̂_k, ŵ_k, x̂_k]
  record(last_.stamp, row);
  set_step(stamp.step);
  *next_ = stamp.step + 1;
  if (stamp.step >= time_.steps) set_state(ComponentState::Done);
}

void ObserverService::on_resend() { publish(last_); }

}  // namespace dobcsim::services
