#include "dobcsim/services/plant_service.h"

#include "dobcsim/config/readers.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace dobcsim::services {
using namespace runtime;


PlantService::PlantService(const config::Scenario& scenario, std::shared_ptr<const model::PlantDynamics> dynamics,
                           Endpoint& endpoint, ComponentOptions options)
    : PlantService(scenario,
                   [&] {
                     auto p = std::make_unique<sim::PlantStepper>(std::move(dynamics), scenario.plant.integrator);
                     p->set_initial_state(scenario.plant.x0);
                     return p;
                   }(),
                   endpoint, options) {}

PlantService::PlantService(const config::Scenario& scenario, std::unique_ptr<sim::PlantSimulator> plant, Endpoint& endpoint,
                           ComponentOptions options)
    : Component(kPlantName, Role::Plant, endpoint, options),
      time_(scenario.time),
      plant_(std::move(plant)),
      realtime_(scenario.run.mode == config::RunMode::Realtime),
      blend_steps_(static_cast<std::uint64_t>(std::llround(scenario.run.bumpless_time / scenario.time.step))),
      divergence_limit_(scenario.run.divergence_limit),
      x_(plant_->initial_state()),
      u_in_effect_(Eigen::VectorXd::Zero(scenario.plant.model.inputs())),
      disturbance_link_(net::link_model(scenario.network, net::LinkKind::DisturbanceToPlant, "disturbance", "plant")),
      step_(scenario.time.step) {
  if (auto link = net::link_model(scenario.network, net::LinkKind::ControllerToPlant, "controller", "plant")) {
    if (realtime_) {
      timed_actuator_.emplace(std::move(*link));
    } else {
      actuator_.emplace(std::move(*link), scenario.time.step, net::LinkQueue::Receiver::EventDriven);
    }
  }
}

std::optional<std::string> PlantService::owner() const {
  const auto* who = owner_name();
  if (who == nullptr) return std::nullopt;
  return *who;
}

const std::string* PlantService::owner_name() const {
  const RunCommand::Member* best = nullptr;
  for (const auto& m : members_) {
    if (lost_.count(m.name) != 0) continue;
    if (best == nullptr || m.strength > best->strength || (m.strength == best->strength && m.name < best->name)) best = &m;
  }
  return best == nullptr ? nullptr : &best->name;
}

void PlantService::handle(const Delivery& delivery) {
  const auto m = plant_->inputs();
  if (const auto* c = std::get_if<ControlCommand>(&delivery.message)) {
    writer_owner_[delivery.writer] = c->controller;
    if (realtime_ && missed_ && c->stamp.step + 1 == k_ && c->controller == applied_owner_) {
      // The command of a step that went out with the input held: measure how late it was, then drop it.
      latencies_.add(std::chrono::duration<double>(Clock::now() - missed_published_at_).count());
      missed_ = false;
    }
    const bool stale = c->stamp.step < k_;
    if ((stale && !timed_actuator_) || c->stamp.step >= time_.steps) return;  // stale, or beyond the last interval
    if (c->u.size() != m) {
      throw std::invalid_argument("control command from '" + c->controller + "' at step " + std::to_string(c->stamp.step) +
                                  " has " + std::to_string(c->u.size()) + " entries, expected " + std::to_string(m));
    }
    if (timed_actuator_) {
      // Real time, modelled actuator link: the owner's u_j is held from now to now + τ_j (integrate_interval applies
      // it there), also when the real network brought it after T_{j+1}; the latency is the real one, to its reception.
      const auto* who = owner_name();
      if (who != nullptr && *who == c->controller) {
        if (c->stamp.step == k_ && published_) latencies_.add(std::chrono::duration<double>(Clock::now() - published_at_).count());
        if (timed_actuator_->send(c->stamp.step, delivery.transport)) in_flight_[c->stamp.step] = c->u;
      }
    }
    if (stale) return;
    auto* slot = commands_.find_if([&](const ControlCommand& e) { return e.stamp.step == c->stamp.step && e.controller == c->controller; });
    *(slot != nullptr ? slot : &commands_.acquire()) = *c;  // assigned over a released entry: no allocation
    if (timed_actuator_) {
      pause_if_held();
      return;
    }
  } else if (const auto* d = std::get_if<Disturbance>(&delivery.message)) {
    if (d->stamp.step + d->count() <= k_) return;  // all in the past
    if (d->d.rows() != m || d->V.rows() != m) {
      throw std::invalid_argument("disturbance batch " + std::to_string(d->stamp.step) + " has " +
                                  std::to_string(d->d.rows()) + " disturbance inputs, the plant " + std::to_string(m));
    }
    if (batches_.find_if([&](const Disturbance& b) { return b.stamp.step == d->stamp.step; }) == nullptr) {
      hint_ = nullptr;  // acquire() may move the entries, and the new batch may be the answer
      batches_.acquire() = *d;  // the first batch from a step is kept (as a repeat is the same batch)
      release_at_ = std::min(release_at_, d->stamp.step + d->count());
    }
  }
  if (realtime_) {
    // A command that arrives in time is applied now; output k+1 still waits for its slot T_{k+1}.
    if (published_ && k_ < time_.steps && !timed_actuator_) {  // (with a modelled link: at T_{k+1}, on_wakeup)
      if (const auto* cmd = owner_command()) integrate(cmd, cmd->controller);
    }
    pause_if_held();
    return;
  }
  advance();
}

