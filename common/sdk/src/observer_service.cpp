#include "dobcsim/services/observer_service.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dobcsim::services {
using namespace runtime;

namespace {
// `what` is a C string: the checks run every step and build no std::string unless they fail.
void require_size(const Eigen::VectorXd& v, Eigen::Index n, const char* what, std::uint64_t k) {
  if (v.size() != n) {
    throw std::invalid_argument(std::string(what) + " at step " + std::to_string(k) + " has " + std::to_string(v.size()) +
                                " entries, expected " + std::to_string(n));
  }
}
void require_finite(const Eigen::VectorXd& v, const char* what, std::uint64_t k) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      throw std::invalid_argument(std::string(what) + "[" + std::to_string(i + 1) + "] at step " + std::to_string(k) + " is " +
                                  std::to_string(v[i]) + ": the observer produced a non-finite estimate");
    }
  }
}
}  // namespace

ObserverService::ObserverService(const config::Scenario& scenario, const std::string& name,
                                 std::unique_ptr<sdk::Observer> observer, Endpoint& endpoint, ComponentOptions options)
    : Component(name, Role::Observer, endpoint, options),
      time_(scenario.time),
      observer_(std::move(observer)),
      n_(scenario.plant.model.states()),
      m_(scenario.plant.model.inputs()),
      p_(scenario.plant.model.outputs()),
      q_(scenario.disturbance.W.rows()),
      first_step_(scenario.active_steps(name).first),
      end_step_(scenario.active_steps(name).second) {
  if (!observer_) throw std::invalid_argument("observer '" + name + "' has no observer object");
  if (auto model = net::link_model(scenario.network, net::LinkKind::PlantToObserver, "plant", name)) {
    on_missing_ = model->spec().on_missing;
    if (scenario.run.mode == config::RunMode::Realtime) {
      timed_link_.emplace(std::move(*model));
    } else {
      link_.emplace(std::move(*model), scenario.time.step, net::LinkQueue::Receiver::SampleInstants);
    }
  }
}

void ObserverService::configure() { observer_->on_configure({name(), first_step_, time_.steps, time_.step}); }

void ObserverService::shutdown(EndReason why, const std::string& message) {
  observer_->on_shutdown({why, last_output_step(), message});
}

void ObserverService::handle(const Delivery& delivery) {
  const auto* out = std::get_if<PlantOutput>(&delivery.message);
  if (out == nullptr) return;
  require_size(out->x, n_, "the state of plant output", out->stamp.step);
  require_size(out->y, p_, "the output y of plant output", out->stamp.step);
  if (out->u_applied.size() != 0) require_size(out->u_applied, m_, "u_applied of plant output", out->stamp.step);
  // The first sample received starts the observer, but not one from before its start step (re-sent by the holding
  // plant as it joined): so it starts at the same sample in every run.
  if (!next_) next_ = std::max(out->stamp.step, first_step_);
  if (out->stamp.step < *next_) return;
  if (out->stamp.step != *next_) {
    if (pending_.find_if([&](const PlantOutput& p) { return p.stamp.step == out->stamp.step; }) == nullptr) {
      pending_.acquire() = *out;  // ahead of its turn: kept
    }
    return;
  }
  receive(*out, delivery.transport);  // finish_step moves next_ on
  for (auto* p = next_pending(); p != nullptr; p = next_pending()) {
    receive(*p, 0.0);  // kept, out of order: its transport is not known
    pending_.release(*p);
  }
}

const PlantOutput* ObserverService::next_pending() const {
  return pending_.find_if([&](const PlantOutput& p) { return p.stamp.step == *next_; });
}

