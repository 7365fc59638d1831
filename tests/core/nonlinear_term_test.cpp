#include "dobcsim/model/nonlinear_term.h"

#include "test_plants.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dobcsim::model {
namespace {

TEST(NonlinearTerm, A4dTermIsFiftySinTenPiTimesX2InX3Dot) {
  const auto p = testing::a4d_plant();
  Eigen::VectorXd x(4);
  x << 0.3, -0.7, 1.1, 2.0;
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(1), d = Eigen::VectorXd::Zero(1);
  for (double t : {0.0, 0.013, 0.05, 0.31, 7.7}) {
    const Eigen::VectorXd with = p.derivative(t, x, u, d);
    const Eigen::VectorXd linear = p.A0 * x;
    Eigen::VectorXd expected = linear;
    expected[2] += 50.0 * std::sin(10.0 * M_PI * t) * x[1];  // +50 sin(10πt) x2 in ẋ3
    EXPECT_NEAR((with - expected).norm(), 0.0, 1e-12) << "t = " << t;
  }
}

TEST(NonlinearTerm, EveryKindVanishesAtZero) {
  for (TermKind kind : {TermKind::SinTimeState, TermKind::State, TermKind::SinState, TermKind::TanhState, TermKind::Saturation,
                        TermKind::RandomTimeState}) {
    NonlinearFunction f(2, {NonlinearTerm{kind, 1, 0, 2.5, 3.0, 0.4, 0.5}});
    EXPECT_EQ(f(1.234, Eigen::VectorXd::Zero(3)).norm(), 0.0) << to_string(kind);
  }
}

TEST(NonlinearTerm, SaturationAndTanhValues) {
  NonlinearFunction f(2, {NonlinearTerm{TermKind::Saturation, 0, 0, 2.0, 0, 0, 0.5},
                          NonlinearTerm{TermKind::TanhState, 1, 1, -3.0, 0, 0, 1.0}});
  Eigen::VectorXd x(2);
  x << 4.0, 0.25;
  const Eigen::VectorXd v = f(0.0, x);
  EXPECT_DOUBLE_EQ(v[0], 2.0 * 0.5);
  EXPECT_DOUBLE_EQ(v[1], -3.0 * std::tanh(0.25));
}

TEST(NonlinearTerm, LipschitzCheckAcceptsThePapersU1AndRefusesASmallerOne) {
  const auto p = testing::a4d_plant();
  EXPECT_FALSE(lipschitz_violation(p.f01, p.U1).has_value());
  const Eigen::MatrixXd too_small = 0.5 * p.U1;
  const auto v = lipschitz_violation(p.f01, too_small);
  ASSERT_TRUE(v.has_value());
  EXPECT_GT(v->lhs, v->rhs);
}

TEST(NonlinearTerm, RefusesOutOfRangeIndices) {
  EXPECT_THROW(NonlinearFunction(2, {NonlinearTerm{TermKind::State, 2, 0}}), std::invalid_argument);
  NonlinearFunction f(2, {NonlinearTerm{TermKind::State, 0, 5}});
  EXPECT_THROW(f.check_state_dimension(4), std::invalid_argument);
  EXPECT_NO_THROW(f.check_state_dimension(6));
}

TEST(NonlinearTerm, KindNamesRoundTrip) {
  for (TermKind kind : {TermKind::SinTimeState, TermKind::State, TermKind::SinState, TermKind::TanhState, TermKind::Saturation,
                        TermKind::RandomTimeState}) {
    EXPECT_EQ(term_kind_from_string(to_string(kind)), kind);
  }
  EXPECT_FALSE(term_kind_from_string("cosine").has_value());
}

// F(t) of random_time_state: |F| ≤ 1, constant on [mΔ, (m+1)Δ), the same for the same seed, another for another,
// and over many levels uniform on [−1, 1] (mean 0 ± 4σ/√N with σ² = 1/3; variance 1/3 ± 5 %).
TEST(NonlinearTerm, RandomTimeStateIsAPiecewiseConstantSeededUniformLevelTimesXj) {
  NonlinearTerm term{TermKind::RandomTimeState, 0, 1, 50.0};
  term.period = 0.25;
  term.seed = 7;
  NonlinearFunction f(1, {term});
  Eigen::VectorXd x(2);
  x << 0.0, 2.0;
  for (int m = 0; m < 40; ++m) {
    const double level = random_level(7, m);
    EXPECT_LE(std::abs(level), 1.0);
    for (double frac : {0.0, 0.3, 0.999}) EXPECT_DOUBLE_EQ(f(0.25 * (m + frac), x)[0], 50.0 * level * 2.0) << m;
  }
  EXPECT_NE(random_level(7, 3), random_level(8, 3));
  EXPECT_NE(random_level(7, 3), random_level(7, 4));
  const int N = 200000;
  double sum = 0, sq = 0;
  for (int m = 0; m < N; ++m) {
    const double v = random_level(11, m);
    sum += v;
    sq += v * v;
  }
  EXPECT_NEAR(sum / N, 0.0, 4.0 * std::sqrt(1.0 / 3.0 / N));
  EXPECT_NEAR(sq / N, 1.0 / 3.0, 0.05 / 3.0);
  // |a F(t)| ≤ |a|: the paper's U1 bounds it as it bounds 50 sin(10πt) x2.
  Eigen::MatrixXd U = Eigen::MatrixXd::Zero(1, 2);
  U(0, 1) = 50.0;
  EXPECT_FALSE(lipschitz_violation(f, U).has_value());
  EXPECT_TRUE(lipschitz_violation(f, 0.9 * U).has_value());
  term.period = 0.0;
  EXPECT_THROW(NonlinearFunction(1, {term}), std::invalid_argument);
}

}  // namespace
}  // namespace dobcsim::model
