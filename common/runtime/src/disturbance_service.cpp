#include "dobcsim/services/disturbance_service.h"

#include <algorithm>

namespace dobcsim::services {
using namespace runtime;

DisturbanceService::DisturbanceService(const config::Scenario& scenario, Endpoint& endpoint, ComponentOptions options)
    : Component("disturbance", Role::Disturbance, endpoint, options),
      time_(scenario.time),
      exo_(scenario.disturbance.W, scenario.disturbance.V),
      w0_(scenario.disturbance.w0),
      lookahead_(static_cast<std::uint64_t>(scenario.disturbance.lookahead)),
      batch_(static_cast<std::uint64_t>(scenario.disturbance.batch)) {}

Disturbance DisturbanceService::batch(std::uint64_t first, std::uint64_t count) const {
  Disturbance d;
  d.stamp = {first, time_.time_of(first)};
  d.w.resize(exo_.states(), static_cast<Eigen::Index>(count));
  d.d.resize(exo_.outputs(), static_cast<Eigen::Index>(count));
  for (std::uint64_t j = 0; j < count; ++j) {
    const auto c = static_cast<Eigen::Index>(j);
    d.w.col(c) = exo_.state_after(time_.time_of(first + j), w0_);  // w_k = e^{W t_k} w(0)
    d.d.col(c) = exo_.output(d.w.col(c));                          // d_k = V w_k
  }
  d.W = exo_.W();
  d.V = exo_.V();
  return d;
}

void DisturbanceService::handle(const Delivery& delivery) {
  if (const auto* st = std::get_if<Status>(&delivery.message); st && st->role == Role::Plant) {
    plant_step_ = std::max(plant_step_, st->step);
    publish_ahead();
  }
}

void DisturbanceService::on_run_until(std::uint64_t, const RunCommand&) {
  started_ = true;
  set_state(ComponentState::Running);
  publish_ahead();
}

void DisturbanceService::on_resend() {
  // The plant has published sample plant_step_ (or nothing yet) and needs segment plant_step_ + 1 next (or
  // plant_step_ itself): re-send the batches holding them. Harmless if it already has them.
  const auto a = batch_start(plant_step_), b = batch_start(plant_step_ + 1);
  for (const auto first : {a, b}) {
    if (first < next_) publish(batch(first, std::min(batch_, time_.steps + 1 - first)));
    if (a == b) break;
  }
}

void DisturbanceService::publish_ahead() {
  if (!started_) return;
  const auto last = time_.steps + 1;  // samples 0..N
  while (next_ < last && next_ < plant_step_ + lookahead_) {
    const auto count = std::min(batch_, last - next_);
    publish(batch(next_, count));
    next_ += count;
    set_step(next_ - 1);
  }
  if (next_ >= last) set_state(ComponentState::Done, "all segments published");
}

}  // namespace dobcsim::services
