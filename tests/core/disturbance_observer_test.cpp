#include "dobcsim/estimation/disturbance_observer.h"

#include "dobcsim/model/exosystem.h"
#include "dobcsim/sim/plant_stepper.h"
#include "test_plants.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <complex>
#include <random>

namespace dobcsim::estimation {
namespace {

// e^{Mτ} by eigendecomposition, independent of the Padé exponential used in the observer.
Eigen::MatrixXd expm_eig(const Eigen::MatrixXd& M, double tau) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(M);
  const Eigen::MatrixXcd V = es.eigenvectors();
  const Eigen::VectorXcd l = es.eigenvalues();
  Eigen::VectorXcd e(l.size());
  for (Eigen::Index i = 0; i < l.size(); ++i) e[i] = std::exp(l[i] * tau);
  return (V * e.asDiagonal() * V.inverse()).real();
}

// (14): with v̇ from (13) and ẋ from (1), ė_w = ẇ − (v̇ − L ẋ) equals (W + L B0 V) e_w for any x, u, w, v, t.
TEST(DisturbanceObserver, ErrorDynamicsAreExactlyWPlusLB0V) {
  const auto plant = testing::a4d_plant();
  const auto W = testing::a4d_W(), V = testing::a4d_V(), L = testing::a4d_L();
  DisturbanceObserver obs(plant, W, V, L, 0.001);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> r(-3, 3);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd x(4), u(1), w(2), v(2);
    for (auto* vec : {&x, &u, &w, &v}) {
      for (Eigen::Index i = 0; i < vec->size(); ++i) (*vec)[i] = r(rng);
    }
    const double t = std::abs(r(rng));
    const Eigen::VectorXd xdot = plant.derivative(t, x, u, V * w);
    const Eigen::VectorXd e_dot = W * w - (obs.v_dot(t, v, x, u) - L * xdot);
    const Eigen::VectorXd e = w - obs.w_hat(v, x);
    EXPECT_NEAR((e_dot - (W + L * plant.B0 * V) * e).norm(), 0.0, 1e-10) << "trial " << trial;
  }
  EXPECT_NEAR((obs.error_dynamics() - (W + L * plant.B0 * V)).norm(), 0.0, 1e-15);
}

// Φ = e^{Mh} and Γ = ∫₀ʰ e^{Mτ}dτ G against the eigendecomposition and Simpson's rule.
TEST(DisturbanceObserver, ZeroOrderHoldMatricesMatchIndependentQuadrature) {
  const auto plant = testing::a4d_plant();
  const auto W = testing::a4d_W(), V = testing::a4d_V(), L = testing::a4d_L();
  for (double h : {0.001, 0.05}) {
    DisturbanceObserver obs(plant, W, V, L, h);
    const Eigen::MatrixXd M = W + L * plant.B0 * V;
    EXPECT_NEAR((obs.Phi() - expm_eig(M, h)).norm(), 0.0, 1e-13);
    Eigen::MatrixXd G(2, 4 + 1 + 4);
    G << L * plant.A0 - M * L, L * plant.B0, L * plant.F01;
    const int n = 2000;
    Eigen::MatrixXd integral = Eigen::MatrixXd::Zero(2, 2);
    for (int i = 0; i <= n; ++i) {
      const double wgt = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      integral += wgt * expm_eig(M, h * i / n);
    }
    integral *= h / (3.0 * n);
    EXPECT_NEAR((obs.Gamma() - integral * G).norm(), 0.0, 1e-11 * (1 + G.norm())) << "h = " << h;
  }
}

