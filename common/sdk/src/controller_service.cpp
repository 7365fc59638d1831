#include "dobcsim/services/controller_service.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace dobcsim::services {
using namespace runtime;

namespace {
void require_size(const Eigen::VectorXd& v, Eigen::Index n, const char* what, const std::string& from, std::uint64_t k) {
  if (v.size() != n) {
    throw std::invalid_argument(std::string(what) + " from '" + from + "' at step " + std::to_string(k) + " has " +
                                std::to_string(v.size()) + " entries, expected " + std::to_string(n));
  }
}
}  // namespace

ControllerService::ControllerService(const config::Scenario& scenario, const std::string& name,
                                     std::unique_ptr<sdk::ControlLaw> law, Endpoint& endpoint, ComponentOptions options)
    : Component(name, Role::Controller, endpoint, options),
      time_(scenario.time),
      law_(std::move(law)),
      needs_estimate_(scenario.controller(name).needs_estimate()),
      observers_(scenario.controller(name).observers()),
      strength_(scenario.controller(name).strength),
      n_(scenario.plant.model.states()),
      m_(scenario.plant.model.inputs()),
      first_step_(std::min(scenario.active_steps(name).first, scenario.time.steps)),
      end_step_(scenario.active_steps(name).second),
      ownership_(name) {
  if (!law_) throw std::invalid_argument("controller '" + name + "' has no control law");
  set_strength(strength_);
  const auto kind = needs_estimate_ ? net::LinkKind::ObserverToController : net::LinkKind::PlantToController;
  if (auto model = net::link_model(scenario.network, kind, needs_estimate_ ? observers_.front() : "plant", name)) {
    if (scenario.run.mode == config::RunMode::Realtime) {
      timed_link_.emplace(std::move(*model));
    } else {
      link_.emplace(std::move(*model), scenario.time.step, net::LinkQueue::Receiver::SampleInstants);
    }
  }
}

void ControllerService::handle(const Delivery& delivery) {
  const auto n = n_;
  if (const auto* out = std::get_if<PlantOutput>(&delivery.message); out && !needs_estimate_) {
    require_size(out->x, n, "the state", "plant", out->stamp.step);
    auto& s = slot(out->stamp).sources[0];
    s.has = true;
    s.x = out->x;  // into the entry's storage
    s.d_hat.resize(0);
    s.transport = delivery.transport;
  } else if (const auto* est = std::get_if<Estimate>(&delivery.message); est && needs_estimate_) {
    const auto o = std::find(observers_.begin(), observers_.end(), est->observer);
    if (o == observers_.end()) return;
    require_size(est->x_hat, n, "the state of the estimate", est->observer, est->stamp.step);
    require_size(est->d_hat, m_, "d̂", est->observer, est->stamp.step);
    auto& s = slot(est->stamp).sources[static_cast<std::size_t>(o - observers_.begin())];
    s.has = true;
    s.x = est->x_hat;
    s.d_hat = est->d_hat;
    s.transport = delivery.transport;
  } else {
    return;
  }
  // The first sample received starts this controller; one from before its start step (a sample the plant re-sent
  // while holding for it to join) is not its to answer, so the start is the same in every run.
  if (!next_) {
    const auto* first = pending_.min_by([](const Pending& p) { return p.stamp.step; }, [](const Pending&) { return true; });
    next_ = std::max(first->stamp.step, first_step_);
    start_step_ = *next_;
  }
  drain();
}

void ControllerService::configure() { law_->on_configure({name(), first_step_, time_.steps, time_.step}); }

void ControllerService::shutdown(EndReason why, const std::string& message) {
  law_->on_shutdown({why, last_output_step(), message});
}

void ControllerService::on_command_arrived(const RunCommand& command) {
  if (command.kind == RunCommandKind::RunUntil) ownership_.on_run_until(command.until_step, command.controllers);
}

void ControllerService::hand_over(const sdk::ControlInput& in) {
  using Cause = sdk::HandoverCause;
  const bool owns = ownership_.owns(in.k);
  if (owned_ && *owned_ == owns) return;
  const Cause cause = owned_ ? (owns ? Cause::Takeover : Cause::Overtaken) : (start_step_ == 0 ? Cause::Start : Cause::Join);
  owned_ = owns;  // before the hook: one that throws fails the component, and is not called again
  if (owns) {
    law_->on_activate({cause, in});
  } else {
    law_->on_standby({cause, in});
  }
}