void PlantService::on_run_until(std::uint64_t until_step, const RunCommand& command) {
  until_ = until_step;
  members_ = command.controllers;
  if (realtime_) {
    // (Re)anchor the wall clock so that the next sample goes out now: pacing resumes after a hold.
    t0_ = Clock::now() - std::chrono::duration_cast<Clock::duration>(step_ * static_cast<double>(published_ ? k_ + 1 : k_));
    started_ = true;
    pause_if_held();
    return;
  }
  advance();
}

void PlantService::on_writer_liveliness(const WriterLiveliness& change) {
  if (change.topic != Topic::Control) return;
  const auto it = writer_owner_.find(change.writer);
  if (it == writer_owner_.end()) return;
  // Lockstep: a controller the runner supervises is dropped only when the runner, having seen it end, takes it
  // off the list; a lease lost under CPU starvation must not change the owner (and so the recording).
  if (!realtime_ && !change.alive) {
    for (const auto& m : members_) {
      if (m.name == it->second && m.supervised) {
        std::fprintf(stderr, "plant: controller '%s' lost liveliness at step %llu (supervised: waiting for the runner)\n",
                     it->second.c_str(), static_cast<unsigned long long>(k_));
        return;
      }
    }
  }
  if (change.alive) {
    lost_.erase(it->second);
  } else {
    lost_.insert(it->second);
    std::fprintf(stderr, "plant: controller '%s' lost liveliness at step %llu\n", it->second.c_str(),
                 static_cast<unsigned long long>(k_));
  }
  if (!realtime_) advance();
}

std::vector<LinkReport> PlantService::link_reports() const {
  if (!timed_actuator_) return {};
  return {timed_actuator_->report()};
}

void PlantService::on_resend() {
  if (k_ > 0 || published_) publish(last_message_);
}

const Disturbance* PlantService::batch_for(std::uint64_t k) const {
  // The batch with the latest first sample ≤ k, if it covers k. The last answer stands while no batch starts in
  // (its first sample, k] and batches_ has not changed: a scan per batch, not per step.
  if (hint_ != nullptr && hint_->stamp.step <= k && k < hint_next_) return hint_->covers(k) ? hint_ : nullptr;
  const Disturbance* best = nullptr;
  std::uint64_t next = std::numeric_limits<std::uint64_t>::max();
  batches_.find_if([&](const Disturbance& b) {
    if (b.stamp.step <= k && (best == nullptr || b.stamp.step > best->stamp.step)) best = &b;
    if (b.stamp.step > k) next = std::min(next, b.stamp.step);
    return false;
  });
  hint_ = best;
  hint_next_ = next;
  return best != nullptr && best->covers(k) ? best : nullptr;
}

