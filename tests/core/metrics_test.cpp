#include "dobcsim/record/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace dobcsim::record
