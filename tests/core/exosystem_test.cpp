#include "dobcsim/model/exosystem.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dobcsim::model {
namespace {

// Harmonic W = [[0, ω], [−ω, 0]]: w(t) = [[cos ωt, sin ωt], [−sin ωt, cos ωt]] w(0).
TEST(Exosystem, HarmonicMatchesClosedForm) {
  const double omega = 5.0;
  Exosystem exo((Eigen::MatrixXd(2, 2) << 0, omega, -omega, 0).finished(), (Eigen::MatrixXd(1, 2) << 25, 0).finished());
  Eigen::Vector2d w0(1.0, 0.3);
  for (double t : {0.0, 0.001, 0.7, 3.3, 19.999, 20.0}) {
    const double c = std::cos(omega * t), s = std::sin(omega * t);
    const Eigen::Vector2d expected(c * w0[0] + s * w0[1], -s * w0[0] + c * w0[1]);
    const Eigen::VectorXd w = exo.state_after(t, w0);
    EXPECT_NEAR((w - expected).norm(), 0.0, 1e-13 * (1 + t)) << "t = " << t;
    EXPECT_NEAR(exo.output(w)[0], 25.0 * expected[0], 1e-11 * (1 + t));
  }
}

// Ramp W = [[0, 1], [0, 0]] (unbounded): w1(t) = w1(0) + w2(0) t.
TEST(Exosystem, RampIsExactEvenWhenLarge) {
  Exosystem exo((Eigen::MatrixXd(2, 2) << 0, 1, 0, 0).finished(), (Eigen::MatrixXd(1, 2) << 1, 0).finished());
  Eigen::Vector2d w0(2.0, -0.5);
  for (double t : {0.0, 1.0, 100.0, 12345.0}) {
    const Eigen::VectorXd w = exo.state_after(t, w0);
    EXPECT_NEAR(w[0], 2.0 - 0.5 * t, 1e-12 * (1 + t));
    EXPECT_NEAR(w[1], -0.5, 1e-15 * (1 + t));
  }
}

TEST(Exosystem, ConstantStaysPut) {
  Exosystem exo(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Constant(1, 1, 3.0));
  EXPECT_EQ(exo.state_after(1e6, Eigen::VectorXd::Constant(1, 0.7))[0], 0.7);
}

TEST(Exosystem, TransitionComposes) {
  Exosystem exo((Eigen::MatrixXd(2, 2) << -0.3, 2, -2, -0.1).finished(), Eigen::MatrixXd::Identity(2, 2));
  EXPECT_NEAR((exo.transition(0.4) * exo.transition(0.6) - exo.transition(1.0)).norm(), 0.0, 1e-14);
}

TEST(Exosystem, RefusesBadShapesAndNonFinite) {
  EXPECT_THROW(Exosystem(Eigen::MatrixXd::Zero(2, 3), Eigen::MatrixXd::Zero(1, 2)), std::invalid_argument);
  EXPECT_THROW(Exosystem(Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(1, 3)), std::invalid_argument);
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(2, 2);
  W(0, 1) = NAN;
  EXPECT_THROW(Exosystem(W, Eigen::MatrixXd::Zero(1, 2)), std::invalid_argument);
}

}  // namespace
}  // namespace dobcsim::model