// With the plant frozen (A0 = 0, B0 = 0 for the observer's inputs the hold is then exact), the discrete error
// is exactly e_{k+1} = Φ e_k. Here: a scalar plant whose x and u are constant.
TEST(DisturbanceObserver, DiscreteErrorIsPhiTimesErrorWhenInputsAreTrulyHeld) {
  auto plant = testing::scalar_plant(0.0, 1.0);
  const Eigen::MatrixXd W = Eigen::MatrixXd::Zero(1, 1);  // constant disturbance
  const Eigen::MatrixXd V = Eigen::MatrixXd::Ones(1, 1);
  const Eigen::MatrixXd L = Eigen::MatrixXd::Constant(1, 1, -2.0);  // M = W + L B0 V = −2
  const double h = 0.01;
  DisturbanceObserver obs(plant, W, V, L, h);
  // ẋ = u + d = 0 with u = −d: x stays put, so the hold of x and u is exact.
  const double d = 0.8;
  Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 0.3), u = Eigen::VectorXd::Constant(1, -d);
  Eigen::VectorXd v = obs.initial_v(x, Eigen::VectorXd::Zero(1));
  double e = d;
  for (int k = 0; k < 100; ++k) {
    v = obs.next_v(k * h, v, x, u);
    e *= std::exp(-2.0 * h);
    EXPECT_NEAR(d - obs.w_hat(v, x)[0], e, 1e-14);
  }
}

struct LoopResult {
  double max_error_late = 0.0;   // max |d − d̂| over [15, 20] s
  double max_error_early = 0.0;  // over [0, 1] s
};

LoopResult a4d_dobc_loop(Discretization disc) {
  const auto plant = testing::a4d_plant();
  const auto W = testing::a4d_W(), V = testing::a4d_V(), L = testing::a4d_L(), K = testing::a4d_K();
  const double h = 0.001;
  DisturbanceObserver obs(plant, W, V, L, h, disc);
  sim::PlantStepper stepper(plant, {});
  model::Exosystem exo(W, V);
  Eigen::VectorXd x(4);
  x << 0.2, -0.2, 0.3, -0.2;
  const Eigen::Vector2d w0(1, 0);
  Eigen::VectorXd v = obs.initial_v(x, Eigen::VectorXd::Zero(2));
  LoopResult r;
  for (int k = 0; k < 20000; ++k) {
    const double t = k * h;
    const Eigen::VectorXd w = exo.state_after(t, w0);
    const Eigen::VectorXd d_hat = obs.d_hat(obs.w_hat(v, x));
    const double err = std::abs((V * w - d_hat)[0]);
    if (t >= 15.0) r.max_error_late = std::max(r.max_error_late, err);
    if (t <= 1.0) r.max_error_early = std::max(r.max_error_early, err);
    const Eigen::VectorXd u = -d_hat + K * x;  // (7)
    const Eigen::VectorXd v_next = obs.next_v(t, v, x, u);
    x = stepper.step(t, t + h, x, u, {W, V, w});
    v = v_next;
  }
  return r;
}

// The acceptance figure: max |d − d̂| over [15, 20] s ≤ 0.03 at h = 1 ms with the exact discretisation,
// and forward Euler does not get there (its error stops decaying).
TEST(DisturbanceObserver, A4dEstimateConvergesWithZohButNotWithEuler) {
  const auto zoh = a4d_dobc_loop(Discretization::ZeroOrderHold);
  EXPECT_LE(zoh.max_error_late, 0.03);
  EXPECT_LT(zoh.max_error_late, 1e-2 * zoh.max_error_early);
  const auto euler = a4d_dobc_loop(Discretization::ForwardEuler);
  EXPECT_GT(euler.max_error_late, 0.1);
}

TEST(DisturbanceObserver, RefusesWrongGainShape) {
  EXPECT_THROW(DisturbanceObserver(testing::a4d_plant(), testing::a4d_W(), testing::a4d_V(), Eigen::MatrixXd::Zero(2, 3), 0.001),
               std::invalid_argument);
  EXPECT_THROW(DisturbanceObserver(testing::a4d_plant(), testing::a4d_W(), testing::a4d_V(), testing::a4d_L(), 0.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace dobcsim::estimation
