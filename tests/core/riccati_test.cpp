#include "dobcsim/control/riccati.h"

#include "test_plants.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>

namespace dobcsim::control {
namespace {

// Scalar CARE 2aP − gP² + q = 0: stabilising root P = (a + √(a² + gq))/g, with a − gP = −√(a² + gq) < 0.
TEST(Riccati, ScalarClosedFormDefiniteAndIndefinite) {
  struct Case { double a, g, q; };
  for (const Case c : {Case{0.5, 2.0, 3.0}, Case{-2.0, -1.0, 1.0}, Case{1.0, 0.5, 0.0}, Case{-0.3, 4.0, 0.1}}) {
    const auto r = solve_care(Eigen::MatrixXd::Constant(1, 1, c.a), Eigen::MatrixXd::Constant(1, 1, c.g),
                              Eigen::MatrixXd::Constant(1, 1, c.q));
    const double expected = (c.a + std::sqrt(c.a * c.a + c.g * c.q)) / c.g;
    EXPECT_NEAR(r.P(0, 0), expected, 1e-12 * (1 + std::abs(expected))) << c.a << " " << c.g << " " << c.q;
    EXPECT_NEAR(r.closed_loop_eigenvalues[0].real(), -std::sqrt(c.a * c.a + c.g * c.q), 1e-10);
  }
}

// Independent method: the stable eigenvectors [X1; X2] of the Hamiltonian, P = X2 X1⁻¹.
Eigen::MatrixXd eigenvector_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q) {
  const auto n = A.rows();
  Eigen::MatrixXd H(2 * n, 2 * n);
  H << A, -G, -Q, -A.transpose();
  Eigen::ComplexEigenSolver<Eigen::MatrixXd> es(H);
  Eigen::MatrixXcd X(2 * n, n);
  Eigen::Index j = 0;
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    if (es.eigenvalues()[i].real() < 0) X.col(j++) = es.eigenvectors().col(i);
  }
  EXPECT_EQ(j, n);
  return (X.bottomRows(n) * X.topRows(n).inverse()).real();
}

TEST(Riccati, PetersenHollotOnA4dAgreesWithTheEigenvectorMethod) {
  const auto p = testing::a4d_plant();
  auto d = testing::a4d_robust_design(0.1);
  for (double eps : {0.01, 0.1, 0.3}) {
    d.epsilon = eps;
    const auto r = petersen_hollot_gain(p.A0, p.B0, d);
    const Eigen::MatrixXd G = p.B0 * p.B0.transpose() / eps - d.D * d.D.transpose();
    const Eigen::MatrixXd Qc = d.E.transpose() * d.E + eps * d.Q;
    const Eigen::MatrixXd P_ref = eigenvector_care(p.A0, G, Qc);
    EXPECT_LT((r.P - P_ref).norm() / P_ref.norm(), 1e-9) << "ε = " << eps;
    EXPECT_LT(r.relative_residual, 1e-12);
    EXPECT_GT(r.min_eigenvalue_P, 0.0);
    EXPECT_NEAR((r.K - (-0.5 / eps) * p.B0.transpose() * P_ref).norm(), 0.0, 1e-7 * r.K.norm());
    const Eigen::VectorXcd cl = Eigen::EigenSolver<Eigen::MatrixXd>(p.A0 + p.B0 * r.K).eigenvalues();
    EXPECT_LT(cl.real().maxCoeff(), 0.0);
  }
}

TEST(Riccati, EpsilonOutsideTheSolvableRangeIsRefusedWithTheReason) {
  const auto p = testing::a4d_plant();
  auto d = testing::a4d_robust_design(0.1);
  d.epsilon = 0.5;
  try {
    petersen_hollot_gain(p.A0, p.B0, d);
    FAIL() << "ε = 0.5 has no stabilising solution on A4D";
  } catch (const RiccatiError& e) {
    EXPECT_NE(std::string(e.what()).find("ε = 0.5"), std::string::npos) << e.what();
  }
  // The boundary: ../shared/notes/design-solvers.md measured 0.38256 with SLICOT and an Eigen solver.
  const auto range = petersen_hollot_epsilon_range(p.A0, p.B0, d);
  ASSERT_TRUE(range.found);
  EXPECT_NEAR(range.hi, 0.38256, 0.002);
  EXPECT_LT(range.lo, 1e-4);
}

TEST(Riccati, RefusesNonSymmetricAndNonFiniteData) {
  const Eigen::MatrixXd A = -Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd G = Eigen::MatrixXd::Identity(2, 2);
  G(0, 1) = 1.0;
  EXPECT_THROW(solve_care(A, G, Eigen::MatrixXd::Identity(2, 2)), std::invalid_argument);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  Q(1, 1) = NAN;
  EXPECT_THROW(solve_care(A, Eigen::MatrixXd::Identity(2, 2), Q), std::invalid_argument);
}

TEST(Riccati, NoStabilisingSolutionWhenTheHamiltonianTouchesTheAxis) {
  // ẋ = u with G = 0 and Q = 0: H = 0, every eigenvalue on the axis.
  EXPECT_THROW(solve_care(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1)), RiccatiError);
}

}  // namespace
}  // namespace dobcsim::control
