#include "dobcsim/services/disturbance_service.h"

#include <algorithm>

namespace dobcsim::services {
using namespace runtime;

DisturbanceService::DisturbanceService(const config::Scenario& scenario, Endpoint& endpoint, ComponentOptions options)
    : Component("disturbance", Role::Disturbance, endpoint, options),
      time_(scenario.time),
      lookahead_(static_cast<std::uint64_t>(scenario.disturbance.lookahead)),
      batch_(static_cast<std::uint64_t>(scenario.disturbance.batch)) {
  pieces_.push_back({0, model::Exosystem(scenario.disturbance.W, scenario.disturbance.V), scenario.disturbance.w0});
  for (const auto& e : scenario.timeline) {
    if (e.kind != config::TimelineEvent::Kind::Disturbance) continue;
    const auto& prev = pieces_.back();
    // w at the change: given, or the previous exosystem carried on to t_event
    Eigen::VectorXd w = e.w0 ? *e.w0 : prev.exo.state_after(time_.time_of(e.step) - time_.time_of(prev.from), prev.w);
    pieces_.push_back({e.step, model::Exosystem(e.W, e.V), std::move(w)});
  }
}

const DisturbanceService::Piece& DisturbanceService::piece_of(std::uint64_t k) const {
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), k, [](std::uint64_t step, const Piece& p) { return step < p.from; });
  return *std::prev(it);
}

std::uint64_t DisturbanceService::batch_start(std::uint64_t k) const {
  const auto from = piece_of(k).from;
  return from + (k - from) - (k - from) % batch_;
}

std::uint64_t DisturbanceService::batch_end(std::uint64_t first) const {
  std::uint64_t end = std::min(first + batch_, time_.steps + 1);
  for (const auto& p : pieces_) {
    if (p.from > first && p.from < end) end = p.from;
  }
  return end;
}

Disturbance DisturbanceService::batch(std::uint64_t first, std::uint64_t count) const {
  const Piece& p = piece_of(first);
  Disturbance d;
  d.stamp = {first, time_.time_of(first)};
  d.w.resize(p.exo.states(), static_cast<Eigen::Index>(count));
  d.d.resize(p.exo.outputs(), static_cast<Eigen::Index>(count));
  for (std::uint64_t j = 0; j < count; ++j) {
    const auto c = static_cast<Eigen::Index>(j);
    d.w.col(c) = p.exo.state_after(time_.time_of(first + j) - time_.time_of(p.from), p.w);  // w_k = e^{W (t_k − t_i)} w_i
    d.d.col(c) = p.exo.output(d.w.col(c));                                                  // d_k = V w_k
  }
  d.W = p.exo.W();
  d.V = p.exo.V();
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
  const auto a = batch_start(plant_step_), b = batch_start(std::min(plant_step_ + 1, time_.steps));
  for (const auto first : {a, b}) {
    if (first < next_) publish(batch(first, batch_end(first) - first));
    if (a == b) break;
  }
}

void DisturbanceService::publish_ahead() {
  if (!started_) return;
  const auto last = time_.steps + 1;  // samples 0..N
  while (next_ < last && next_ < plant_step_ + lookahead_) {
    const auto end = batch_end(next_);
    publish(batch(next_, end - next_));
    set_step(end - 1);
    next_ = end;
  }
  if (next_ >= last) set_state(ComponentState::Done, "all segments published");
}

}  // namespace dobcsim::services