const ControlCommand* PlantService::owner_command() const {
  const auto* who = owner_name();
  if (who == nullptr) return nullptr;
  return commands_.find_if([&](const ControlCommand& e) { return e.stamp.step == k_ && e.controller == *who; });
}

std::string PlantService::waiting_for() const {
  const std::string k = std::to_string(k_);
  if (!published_) {
    if (k_ >= until_) return "held before step " + k;
    return batch_for(k_) ? std::string() : "disturbance segment " + k;
  }
  const auto who = owner();
  if (!who) return "a live controller (none of the runner's list is alive)";
  return "the command of '" + *who + "' for step " + k;
}

LoopStats PlantService::loop_stats() const {
  LoopStats s = stats_;
  if (latencies_.count() > 0) {  // from the histogram: O(1) in the steps, however often a status asks
    const auto ms = [](double seconds) { return std::round(seconds * 1e9) / 1e6; };  // to the clock's nanosecond
    s.samples = latencies_.count();
    s.latency_p50_ms = ms(latencies_.quantile(0.50));
    s.latency_p99_ms = ms(latencies_.quantile(0.99));
    s.latency_max_ms = ms(latencies_.max());
  }
  return s;
}

bool PlantService::publish_output() {
  const Disturbance* seg = batch_for(k_);
  if (seg == nullptr) return false;
  const auto j = static_cast<Eigen::Index>(k_ - seg->stamp.step);
  see_segment(*seg, k_);
  // d_k as the plant sees it (the generator's own d_k unless the disturbance link delayed it or lost it)
  d_k_.resize(seen_.V.rows());
  if (seen_shifted_) {
    d_k_.noalias() = seen_.V * seen_.w;
  } else {
    d_k_ = seg->d.col(j);
  }
  const auto& dyn = *plant_;
  last_output_.stamp = {k_, time_.time_of(k_)};
  last_output_.x = x_;
  last_output_.y.resize(dyn.outputs());
  dyn.output_into(last_output_.stamp.t, x_, d_k_, last_output_.y);
  last_output_.u_applied = u_prev_;
  last_output_.u_source = u_prev_source_;
  publish(last_message_);
  published_at_ = Clock::now();
  // [x_k, y_k, u_{k−1} applied, u_{k−1} commanded, d_k, w_k]; u_{k−1} does not exist at k = 0 and is written as 0
  const auto m = dyn.inputs();
  const auto& o = last_output_;
  row_.resize(o.x.size() + o.y.size() + 2 * m + d_k_.size() + seen_.w.size());
  Eigen::Index at = 0;
  const auto put = [&](const Eigen::Ref<const Eigen::VectorXd>& v) { row_.segment(at, v.size()) = v; at += v.size(); };
  put(o.x);
  put(o.y);
  if (k_ > 0) {
    put(u_prev_);
    put(u_cmd_prev_);
  } else {
    row_.segment(at, 2 * m).setZero();
    at += 2 * m;
  }
  put(d_k_);
  put(seen_.w);
  record(o.stamp, row_, o.u_source);
  published_ = true;
  set_step(k_);
  if (k_ == time_.steps) {
    set_state(ComponentState::Done, "all " + std::to_string(time_.steps) + " steps integrated");
  } else {
    set_state(ComponentState::Running);
  }
  return true;
}