void ControllerService::on_run_until(std::uint64_t, const RunCommand& command) {
  if (observers_.size() < 2) return;  // no standby to fall over to
  for (const auto& o : observers_) {
    const bool member = std::any_of(command.members.begin(), command.members.end(),
                                    [&](const auto& b) { return b.role == Role::Observer && b.name == o; });
    if (member) admitted_.insert(o);
    if (!member && admitted_.count(o) != 0 && ended_.insert(o).second) {
      std::fprintf(stderr, "%s: observer '%s' ended; estimates from the next standby\n", name().c_str(), o.c_str());
    }
  }
  if (next_) drain();
}

ControllerService::Pending& ControllerService::slot(const StepStamp& stamp) {
  if (auto* p = pending_.find_if([&](const Pending& e) { return e.stamp.step == stamp.step; })) return *p;
  auto& entry = pending_.acquire();
  entry.stamp = stamp;
  entry.sources.resize(std::max<std::size_t>(1, observers_.size()));
  for (auto& s : entry.sources) s.has = false;
  return entry;
}

void ControllerService::drain() {
  pending_.release_if([&](const Pending& p) { return p.stamp.step < *next_; });
  // The source of every step: the plant (0), or the first listed observer that has not ended.
  std::size_t source = 0;
  if (needs_estimate_) {
    const auto live = std::find_if(observers_.begin(), observers_.end(), [&](const auto& o) { return ended_.count(o) == 0; });
    if (live == observers_.end()) return;  // none left: the runner ends the run
    source = static_cast<std::size_t>(live - observers_.begin());
  }
  const auto next = [&] { return pending_.find_if([&](const Pending& p) { return p.stamp.step == *next_; }); };
  for (auto* p = next(); p != nullptr && *next_ < time_.steps; p = next()) {
    const auto& sample = p->sources[source];
    if (!sample.has) break;  // wait for it
    receive(p->stamp, sample.x, sample.d_hat, sample.transport);
    pending_.release(*p);
    ++*next_;
  }
  if (*next_ >= time_.steps) set_state(ComponentState::Done);
}

void ControllerService::answer(const StepStamp& stamp, const Eigen::VectorXd& x, const Eigen::VectorXd& d_hat) {
  last_.stamp = stamp;
  last_.controller = name();
  last_.strength = strength_;
  const sdk::ControlInput in{stamp.step, stamp.t, x, d_hat};
  hand_over(in);
  {
    const auto timed = time_step();  // --timing: the law alone (a Python law's call included)
    law_->update_into(in, last_.u);  // u_k = g(k, t_k, x_k, d̂_k; ξ_k)
  }
  if (last_.u.size() != m_) {
    throw std::invalid_argument("the law of '" + name() + "' returned " + std::to_string(last_.u.size()) + " inputs at step " +
                                std::to_string(stamp.step) + ", the plant has " + std::to_string(m_));
  }
  check_finite_field(last_.u, "u");
  publish(last_message_);
  record(stamp, last_.u);  // [u_k]
  set_step(stamp.step);
  set_state(ComponentState::Running);
}

void ControllerService::receive(const StepStamp& stamp, const Eigen::VectorXd& x, const Eigen::VectorXd& d_hat,
                                double transport) {
  if (!link_ && !timed_link_) {
    answer(stamp, x, d_hat);
    return;
  }
  std::optional<std::uint64_t> j;
  if (link_) {  // lockstep: on the step grid
    if (link_->send(stamp.step)) in_flight_.emplace(stamp.step, Sample{x, d_hat});
    j = link_->take(stamp.step);
  } else {  // real time: this instant is now; sample k is held until its arrival on the monotonic clock
    if (timed_link_->send(stamp.step, transport)) in_flight_.emplace(stamp.step, Sample{x, d_hat});
    j = timed_link_->take();
  }
  if (j) {
    const auto it = in_flight_.find(*j);
    held_ = std::move(it->second);
    in_flight_.erase(in_flight_.begin(), std::next(it));
  }
  if (held_) {
    answer(stamp, held_->first, held_->second);
    return;
  }
  // Nothing has arrived yet: u_k = 0.
  last_.stamp = stamp;
  last_.controller = name();
  last_.strength = strength_;
  last_.u.setZero(m_);
  publish(last_message_);
  record(stamp, last_.u);
  set_step(stamp.step);
  set_state(ComponentState::Running);
}

void ControllerService::on_resend() { publish(last_message_); }

std::vector<LinkReport> ControllerService::link_reports() const {
  if (!timed_link_) return {};
  return {timed_link_->report()};
}

}  // namespace dobcsim::services
