#include "dobcsim/estimation/full_order_observer.h"

#include "dobcsim/design/dobc_design.h"
#include "dobcsim/model/exosystem.h"
#include "dobcsim/sim/plant_stepper.h"
#include "test_plants.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <random>

namespace dobcsim::estimation {
namespace {

model::PlantModel three_outputs() {
  auto p = testing::a4d_plant();
  p.C0 = Eigen::MatrixXd::Zero(3, 4);
  p.C0(0, 0) = p.C0(1, 2) = p.C0(2, 3) = 1;
  p.D0 = Eigen::MatrixXd::Zero(3, 1);
  p.F02 = Eigen::MatrixXd::Zero(3, 0);
  return p;
}

// (6) with the sign of (12): for the linear part, ė = (A − LC) e exactly (f01's difference aside, here zero
// because x̂ = x along the check direction is not assumed: we compare with f1(z) − f1(ẑ) explicitly).
TEST(FullOrderObserver, ErrorDynamicsAreAMinusLC) {
  const auto p = three_outputs();
  const auto W = testing::a4d_W(), V = testing::a4d_V();
  Eigen::MatrixXd L = Eigen::MatrixXd::Random(6, 3);
  FullOrderObserver obs(p, W, V, L, 0.001);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> r(-2, 2);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd z(6), zh(6), u(1);
    for (auto* v : {&z, &zh, &u}) {
      for (Eigen::Index i = 0; i < v->size(); ++i) (*v)[i] = r(rng);
    }
    const double t = std::abs(r(rng));
    const Eigen::VectorXd x = z.head(4), w = z.tail(2);
    Eigen::VectorXd zdot(6);
    zdot << p.derivative(t, x, u, V * w), W * w;
    const Eigen::VectorXd y = p.output(t, x, V * w);
    const Eigen::VectorXd e_dot = zdot - obs.z_dot(t, zh, u, y);
    Eigen::VectorXd df(6);
    df << p.F01 * (p.f01(t, x) - p.f01(t, zh.head(4))), Eigen::VectorXd::Zero(2);
    EXPECT_NEAR((e_dot - (obs.error_dynamics() * (z - zh) + df)).norm(), 0.0, 1e-10);
  }
}

// The sampled observer in the A4D loop with designed gains: d̂ → d and x̂ → x.
TEST(FullOrderObserver, SampledEstimateConvergesInTheLoop) {
  const auto p = three_outputs();
  const auto W = testing::a4d_W(), V = testing::a4d_V();
  const auto L = design::design_full_order_observer(p, W, V, {1.0}).gain;
  const auto K = design::design_state_feedback(p, {1.5}).gain;
  const double h = 0.001;
  FullOrderObserver obs(p, W, V, L, h);
  sim::PlantStepper stepper(p, {sim::IntegrationMethod::Adams, 1e-10, 1e-12, 100000});
  model::Exosystem exo(W, V);
  Eigen::VectorXd x(4);
  x << 0.2, -0.2, 0.3, -0.2;
  Eigen::VectorXd z = obs.initial_z(Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(2));
  Eigen::VectorXd u_prev = Eigen::VectorXd::Zero(1), y_prev;
  double late_d = 0, late_x = 0, early_x = 0;
  for (int k = 0; k < 15000; ++k) {
    const double t = k * h;
    const Eigen::VectorXd w = exo.state_after(t, Eigen::Vector2d(1, 0));
    const Eigen::VectorXd y = p.output(t, x, V * w);
    if (k > 0) z = obs.next_z(t - h, z, u_prev, y_prev);
    if (t <= 0.5) early_x = std::max(early_x, (x - obs.x_hat(z)).cwiseAbs().maxCoeff());
    if (t >= 10.0) {
      late_d = std::max(late_d, std::abs((V * w - obs.d_hat(z))[0]));
      late_x = std::max(late_x, (x - obs.x_hat(z)).cwiseAbs().maxCoeff());
    }
    const Eigen::VectorXd u = -obs.d_hat(z) + K * obs.x_hat(z);  // u = −d̂ + K x̂
    x = stepper.step(t, t + h, x, u, {W, V, w});
    u_prev = u;
    y_prev = y;
  }
  // x̂_k is predicted from y up to k−1, so it lags x by about one step of motion; it must still have converged
  // by two orders of magnitude from its initial error x(0) − x̂(0), and d̂ to within 0.01 of d (amplitude 25).
  EXPECT_LT(late_d, 1e-2);
  EXPECT_LT(late_x, 1e-2 * early_x);
}

TEST(FullOrderObserver, RefusesAWrongGainShape) {
  EXPECT_THROW(FullOrderObserver(three_outputs(), testing::a4d_W(), testing::a4d_V(), Eigen::MatrixXd::Zero(6, 2), 0.001),
               std::invalid_argument);
}

}  // namespace
}  // namespace dobcsim::estimation