void PlantService::integrate(const ControlCommand* cmd, const std::string& who) {
  const auto now = Clock::now();
  auto& u = u_;
  if (cmd == nullptr) {  // real time, deadline missed: hold the previous input
    ++stats_.deadline_misses;
    missed_ = true;
    missed_published_at_ = published_at_;
    if (u_prev_.size() != 0) {
      u = u_prev_;
    } else {
      u.setZero(plant_->inputs());
    }
    u_prev_source_.assign(applied_owner_).append(" (held)");  // in place: no allocation once long enough
  } else {
    if (!timed_actuator_) latencies_.add(std::chrono::duration<double>(now - published_at_).count());
    if (!applied_owner_.empty() && who != applied_owner_) {
      // Bumpless transfer: start from the input that was applied and blend towards the new owner's.
      blend_offset_ = (u_prev_.size() ? u_prev_ : cmd->u) - cmd->u;
      blend_left_ = blend_steps_;
      ++stats_.owner_switches;
      stats_.last_takeover_ms = std::chrono::duration<double, std::milli>(now - last_command_at_).count();
      std::fprintf(stderr, "plant: owner switch at step %llu (t = %g s): %s -> %s, |u_new - u_applied| = %g, takeover %.1f ms\n",
                   static_cast<unsigned long long>(k_), time_.time_of(k_), applied_owner_.c_str(), who.c_str(),
                   blend_offset_.norm(), stats_.last_takeover_ms);
    }
    applied_owner_ = who;
    last_command_at_ = now;
    u = cmd->u;
    if (blend_left_ > 0) {
      u += blend_offset_ * (static_cast<double>(blend_left_) / static_cast<double>(blend_steps_));  // linear ramp to 0
      --blend_left_;
    }
    u_cmd_prev_ = cmd->u;
    u_prev_source_ = who;
  }
  if (cmd == nullptr) u_cmd_prev_ = u;
  integrate_interval(u);
  if (!x_.allFinite()) throw std::runtime_error("the plant state is not finite after step " + std::to_string(k_));
  Eigen::Index i = 0;
  if (const double peak = x_.cwiseAbs().maxCoeff(&i); peak > divergence_limit_) {
    throw std::runtime_error("the loop diverged: |x" + std::to_string(i + 1) + "| = " + config::format_double(peak) +
                             " at t = " + config::format_double(time_.time_of(k_ + 1)) + " s (step " + std::to_string(k_ + 1) +
                             ") exceeds run.divergence_limit = " + config::format_double(divergence_limit_));
  }
  commands_.release_if([&](const ControlCommand& e) { return e.stamp.step <= k_; });
  ++k_;
  published_ = false;
  if (k_ >= release_at_) {  // a batch has ended: release those that have, and find the next end
    batches_.release_if([&](const Disturbance& b) { return b.stamp.step + b.count() <= k_; });
    hint_ = nullptr;
    release_at_ = std::numeric_limits<std::uint64_t>::max();
    batches_.find_if([&](const Disturbance& b) {
      release_at_ = std::min(release_at_, b.stamp.step + b.count());
      return false;
    });
  }
}

void PlantService::see_segment(const Disturbance& batch, std::uint64_t k) {
  const auto col = batch.w.col(static_cast<Eigen::Index>(k - batch.stamp.step));
  seen_shifted_ = false;
  if (disturbance_link_) {
    const net::Fate fate = disturbance_link_->fate(k);
    seen_shifted_ = fate.lost || fate.delay > 0.0;
    if (fate.lost) {
      // Lost: d held over the interval at its value at t_k⁻, the end of the previous one (W = 0, so d = V w
      // constant): V and w of the previous interval's end; at k = 0 at d_0 itself.
      const auto q = batch.W.rows();
      if (k == 0) {
        seen_.V = batch.V;
        seen_.w = col;
      } else {
        seen_.w = plant_->last_w();
      }
      seen_.W.setZero(q, q);
      return;
    }
    if (fate.delay > 0.0) {
      seen_ = sim::delayed({batch.W, batch.V, col}, fate.delay);
      return;
    }
  }
  // The generator's segment, assigned into seen_'s storage (no allocation once sized).
  seen_.W = batch.W;
  seen_.V = batch.V;
  seen_.w = col;
}

