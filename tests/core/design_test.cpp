// LMI synthesis and verification (Theorems 1 and 2) against independent checks with Eigen.
#include "dobcsim/config/scenario.h"
#include "dobcsim/design/dobc_design.h"
#include "dobcsim/design/lmi.h"
#include "test_plants.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

namespace dobcsim::design {
namespace {

double max_real_eig(const Eigen::MatrixXd& M) { return Eigen::EigenSolver<Eigen::MatrixXd>(M).eigenvalues().real().maxCoeff(); }
double lambda_max(const Eigen::MatrixXd& M) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (M + M.transpose())).eigenvalues().maxCoeff();
}

// Independent evaluation of (16) at (Q1, K), λ = 1: λ_max of [[sym(A Q1 + B0 K Q1) + F Fᵀ, Q1 Uᵀ], [U Q1, −I]].
double lmi16_lambda_max(const model::PlantModel& p, const Eigen::MatrixXd& K, const Eigen::MatrixXd& Q1, double alpha) {
  const auto n = p.states(), q1 = p.F01.cols();
  const Eigen::MatrixXd A = p.A0 + alpha * Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd G(n + q1, n + q1);
  G << A * Q1 + p.B0 * K * Q1 + (A * Q1 + p.B0 * K * Q1).transpose() + p.F01 * p.F01.transpose(), Q1 * p.U1.transpose(),
      p.U1 * Q1, -Eigen::MatrixXd::Identity(q1, q1);
  return lambda_max(G);
}

TEST(Sdp, KnownOptimumAndInfeasibility) {
  // min y s.t. [[y, 1], [1, y]] ⪰ 0 → y* = 1.
  SdpProblem p;
  p.variables = 1;
  p.blocks.push_back(affine_block("2×2", 1, [](const Eigen::VectorXd& y) {
    return (Eigen::MatrixXd(2, 2) << y[0], 1, 1, y[0]).finished();
  }));
  p.c = Eigen::VectorXd::Ones(1);
  const auto r = solve_sdp(p);
  ASSERT_EQ(r.status, SdpStatus::Optimal);
  EXPECT_NEAR(r.y[0], 1.0, 1e-6);
  // y ≥ 1 and y ≤ −1 at once: infeasible.
  SdpProblem bad;
  bad.variables = 1;
  bad.blocks.push_back(affine_block("diag", 1, [](const Eigen::VectorXd& y) {
    return (Eigen::MatrixXd(2, 2) << y[0] - 1, 0, 0, -1 - y[0]).finished();
  }));
  bad.c = Eigen::VectorXd::Zero(1);
  EXPECT_EQ(solve_sdp(bad).status, SdpStatus::Infeasible);
  // A variable in no block is refused before CSDP sees it (CSDP would call exit()).
  SdpProblem unused = p;
  unused.variables = 2;
  unused.c = Eigen::VectorXd::Ones(2);
  unused.blocks[0].Fi.push_back(Eigen::MatrixXd::Zero(2, 2));
  EXPECT_THROW(solve_sdp(unused), std::invalid_argument);
}

TEST(Design, ThePapersGainsSatisfyTheirLmis) {
  const auto p = testing::a4d_plant();
  const auto k = verify_state_feedback(p, testing::a4d_K());
  EXPECT_TRUE(k.holds) << k.message;
  EXPECT_GT(k.margin, 0.0);
  ASSERT_EQ(k.P.rows(), 4);
  // Independent: the Q1 it found makes (16) negative definite.
  EXPECT_LT(lmi16_lambda_max(p, testing::a4d_K(), k.P.inverse(), 0.0), 0.0);
  const auto l = verify_disturbance_observer(p, testing::a4d_W(), testing::a4d_V(), testing::a4d_L());
  EXPECT_TRUE(l.holds) << l.message;
  const Eigen::MatrixXd M = testing::a4d_W() + testing::a4d_L() * p.B0 * testing::a4d_V();
  EXPECT_LT(lambda_max(l.P * M + M.transpose() * l.P), 0.0);  // (17) with R2 = P2 L
  EXPECT_NEAR(l.decay_rate, 0.5049, 1e-3);
}

TEST(Design, AGainThatDestabilisesIsRefused) {
  const auto p = testing::a4d_plant();
  const Eigen::MatrixXd K = (Eigen::MatrixXd(1, 4) << 0, 0, 0, -5).finished();
  ASSERT_GT(max_real_eig(p.A0 + p.B0 * K), 0.0);
  const auto c = verify_state_feedback(p, K);
  EXPECT_FALSE(c.holds);
  EXPECT_LT(c.margin, 0.0);
  const Eigen::MatrixXd L = (Eigen::MatrixXd(2, 4) << 0, -1, 0, 0, 0, -1, 0, 0).finished();
  EXPECT_FALSE(verify_disturbance_observer(p, testing::a4d_W(), testing::a4d_V(), L).holds);
}

