#include "dobcsim/record/metrics.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string_view>

namespace dobcsim::record {
namespace {
nlohmann::ordered_json to_json(const SignalFigures& f) {
  return {{"peak_abs", f.peak_abs}, {"rms", f.rms}, {"peak_abs_all", f.peak_abs_all}};
}

// The controller a source names: a held input (real time: the owner's command missed its deadline, "NAME (held)")
// keeps its owner.
std::string_view owner(const std::string& source) {
  static constexpr std::string_view held = " (held)";
  const std::string_view s = source;
  return s.size() >= held.size() && s.substr(s.size() - held.size()) == held ? s.substr(0, s.size() - held.size()) : s;
}
}  // namespace

void MetricsAccumulator::Signal::add(double t, const Eigen::VectorXd& s, double from) {
  if (figures.empty()) {
    figures.resize(static_cast<std::size_t>(s.size()));
    sum_sq.assign(static_cast<std::size_t>(s.size()), 0.0);
  }
  const bool in_window = t >= from - 1e-12;
  count += in_window ? 1 : 0;
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(figures.size()); ++i) {
    const double a = std::abs(s[i]);
    auto& f = figures[static_cast<std::size_t>(i)];
    f.peak_abs_all = std::max(f.peak_abs_all, a);
    if (in_window) {
      f.peak_abs = std::max(f.peak_abs, a);
      sum_sq[static_cast<std::size_t>(i)] += a * a;
    }
  }
}

std::vector<SignalFigures> MetricsAccumulator::Signal::result() const {
  std::vector<SignalFigures> out = figures;
  for (std::size_t i = 0; i < out.size(); ++i) out[i].rms = count ? std::sqrt(sum_sq[i] / static_cast<double>(count)) : 0.0;
  return out;
}

MetricsAccumulator::MetricsAccumulator(double duration, double window_start, double estimate_window, double switch_window,
                                       std::vector<std::string> observers, bool switches)
    : duration_(duration),
      window_start_(window_start),
      estimate_window_start_(duration - estimate_window),
      switch_window_(switch_window),
      observers_(std::move(observers)),
      switches_on_(switches),
      worst_(observers_.size(), 0.0),
      rows_(observers_.size(), 0) {}

void MetricsAccumulator::into_switch(SwitchFigures& f, double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, bool has_du,
                                     double du) const {
  const bool before = t < f.t && t >= f.t - switch_window_;
  const bool after = t >= f.t && t <= f.t + switch_window_;
  if (!before && !after) return;
  auto& px = before ? f.peak_x_before : f.peak_x_after;
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = std::max(px[i], std::abs(x[static_cast<Eigen::Index>(i)]));
  (before ? f.peak_u_before : f.peak_u_after) = std::max(before ? f.peak_u_before : f.peak_u_after, u.cwiseAbs().maxCoeff());
  if (has_du) {
    auto& m = before ? f.max_du_before : f.max_du_after;
    m = std::max(m, du);
  }
}

MetricsAccumulator::Past& MetricsAccumulator::push_past() {
  if (past_count_ == past_.size()) {  // full: twice the room, oldest first again
    std::vector<Past> grown(std::max<std::size_t>(16, 2 * past_.size()));
    for (std::size_t i = 0; i < past_count_; ++i) grown[i] = std::move(past_[(past_head_ + i) % past_.size()]);
    past_ = std::move(grown);
    past_head_ = 0;
  }
  return past_[(past_head_ + past_count_++) % past_.size()];
}

void MetricsAccumulator::add(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd* u_cmd,
                             const Eigen::VectorXd& d, const std::vector<const Eigen::VectorXd*>& d_hat, const std::string& source) {
  if (samples_ > 0 && t < last_t_) throw std::invalid_argument("metrics: the samples' times decrease");
  if (d_hat.size() != observers_.size()) throw std::invalid_argument("metrics: an estimate per observer is needed");
  states_.add(t, x, window_start_);
  inputs_.add(t, u, window_start_);
  for (std::size_t o = 0; o < observers_.size(); ++o) {  // rows of the window in which the observer ran
    if (t < estimate_window_start_ - 1e-12 || d_hat[o]->hasNaN()) continue;
    worst_[o] = std::max(worst_[o], (d - *d_hat[o]).cwiseAbs().maxCoeff());
    ++rows_[o];
  }
  if (switches_on_) {
    const bool has_du = samples_ > 0;
    const double du = has_du ? (u - previous_u_).norm() : 0.0;
    const std::string_view to = owner(source);
    if (has_du && to != previous_owner_ && !previous_owner_.empty()) {  // a switch at this sample
      SwitchFigures f;
      f.step = samples_;
      f.t = t;
      f.from = previous_owner_;
      f.to = std::string(to);
      f.raw_jump = ((u_cmd != nullptr ? *u_cmd : u) - previous_u_).norm();
      f.applied_jump = du;
      f.peak_x_before.assign(static_cast<std::size_t>(x.size()), 0.0);
      f.peak_x_after.assign(static_cast<std::size_t>(x.size()), 0.0);
      for (std::size_t i = 0; i < past_count_; ++i) {  // the earlier samples that can be in its windows, oldest first
        const Past& p = past_[(past_head_ + i) % past_.size()];
        into_switch(f, p.t, p.x, p.u, p.has_du, p.du);
      }
      found_.push_back(std::move(f));
    }
    for (std::size_t s = first_open_; s < found_.size(); ++s) into_switch(found_[s], t, x, u, has_du, du);
    while (first_open_ < found_.size() && t > found_[first_open_].t + switch_window_) ++first_open_;  // over: no later t is in it
    // This sample for the switches to come; those older than switch_window before it are in no later switch's window.
    Past& p = push_past();
    p.t = t;
    p.x = x;
    p.u = u;
    p.has_du = has_du;
    p.du = du;
    while (past_count_ > 0 && past_[past_head_].t < t - switch_window_) {
      past_head_ = (past_head_ + 1) % past_.size();
      --past_count_;
    }
    previous_u_ = u;
    previous_owner_.assign(to);
  }
  if (samples_ == 0) first_t_ = t;
  last_t_ = t;
  ++samples_;
}

