#include "dobcsim/record/metrics.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

namespace dobcsim::record {
namespace {
std::vector<SignalFigures> figures(const std::vector<double>& t, const std::vector<Eigen::VectorXd>& s, double from) {
  if (s.empty()) return {};
  const auto dim = s.front().size();
  std::vector<SignalFigures> out(static_cast<std::size_t>(dim));
  std::vector<double> sum_sq(static_cast<std::size_t>(dim), 0.0);
  std::size_t count = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const bool in_window = t[k] >= from - 1e-12;
    count += in_window ? 1 : 0;
    for (Eigen::Index i = 0; i < dim; ++i) {
      const double a = std::abs(s[k][i]);
      auto& f = out[static_cast<std::size_t>(i)];
      f.peak_abs_all = std::max(f.peak_abs_all, a);
      if (in_window) {
        f.peak_abs = std::max(f.peak_abs, a);
        sum_sq[static_cast<std::size_t>(i)] += a * a;
      }
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i) out[i].rms = count ? std::sqrt(sum_sq[i] / static_cast<double>(count)) : 0.0;
  return out;
}

nlohmann::ordered_json to_json(const SignalFigures& f) {
  return {{"peak_abs", f.peak_abs}, {"rms", f.rms}, {"peak_abs_all", f.peak_abs_all}};
}
}  // namespace

Metrics compute_metrics(const Recording& r, double duration, double window_start, double estimate_window, double switch_window) {
  const auto n = r.t.size();
  if (n == 0) throw std::invalid_argument("metrics: the recording is empty");
  if (r.x.size() != n || r.u.size() != n || r.d.size() != n) throw std::invalid_argument("metrics: ragged recording");
  Metrics m;
  m.samples = n;
  m.window_start = window_start;
  m.window_end = duration;
  m.estimate_window_start = duration - estimate_window;
  m.states = figures(r.t, r.x, window_start);
  m.inputs = figures(r.t, r.u, window_start);
  for (const auto& [name, d_hat] : r.d_hat) {
    if (d_hat.size() != n) throw std::invalid_argument("metrics: ragged estimate of " + name);
    double worst = 0.0;
    std::size_t rows = 0;  // rows of the window in which the observer ran (NaN: it had not joined, or had left)
    for (std::size_t k = 0; k < n; ++k) {
      if (r.t[k] < m.estimate_window_start - 1e-12 || d_hat[k].hasNaN()) continue;
      worst = std::max(worst, (r.d[k] - d_hat[k]).cwiseAbs().maxCoeff());
      ++rows;
    }
    if (rows == 0) continue;  // it did not run in the window: no figure (not a 0)
    m.max_estimate_error[name] = worst;
  }
  if (r.source.size() == n) {
    // A held input (real time: the owner's command missed its deadline, "NAME (held)") keeps its owner.
    const auto owner = [&r](std::size_t k) {
      static const std::string held = " (held)";
      const std::string& s = r.source[k];
      return s.size() >= held.size() && s.compare(s.size() - held.size(), held.size(), held) == 0 ? s.substr(0, s.size() - held.size()) : s;
    };
    for (std::size_t k = 1; k < n; ++k) {
      const std::string from = owner(k - 1);
      const std::string to = owner(k);
      if (to == from || from.empty()) continue;
      SwitchFigures f;
      f.step = k;
      f.t = r.t[k];
      f.from = from;
      f.to = to;
      const Eigen::VectorXd& cmd = r.u_cmd.size() == n ? r.u_cmd[k] : r.u[k];
      f.raw_jump = (cmd - r.u[k - 1]).norm();
      f.applied_jump = (r.u[k] - r.u[k - 1]).norm();
      const auto dim = r.x[k].size();
      f.peak_x_before.assign(static_cast<std::size_t>(dim), 0.0);
      f.peak_x_after.assign(static_cast<std::size_t>(dim), 0.0);
      for (std::size_t j = 0; j < n; ++j) {
        const bool before = r.t[j] < f.t && r.t[j] >= f.t - switch_window;
        const bool after = r.t[j] >= f.t && r.t[j] <= f.t + switch_window;
        if (!before && !after) continue;
        auto& px = before ? f.peak_x_before : f.peak_x_after;
        for (Eigen::Index i = 0; i < dim; ++i) px[static_cast<std::size_t>(i)] = std::max(px[static_cast<std::size_t>(i)], std::abs(r.x[j][i]));
        (before ? f.peak_u_before : f.peak_u_after) = std::max(before ? f.peak_u_before : f.peak_u_after, r.u[j].cwiseAbs().maxCoeff());
        if (j > 0) {
          auto& du = before ? f.max_du_before : f.max_du_after;
          du = std::max(du, (r.u[j] - r.u[j - 1]).norm());
        }
      }
      m.switches.push_back(std::move(f));
    }
  }
  return m;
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
      net[l.link] = {{"kind", l.kind}, {"sent", l.sent}, {"delivered", l.delivered}, {"lost", l.lost}, {"late", l.late},
                     {"loss_rate", rate},
                     {"delay_s", {{"mean", l.delay_mean}, {"p50", l.delay_p50}, {"p99", l.delay_p99}, {"max", l.delay_max}}}};
    }
  }
  return j.dump(2) + "\n";
}

}  // namespace dobcsim::record