// A solution CSDP calls "inaccurate" is checked and may hold, but it is not a certificate; an optimum with a margin
// far above the solver's tolerance is (A4D, α = 2: the LMI (16) design is the first, the observer's LMI (17) the second).
TEST(Design, AnInaccurateSolverPointHoldsButIsNotCertified) {
  const auto p = testing::a4d_plant();
  const auto k = design_state_feedback(p, {2.0}).certificate;
  ASSERT_TRUE(k.holds) << k.message;
  ASSERT_EQ(k.status, SdpStatus::Inaccurate);
  EXPECT_FALSE(k.certified());
  EXPECT_NE(k.not_certified_because().find("CSDP reported 'inaccurate'"), std::string::npos) << k.not_certified_because();
  const auto l = design_disturbance_observer(p, testing::a4d_W(), testing::a4d_V(), {2.0}).certificate;
  ASSERT_EQ(l.status, SdpStatus::Optimal);
  EXPECT_GE(l.margin, Certificate::kCertifiedMargin);
  EXPECT_TRUE(l.certified());
  EXPECT_EQ(l.not_certified_because(), "");
  Certificate thin = l;
  thin.margin = 1e-9;
  EXPECT_FALSE(thin.certified());
  EXPECT_NE(thin.not_certified_because().find("too close to CSDP's tolerance"), std::string::npos);
}

TEST(Design, StateFeedbackMeetsTheDecayRateAndItsCertificateChecksOut) {
  const auto p = testing::a4d_plant();
  for (double alpha : {0.5, 1.0, 2.0}) {
    const auto d = design_state_feedback(p, {alpha});
    ASSERT_TRUE(d.certificate.holds) << d.certificate.message;
    EXPECT_LT(max_real_eig(p.A0 + p.B0 * d.gain), -alpha) << "α = " << alpha;
    EXPECT_LT(lmi16_lambda_max(p, d.gain, d.certificate.P.inverse(), alpha), 0.0) << "α = " << alpha;
    EXPECT_TRUE(verify_state_feedback(p, d.gain, alpha).holds) << "α = " << alpha;
  }
}

TEST(Design, InfeasibleDecayRatesAreReportedWithTheLmiAndTheMargin) {
  // (16) on A4D is feasible only up to α ≈ 2.39 (../shared/notes/design-solvers.md).
  try {
    design_state_feedback(testing::a4d_plant(), {3.0});
    FAIL() << "α = 3 should be infeasible";
  } catch (const DesignError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("LMI (16)"), std::string::npos) << m;
    EXPECT_NE(m.find("margin"), std::string::npos) << m;
  }
  // (17) when (W, B0 V) is not observable: V = 0 hides w.
  EXPECT_THROW(design_disturbance_observer(testing::a4d_plant(), testing::a4d_W(), Eigen::MatrixXd::Zero(1, 2), {1.0}), DesignError);
}

TEST(Design, DisturbanceObserverMeetsTheDecayRate) {
  const auto p = testing::a4d_plant();
  for (double alpha : {0.5, 2.0, 5.0}) {
    const auto d = design_disturbance_observer(p, testing::a4d_W(), testing::a4d_V(), {alpha});
    ASSERT_TRUE(d.certificate.holds) << d.certificate.message;
    const Eigen::MatrixXd M = testing::a4d_W() + d.gain * p.B0 * testing::a4d_V();
    EXPECT_LT(max_real_eig(M), -alpha);
    const Eigen::MatrixXd Ma = M + alpha * Eigen::MatrixXd::Identity(2, 2);
    EXPECT_LT(lambda_max(d.certificate.P * Ma + Ma.transpose() * d.certificate.P), 0.0);
  }
}

TEST(Design, FullOrderObserverFromThreeOutputs) {
  auto p = testing::a4d_plant();
  p.C0 = Eigen::MatrixXd::Zero(3, 4);
  p.C0(0, 0) = p.C0(1, 2) = p.C0(2, 3) = 1;  // y = [x1, x3, x4]
  p.D0 = Eigen::MatrixXd::Zero(3, 1);
  p.F02 = Eigen::MatrixXd::Zero(3, 0);
  const auto d = design_full_order_observer(p, testing::a4d_W(), testing::a4d_V(), {1.0});
  ASSERT_TRUE(d.certificate.holds) << d.certificate.message;
  const auto s = augment(p, testing::a4d_W(), testing::a4d_V());
  EXPECT_LT(max_real_eig(s.A - d.gain * s.C), -1.0);
  EXPECT_TRUE(verify_full_order_observer(p, testing::a4d_W(), testing::a4d_V(), d.gain, 1.0).holds);
  // With no output at all, Assumption 2 fails and the design says so.
  auto blind = p;
  blind.C0 = Eigen::MatrixXd::Zero(1, 4);
  blind.D0 = Eigen::MatrixXd::Zero(1, 1);
  blind.F02 = Eigen::MatrixXd::Zero(1, 0);
  try {
    design_full_order_observer(blind, testing::a4d_W(), testing::a4d_V(), {1.0});
    FAIL();
  } catch (const DesignError& e) {
    EXPECT_NE(std::string(e.what()).find("Assumption 2"), std::string::npos) << e.what();
  }
}

TEST(Design, ObservabilityByPbh) {
  Eigen::MatrixXd A(2, 2);
  A << 0, 1, 0, 0;
  EXPECT_TRUE(observable(A, (Eigen::MatrixXd(1, 2) << 1, 0).finished()));
  EXPECT_FALSE(observable(A, (Eigen::MatrixXd(1, 2) << 0, 1).finished()));
}

}  // namespace
}  // namespace dobcsim::design
