#include "dobcsim/services/disturbance_service.h"

#include <algorithm>

namespace dobcsim::services {
using namespace runtime;

DisturbanceService::DisturbanceService(const config::Scenario& scenario, Endpoint& endpoint, ComponentOptions options)
    : Component("disturbance", Role::Disturbance, endpoint, options),
      time_(scenario.time),
      exo_(scenario.disturbance.W, scenario.disturbance.V),
      w0_(scenario.disturbance.w0),
      lookahead_(static_cast<std::uint64_t>(scenario.disturbance.lookahead)) {}

Disturbance DisturbanceService::segment(std::uint64_t k) const {
  Disturbance d;
  d.stamp = {k, time_.time_of(k)};
  d.w = exo_.state_after(d.stamp.t, w0_);  // w_k = e^{W t_k} w(0)
  d.d = exo_.output(d.w);                   // d_k = V w_k
  d.W = exo_.W();
  d.V = exo_.V();
  return d;
}

void DisturbanceService::handle(const Delivery& delivery) {
  if (const auto* p = std::get_if<PlantOutput>(&delivery.message)) {
    plant_step_ = std::max(plant_step_, p->stamp.step + 1);
    publish_ahead();
  }
}

void DisturbanceService::on_run_until(std::uint64_t, const RunCommand&) {
  started_ = true;
  set_state(ComponentState::Running);
  publish_ahead();
}

void DisturbanceService::on_resend() {
  // The segment the plant needs next (it has published samples < plant_step_).
  if (plant_step_ < next_) publish(segment(plant_step_));
}

void DisturbanceService::publish_ahead() {
  if (!started_) return;
  const auto last = std::min(time_.steps, plant_step_ + lookahead_);
  for (; next_ <= last; ++next_) {
    publish(segment(next_));
    set_step(next_);
  }
  if (next_ > time_.steps) set_state(ComponentState::Done, "all segments published");
}

}  // namespace dobcsim::services
