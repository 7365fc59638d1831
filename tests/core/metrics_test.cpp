#include "dobcsim/record/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dobcsim::record {
namespace {

// x = A sin(2π f t) sampled over whole periods: RMS = A/√2, peak = A; d − d̂ = a known step.
TEST(Metrics, SineRmsAndPeakAndEstimateWindow) {
  Recording r;
  const double A = 3.0, f = 2.0, h = 1e-4, T = 10.0;
  r.d_hat["obs"];
  for (int k = 0; k < static_cast<int>(T / h); ++k) {
    const double t = k * h;
    r.t.push_back(t);
    r.x.push_back(Eigen::VectorXd::Constant(1, A * std::sin(2 * M_PI * f * t) + (t < 5 ? 10.0 : 0.0)));
    r.u.push_back(Eigen::VectorXd::Constant(1, -1.0));
    r.d.push_back(Eigen::VectorXd::Constant(1, 2.0));
    r.d_hat["obs"].push_back(Eigen::VectorXd::Constant(1, t < 8 ? 1.0 : 2.0 - 0.25));
  }
  const auto m = compute_metrics(r, T, 5.0, 2.0);
  EXPECT_NEAR(m.states[0].rms, A / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(m.states[0].peak_abs, A, 1e-6);
  EXPECT_NEAR(m.states[0].peak_abs_all, 13.0, 1e-3);
  EXPECT_DOUBLE_EQ(m.inputs[0].rms, 1.0);
  EXPECT_DOUBLE_EQ(m.max_estimate_error.at("obs"), 0.25);
}

// Owner changes a -> b at step 3; "b (held)" (a deadline miss in real time) keeps owner b, so there is one switch;
// an empty first owner (no command yet) is not a switch.
TEST(Metrics, SwitchesIgnoreHeldInputs) {
  Recording r;
  const std::vector<std::string> source = {"", "a", "a (held)", "b", "b (held)", "b (held)", "b"};
  for (std::size_t k = 0; k < source.size(); ++k) {
    r.t.push_back(0.1 * static_cast<double>(k));
    r.x.push_back(Eigen::VectorXd::Zero(1));
    r.u.push_back(Eigen::VectorXd::Constant(1, k < 3 ? 1.0 : 4.0));
    r.d.push_back(Eigen::VectorXd::Zero(1));
    r.source.push_back(source[k]);
  }
  const auto m = compute_metrics(r, 0.6, 0.0, 0.1, 0.2);
  ASSERT_EQ(m.switches.size(), 1u);
  EXPECT_EQ(m.switches[0].step, 3u);
  EXPECT_EQ(m.switches[0].from, "a");
  EXPECT_EQ(m.switches[0].to, "b");
  EXPECT_DOUBLE_EQ(m.switches[0].applied_jump, 3.0);
}

TEST(Metrics, RefusesRaggedRecordings) {
  Recording r;
  r.t = {0.0, 1.0};
  r.x = {Eigen::VectorXd::Zero(1)};
  r.u = r.x;
  r.d = r.x;
  EXPECT_THROW(compute_metrics(r, 2.0, 0.0, 1.0), std::invalid_argument);
}

// compute_metrics as it was before the figures were accumulated sample by sample (over the whole recording in
// memory, each switch's windows by a scan of every sample): the streamed figures must equal these to the bit.
Metrics whole_recording_metrics(const Recording& r, double duration, double window_start, double estimate_window,
                                double switch_window) {
  const auto figures = [](const std::vector<double>& t, const std::vector<Eigen::VectorXd>& s, double from) {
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
  };
  const auto n = r.t.size();
  Metrics m;
  m.samples = n;
  m.window_start = window_start;
  m.window_end = duration;
  m.estimate_window_start = duration - estimate_window;
  m.states = figures(r.t, r.x, window_start);
  m.inputs = figures(r.t, r.u, window_start);
  for (const auto& [name, d_hat] : r.d_hat) {
    double worst = 0.0;
    std::size_t rows = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (r.t[k] < m.estimate_window_start - 1e-12 || d_hat[k].hasNaN()) continue;
      worst = std::max(worst, (r.d[k] - d_hat[k]).cwiseAbs().maxCoeff());
      ++rows;
    }
    if (rows != 0) m.max_estimate_error[name] = worst;
  }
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
    f.raw_jump = (r.u_cmd[k] - r.u[k - 1]).norm();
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
  return m;
}

// Random signals, an observer that joins late and one that leaves (NaN rows), and owners that change every few
// hundred samples — some switches closer together than the switch window, held inputs among them — at a step that
// is not a binary fraction (t_k = k h rounds): every figure streamed equals the whole-recording scan's, to the bit
// (metrics_json writes each double as the shortest text that reads back to it, so equal text is equal bits).
TEST(Metrics, StreamedFiguresEqualTheWholeRecordingScan) {
  std::mt19937_64 rng(27);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> gap(1, 900);
  const double h = 1e-3, T = 6.0, sw = 0.25;
  const auto n = static_cast<std::size_t>(T / h);
  Recording r;
  const std::vector<std::string> owners = {"a", "b", "c"};
  std::size_t next_switch = 300, who = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * h;
    r.t.push_back(t);
    r.x.push_back(Eigen::VectorXd::NullaryExpr(4, [&] { return normal(rng); }));
    r.u.push_back(Eigen::VectorXd::NullaryExpr(2, [&] { return normal(rng); }));
    r.u_cmd.push_back(Eigen::VectorXd::NullaryExpr(2, [&] { return normal(rng); }));
    r.d.push_back(Eigen::VectorXd::NullaryExpr(2, [&] { return normal(rng); }));
    const Eigen::VectorXd nan = Eigen::VectorXd::Constant(2, std::nan(""));
    r.d_hat["early"].push_back(k < 4000 ? Eigen::VectorXd(r.d.back() * 0.9) : nan);  // leaves at 4 s
    r.d_hat["late"].push_back(k >= 5500 ? Eigen::VectorXd(r.d.back() * 1.1) : nan);   // joins at 5.5 s
    if (k == next_switch) {
      who = (who + 1) % owners.size();
      next_switch += static_cast<std::size_t>(gap(rng));
    }
    r.source.push_back(k < 5 ? "" : owners[who] + (k % 7 == 0 ? " (held)" : ""));
  }
  for (const double window_start : {0.0, 2.5}) {
    const auto streamed = compute_metrics(r, T, window_start, 2.5, sw);  // d − d̂ over [3.5, 6): both observers
    const auto whole = whole_recording_metrics(r, T, window_start, 2.5, sw);
    ASSERT_GE(whole.switches.size(), 8u);
    EXPECT_EQ(streamed.switches.size(), whole.switches.size());
    EXPECT_EQ(streamed.max_estimate_error.size(), 2u);
    EXPECT_EQ(metrics_json(streamed, "s"), metrics_json(whole, "s"));
  }
}

// The accumulator takes samples in time order only: an earlier time than the last is refused.
TEST(Metrics, RefusesTimesThatDecrease) {
  MetricsAccumulator acc(1.0, 0.0, 1.0, 0.5, {}, true);
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(1);
  acc.add(0.5, v, v, nullptr, v, {}, "a");
  EXPECT_THROW(acc.add(0.25, v, v, nullptr, v, {}, "a"), std::invalid_argument);
  EXPECT_EQ(acc.samples(), 1u);
  EXPECT_THROW(MetricsAccumulator(1.0, 0.0, 1.0, 0.5, {}, true).metrics(), std::invalid_argument);  // no sample
}

}  // namespace
}  // namespace dobcsim::record