void PlantService::integrate_interval(const Eigen::VectorXd& u) {
  const double t0 = time_.time_of(k_), t1 = time_.time_of(k_ + 1);
  if (timed_actuator_) {
    // Real time: what arrived over [T_k, T_{k+1}) on the monotonic clock takes effect at t_k + (a_j − T_k).
    Eigen::VectorXd u0 = u_in_effect_;
    std::vector<sim::InputSwitch> switches;
    const double T_k = TimedLink::seconds(deadline(k_));
    for (const auto& a : timed_actuator_->due(deadline(k_ + 1))) {
      const auto it = in_flight_.find(a.sample);
      u_in_effect_ = it->second;
      in_flight_.erase(in_flight_.begin(), std::next(it));  // older commands can only arrive late now
      const double at = t0 + std::clamp(a.at - T_k, 0.0, 0.999999 * (t1 - t0));  // a command held from before: at t_k
      if (at <= t0) {
        u0 = u_in_effect_;
      } else if (!switches.empty() && at <= switches.back().t) {
        switches.back().u = u_in_effect_;
      } else {
        switches.push_back({at, u_in_effect_});
      }
    }
    const auto timed = time_step();
    plant_->advance(t0, t1, x_, u0, switches, seen_);
    u_prev_ = u_in_effect_;
    return;
  }
  if (!actuator_) {
    static const std::vector<sim::InputSwitch> none;
    const auto timed = time_step();  // --timing: the integrator's step alone
    plant_->advance(t0, t1, x_, u, none, seen_);
    u_prev_ = u;
    return;
  }
  // u_k enters the link; what arrives over [t_k, t_{k+1}) takes effect at its arrival time.
  if (actuator_->send(k_)) in_flight_.emplace(k_, u);
  Eigen::VectorXd u0 = u_in_effect_;
  std::vector<sim::InputSwitch> switches;
  for (const auto& a : actuator_->due(k_)) {
    const auto it = in_flight_.find(a.sample);
    if (a.offset == 0.0) {
      u0 = it->second;
    } else {
      switches.push_back({t0 + a.offset, it->second});
    }
    u_in_effect_ = it->second;
    in_flight_.erase(in_flight_.begin(), it);  // older commands can only arrive late now
  }
  {
    const auto timed = time_step();
    plant_->advance(t0, t1, x_, u0, switches, seen_);
  }
  u_prev_ = u_in_effect_;
}

void PlantService::advance() {
  while (k_ <= time_.steps) {
    if (!published_) {
      if (k_ >= until_) {
        set_state(ComponentState::Paused, "held before step " + std::to_string(k_));
        return;
      }
      if (!publish_output() || k_ == time_.steps) return;
    }
    const auto* cmd = owner_command();
    if (cmd == nullptr) return;
    integrate(cmd, cmd->controller);
  }
}

bool PlantService::pause_if_held() {
  // Real time: sample k may not go out yet (k ≥ until): the plant holds, paused, until the runner releases it.
  // (Without this, a hold reached by a command that came in time would never be reported: no wake-up is due.)
  if (published_ || k_ > time_.steps || k_ < until_) return false;
  set_state(ComponentState::Paused, "held before step " + std::to_string(k_));
  return true;
}

PlantService::Clock::time_point PlantService::wakeup_time() const {
  if (!realtime_ || !started_ || k_ > time_.steps) return Clock::time_point::max();
  if (!published_) return k_ < until_ ? deadline(k_) : Clock::time_point::max();  // sample k goes out at T_k
  return k_ < time_.steps ? deadline(k_ + 1) : Clock::time_point::max();       // u_k is due by T_{k+1}
}

void PlantService::on_wakeup() {
  if (published_ && k_ < time_.steps) {
    const auto* cmd = timed_actuator_ ? owner_command() : nullptr;  // with a modelled link: integrated at T_{k+1}
    integrate(cmd, cmd != nullptr ? cmd->controller : std::string());  // else: the owner's command did not come in time
  }
  if (!published_ && k_ <= time_.steps) {
    if (pause_if_held()) return;
    if (!publish_output()) {
      // The generator is behind (it should be far ahead): publish as soon as the segment comes, re-anchoring.
      t0_ += std::chrono::milliseconds(1);
    }
  }
}

}  // namespace dobcsim::services