Metrics MetricsAccumulator::metrics() const {
  if (samples_ == 0) throw std::invalid_argument("metrics: the recording is empty");
  Metrics m;
  m.samples = samples_;
  m.window_start = window_start_;
  m.window_end = duration_;
  m.estimate_window_start = estimate_window_start_;
  m.states = states_.result();
  m.inputs = inputs_.result();
  for (std::size_t o = 0; o < observers_.size(); ++o) {
    if (rows_[o] == 0) continue;  // it did not run in the window: no figure (not a 0)
    m.max_estimate_error[observers_[o]] = worst_[o];
  }
  m.switches = found_;
  return m;
}

Metrics compute_metrics(const Recording& r, double duration, double window_start, double estimate_window, double switch_window) {
  const auto n = r.t.size();
  if (n == 0) throw std::invalid_argument("metrics: the recording is empty");
  if (r.x.size() != n || r.u.size() != n || r.d.size() != n) throw std::invalid_argument("metrics: ragged recording");
  std::vector<std::string> names;
  for (const auto& [name, d_hat] : r.d_hat) {
    if (d_hat.size() != n) throw std::invalid_argument("metrics: ragged estimate of " + name);
    names.push_back(name);
  }
  const bool switches = r.source.size() == n;
  MetricsAccumulator acc(duration, window_start, estimate_window, switch_window, names, switches);
  std::vector<const Eigen::VectorXd*> d_hat(names.size());
  static const std::string none;
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t o = 0;
    for (const auto& [name, e] : r.d_hat) d_hat[o++] = &e[k];
    acc.add(r.t[k], r.x[k], r.u[k], r.u_cmd.size() == n ? &r.u_cmd[k] : nullptr, r.d[k], d_hat, switches ? r.source[k] : none);
  }
  return acc.metrics();
}

std::string metrics_json(const Metrics& m, const std::string& scenario_name) {
  nlohmann::ordered_json j;
  j["scenario"] = scenario_name;
  j["samples"] = m.samples;
  j["window"] = {m.window_start, m.window_end};
  auto& states = j["states"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < m.states.size(); ++i) {
    auto f = to_json(m.states[i]);
    f["name"] = "x" + std::to_string(i + 1);
    states.push_back(f);
  }
  auto& inputs = j["inputs"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < m.inputs.size(); ++i) {
    auto f = to_json(m.inputs[i]);
    f["name"] = "u" + std::to_string(i + 1);
    inputs.push_back(f);
  }
  auto& est = j["estimates"] = nlohmann::ordered_json::object();
  for (const auto& [name, e] : m.max_estimate_error) {
    est[name] = {{"max_abs_error", e}, {"window", {m.estimate_window_start, m.window_end}}};
  }
  auto& sw = j["switches"] = nlohmann::ordered_json::array();
  for (const auto& f : m.switches) {
    sw.push_back({{"step", f.step}, {"t", f.t}, {"from", f.from}, {"to", f.to}, {"raw_jump_u", f.raw_jump},
                  {"applied_jump_u", f.applied_jump}, {"max_step_du_before", f.max_du_before}, {"max_step_du_after", f.max_du_after}, {"peak_abs_x_before", f.peak_x_before},
                  {"peak_abs_x_after", f.peak_x_after}, {"peak_abs_u_before", f.peak_u_before},
                  {"peak_abs_u_after", f.peak_u_after}});
  }
  if (!m.links.empty()) {
    auto& net = j["network"] = nlohmann::ordered_json::object();
    for (const auto& l : m.links) {
      const double rate = l.sent > 0 ? static_cast<double>(l.lost) / static_cast<double>(l.sent) : 0.0;
      net[l.link] = {{"kind", l.kind}, {"sent", l.sent}, {"delivered", l.delivered}, {"lost", l.lost}, {"late", l.late}, {"unarrived", l.unarrived},
                     {"loss_rate", rate},
                     {"delay_s", {{"mean", l.delay_mean}, {"p50", l.delay_p50}, {"p99", l.delay_p99}, {"max", l.delay_max}}}};
    }
  }
  return j.dump(2) + "\n";
}

}  // namespace dobcsim::record
