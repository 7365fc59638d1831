#include "dobcsim/services/disturbance_service.h"

#include <stdexcept>

namespace dobcsim::services {
using namespace runtime;

namespace {
void require_shape(const Eigen::MatrixXd& a, Eigen::Index rows, Eigen::Index cols, const char* what, std::uint64_t k) {
  if (a.rows() != rows || a.cols() != cols) {
    throw std::invalid_argument(std::string("the disturbance segment's ") + what + " at sample " + std::to_string(k) + " is " +
                                std::to_string(a.rows()) + "×" + std::to_string(a.cols()) + ", expected " + std::to_string(rows) +
                                "×" + std::to_string(cols) + " (q = the scenario's disturbance.W size, m = the plant's inputs)");
  }
  if (!a.allFinite()) {
    throw std::invalid_argument(std::string("the disturbance segment's ") + what + " at sample " + std::to_string(k) +
                                " is not finite");
  }
}
bool same(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return a.rows() == b.rows() && a.cols() == b.cols() && a == b; }
}  // namespace

DisturbanceService::DisturbanceService(const config::Scenario& scenario, std::unique_ptr<sdk::DisturbanceSource> source,
                                       Endpoint& endpoint, ComponentOptions options)
    : Component(kDisturbanceName, Role::Disturbance, endpoint, options),
      time_(scenario.time),
      source_(std::move(source)),
      m_(scenario.plant.model.inputs()),
      q_(scenario.disturbance.W.rows()),
      lookahead_(static_cast<std::uint64_t>(scenario.disturbance.lookahead)),
      batch_(static_cast<std::uint64_t>(scenario.disturbance.batch)) {
  if (!source_) throw std::invalid_argument("the disturbance generator has no source");
}

sdk::DisturbanceSegment DisturbanceService::checked_segment(std::uint64_t k) {
  auto s = [&] {
    const auto timed = time_step();  // --timing: the source's segment alone
    return source_->segment(k, time_.time_of(k));
  }();
  require_shape(s.W, q_, q_, "W", k);
  require_shape(s.V, m_, q_, "V", k);
  require_shape(s.w, q_, 1, "w", k);
  return s;
}

Disturbance DisturbanceService::next_batch() {
  const std::uint64_t first = next_, last = time_.steps + 1;  // samples 0..N
  if (first >= last) throw std::logic_error("the disturbance has no sample after " + std::to_string(time_.steps));
  sdk::DisturbanceSegment head = ahead_ ? std::move(*ahead_) : checked_segment(first);
  ahead_.reset();
  std::vector<Eigen::VectorXd> ws{std::move(head.w)};
  for (++next_; ws.size() < batch_ && next_ < last; ++next_) {
    auto s = checked_segment(next_);
    if (!same(s.W, head.W) || !same(s.V, head.V)) {  // a change of model starts the next batch
      ahead_ = std::move(s);
      break;
    }
    ws.push_back(std::move(s.w));
  }
  Disturbance d;
  d.stamp = {first, time_.time_of(first)};
  d.w.resize(q_, static_cast<Eigen::Index>(ws.size()));
  d.d.resize(m_, static_cast<Eigen::Index>(ws.size()));
  for (std::size_t j = 0; j < ws.size(); ++j) {
    const auto c = static_cast<Eigen::Index>(j);
    d.w.col(c) = ws[j];
    d.d.col(c) = head.V * ws[j];  // d_k = V_k w_k
  }
  d.W = std::move(head.W);
  d.V = std::move(head.V);
  return d;
}

void DisturbanceService::handle(const Delivery& delivery) {
  if (const auto* st = std::get_if<Status>(&delivery.message); st && st->role == Role::Plant) {
    plant_step_ = std::max(plant_step_, st->step);
    // Batches wholly before the plant's sample are no longer needed.
    while (!sent_.empty() && sent_.begin()->first + sent_.begin()->second.count() <= plant_step_) sent_.erase(sent_.begin());
    publish_ahead();
  }
}

void DisturbanceService::on_run_until(std::uint64_t, const RunCommand&) {
  started_ = true;
  set_state(ComponentState::Running);
  publish_ahead();
}

void DisturbanceService::on_resend() {
  // The plant has published sample plant_step_ (or nothing yet) and needs sample plant_step_ + 1 next (or
  // plant_step_ itself): re-send the batches holding them. Harmless if it already has them.
  for (const auto& [first, batch] : sent_) {
    if (first > plant_step_ + 1) break;
    if (first + batch.count() > plant_step_) publish(batch);
  }
}

void DisturbanceService::publish_ahead() {
  if (!started_) return;
  const auto last = time_.steps + 1;  // samples 0..N
  int turn = 0;
  more_ = false;
  while (next_ < last && next_ < plant_step_ + lookahead_) {
    if (turn++ == kBatchesPerTurn) {
      more_ = true;  // the rest on the next turn of the loop, after the timers
      return;
    }
    auto d = next_batch();
    publish(d);
    set_step(next_ - 1);
    const auto first = d.stamp.step;
    sent_.emplace(first, std::move(d));
  }
  if (next_ >= last) set_state(ComponentState::Done, "all segments published");
}

}  // namespace dobcsim::services