void ObserverService::receive(const PlantOutput& out, double transport) {
  if (!running_) observer_->on_activate({out.stamp.step, out.stamp.t, out.stamp.step > 0});  // k₀, before it is computed
  // --timing: one sample's estimate (update, prediction or the initial value, with the checks of its result)
  if (auto timed = time_step(); !link_ && !timed_link_) {
    update(out);
  } else {
    const std::uint64_t k = out.stamp.step;
    std::optional<std::uint64_t> j;
    if (link_) {  // lockstep: on the step grid
      if (link_->send(k)) in_flight_.emplace(k, out);
      j = link_->take(k);
    } else {  // real time: this instant is now; sample k is held until its arrival on the monotonic clock
      if (timed_link_->send(k, transport)) in_flight_.emplace(k, out);
      j = timed_link_->take();
    }
    if (j) {
      const auto it = in_flight_.find(*j);
      PlantOutput seen = std::move(it->second);
      in_flight_.erase(in_flight_.begin(), std::next(it));
      seen.stamp = out.stamp;  // used at t_k as if it were current (zero-order hold at the receiver)
      update(seen);
    } else if (!started_) {
      take(out.stamp, observer_->initial());  // nothing has arrived yet
    } else if (on_missing_ == net::OnMissing::Predict) {
      predict(out.stamp);
    } else {
      update(held(out.stamp));
    }
  }
  finish_step(out.stamp);
}

std::vector<LinkReport> ObserverService::link_reports() const {
  if (!timed_link_) return {};
  return {timed_link_->report()};
}

PlantOutput ObserverService::held(const StepStamp& stamp) const {
  // The last sample again, at t_k. Sample 0 carries no u_{−1}: held as 0, as the observer needs an input.
  PlantOutput h = previous_;
  h.stamp = stamp;
  if (h.u_applied.size() == 0) h.u_applied = Eigen::VectorXd::Zero(m_);
  return h;
}

void ObserverService::predict(const StepStamp& stamp) {
  if (auto v = observer_->predict(stamp.step, stamp.t)) {
    take(stamp, std::move(*v));
    previous_.stamp = stamp;
    return;
  }
  update(held(stamp));  // it cannot predict: hold
}

void ObserverService::update(const PlantOutput& out) {
  started_ = true;
  observer_->update_into({out.stamp.step, out.stamp.t, out.x, out.y, out.u_applied}, value_);
  take(out.stamp, value_);
  previous_ = out;
}

void ObserverService::take(const StepStamp& stamp, const sdk::EstimateValue& v) {
  // The messages are built only on a failure: this runs every step.
  if (v.d_hat.size() != m_) require_size(v.d_hat, m_, ("d̂ of observer '" + name() + "'").c_str(), stamp.step);
  if (v.w_hat.size() != 0 && v.w_hat.size() != q_) {
    require_size(v.w_hat, q_, ("ŵ of observer '" + name() + "' (or empty)").c_str(), stamp.step);
  }
  if (v.x_hat.size() != n_) require_size(v.x_hat, n_, ("x̂ of observer '" + name() + "'").c_str(), stamp.step);
  require_finite(v.d_hat, "d̂", stamp.step);
  require_finite(v.w_hat, "ŵ", stamp.step);
  require_finite(v.x_hat, "x̂", stamp.step);
  last_.stamp = stamp;
  last_.observer = name();
  last_.d_hat = v.d_hat;  // assigned into last_'s storage
  last_.w_hat = v.w_hat;
  last_.x_hat = v.x_hat;
}

void ObserverService::finish_step(const StepStamp& stamp) {
  if (!running_) set_state(ComponentState::Running);
  running_ = true;
  publish(last_message_);
  row_.resize(last_.d_hat.size() + last_.w_hat.size() + last_.x_hat.size());
  row_ << last_.d_hat, last_.w_hat, last_.x_hat;  // [d̂_k, ŵ_k, x̂_k]
  record(last_.stamp, row_);
  set_step(stamp.step);
  *next_ = stamp.step + 1;
  if (stamp.step >= time_.steps) set_state(ComponentState::Done);
}

void ObserverService::on_resend() { publish(last_message_); }

}  // namespace dobcsim::services
