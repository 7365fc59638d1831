#include "dobcsim/services/plant_service.h"

#include <stdexcept>

namespace dobcsim::services {
using namespace runtime;

PlantService::PlantService(const config::Scenario& scenario, Endpoint& endpoint, ComponentOptions options)
    : Component("plant", Role::Plant, endpoint, options),
      time_(scenario.time),
      stepper_(scenario.plant.model, scenario.plant.integrator),
      x_(scenario.plant.x0) {}

std::optional<std::string> PlantService::owner() const {
  const RunCommand::Member* best = nullptr;
  for (const auto& m : members_) {
    if (lost_.count(m.name) != 0) continue;
    if (best == nullptr || m.strength > best->strength || (m.strength == best->strength && m.name < best->name)) best = &m;
  }
  if (best == nullptr) return std::nullopt;
  return best->name;
}

void PlantService::handle(const Delivery& delivery) {
  const auto m = stepper_.model().inputs();
  if (const auto* c = std::get_if<ControlCommand>(&delivery.message)) {
    writer_owner_[delivery.writer] = c->controller;
    if (c->stamp.step < k_ || c->stamp.step >= time_.steps) return;  // stale, or beyond the last interval
    if (c->u.size() != m) {
      throw std::invalid_argument("control command from '" + c->controller + "' at step " + std::to_string(c->stamp.step) +
                                  " has " + std::to_string(c->u.size()) + " entries, expected " + std::to_string(m));
    }
    commands_[c->stamp.step][c->controller] = *c;
  } else if (const auto* d = std::get_if<Disturbance>(&delivery.message)) {
    if (d->stamp.step + d->count() <= k_) return;  // all in the past
    if (d->d.rows() != m || d->V.rows() != m) {
      throw std::invalid_argument("disturbance batch " + std::to_string(d->stamp.step) + " has " +
                                  std::to_string(d->d.rows()) + " disturbance inputs, the plant " + std::to_string(m));
    }
    batches_.emplace(d->stamp.step, *d);
  }
  advance();
}

void PlantService::on_run_until(std::uint64_t until_step, const RunCommand& command) {
  until_ = until_step;
  members_ = command.controllers;
  advance();
}

void PlantService::on_writer_liveliness(const WriterLiveliness& change) {
  if (change.topic != Topic::Control) return;
  const auto it = writer_owner_.find(change.writer);
  if (it == writer_owner_.end()) return;
  if (change.alive) {
    lost_.erase(it->second);
  } else {
    lost_.insert(it->second);
  }
  advance();
}

const Disturbance* PlantService::batch_for(std::uint64_t k) const {
  auto it = batches_.upper_bound(k);
  if (it == batches_.begin()) return nullptr;
  --it;
  return it->second.covers(k) ? &it->second : nullptr;
}

void PlantService::record_output(const Eigen::VectorXd& d, const Eigen::VectorXd& w) {
  const auto& o = last_output_;
  const auto m = stepper_.model().inputs();
  Eigen::VectorXd row(o.x.size() + o.y.size() + m + d.size() + w.size());
  // [x_k, y_k, u_{k−1}, d_k, w_k]; u_{k−1} does not exist at k = 0 and is written as 0 (never used)
  row << o.x, o.y, (o.u_applied.size() == m ? o.u_applied : Eigen::VectorXd::Zero(m)), d, w;
  record(o.stamp, row, o.u_source);
}

std::string PlantService::waiting_for() const {
  const std::string k = std::to_string(k_);
  if (!published_) {
    if (k_ >= until_) return "held before step " + k;
    return batch_for(k_) ? std::string() : "disturbance segment " + k;
  }
  const auto who = owner();
  if (!who) return "a live controller (none of the runner's list is alive)";
  std::string out = "the command of '" + *who + "' for step " + k;
  if (!batch_for(k_)) out += " and disturbance segment " + k;
  return out;
}

void PlantService::on_resend() {
  if (k_ > 0 || published_) publish(last_output_);
}

void PlantService::advance() {
  const auto N = time_.steps;
  while (k_ <= N) {
    if (!published_) {
      if (k_ >= until_) {
        set_state(ComponentState::Paused, "held before step " + std::to_string(k_));
        return;
      }
      const Disturbance* seg = batch_for(k_);
      if (seg == nullptr) return;
      const auto j = static_cast<Eigen::Index>(k_ - seg->stamp.step);
      last_output_.stamp = {k_, time_.time_of(k_)};
      last_output_.x = x_;
      last_output_.y = stepper_.model().output(last_output_.stamp.t, x_, seg->d.col(j));
      last_output_.u_applied = u_prev_;
      last_output_.u_source = u_prev_source_;
      publish(last_output_);
      record_output(seg->d.col(j), seg->w.col(j));
      published_ = true;
      set_step(k_);
      if (k_ == N) {
        set_state(ComponentState::Done, "all " + std::to_string(N) + " steps integrated");
        return;
      }
      set_state(ComponentState::Running);
    }
    const auto who = owner();
    if (!who) {
      set_state(ComponentState::Running, "no live controller to take commands from");
      return;
    }
    const auto cmds = commands_.find(k_);
    if (cmds == commands_.end()) return;
    const auto cmd = cmds->second.find(*who);
    if (cmd == cmds->second.end()) return;
    const Disturbance& seg = *batch_for(k_);  // there since output k_ was published
    x_ = stepper_.step(time_.time_of(k_), time_.time_of(k_ + 1), x_, cmd->second.u,
                       {seg.W, seg.V, seg.w.col(static_cast<Eigen::Index>(k_ - seg.stamp.step))});
    if (!x_.allFinite()) throw std::runtime_error("the plant state is not finite after step " + std::to_string(k_));
    u_prev_ = cmd->second.u;
    u_prev_source_ = *who;
    commands_.erase(commands_.begin(), commands_.upper_bound(k_));
    ++k_;
    while (!batches_.empty() && batches_.begin()->second.stamp.step + batches_.begin()->second.count() <= k_) {
      batches_.erase(batches_.begin());
    }
    published_ = false;
  }
}

}  // namespace dobcsim::services
