#include "dobcsim/sim/plant_stepper.h"

#include "dobcsim/sim/cvode_integrator.h"
#include "dobcsim/sim/erk_integrator.h"

#include "test_plants.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dobcsim::sim {
namespace {

// ẋ = a x + b (u + d), d(s) = c w1(s), w harmonic at ω. Over an interval of length Δ starting from x0, w0:
//   x(Δ) = e^{aΔ} x0 + b u (e^{aΔ} − 1)/a + b c (w0₁ I_c(Δ) + w0₂ I_s(Δ)),
//   I_c = (−a cos ωΔ + ω sin ωΔ + a e^{aΔ})/(a² + ω²),  I_s = (−a sin ωΔ − ω cos ωΔ + ω e^{aΔ})/(a² + ω²).
double closed_form(double a, double b, double c, double omega, double x0, double u, const Eigen::Vector2d& w0, double dt) {
  const double e = std::exp(a * dt), den = a * a + omega * omega;
  const double Ic = (-a * std::cos(omega * dt) + omega * std::sin(omega * dt) + a * e) / den;
  const double Is = (-a * std::sin(omega * dt) - omega * std::cos(omega * dt) + omega * e) / den;
  return e * x0 + b * u * (e - 1.0) / a + b * c * (w0[0] * Ic + w0[1] * Is);
}

TEST(PlantStepper, ScalarPlantUnderHarmonicDisturbanceMatchesClosedForm) {
  const double a = -0.7, b = 1.3, c = 2.0, omega = 5.0, h = 0.001;
  // Tight tolerances: this checks the stepper's equations, not CVODE's error control.
  PlantStepper stepper(testing::scalar_plant(a, b), IntegratorOptions{IntegrationMethod::Bdf, 1e-12, 1e-14, 100000});
  const Eigen::MatrixXd W = (Eigen::MatrixXd(2, 2) << 0, omega, -omega, 0).finished();
  const Eigen::MatrixXd V = (Eigen::MatrixXd(1, 2) << c, 0).finished();
  double x = 0.4;
  double x_exact = 0.4;
  Eigen::Vector2d w0(1.0, 0.0);
  for (int k = 0; k < 2000; ++k) {
    const double t = k * h;
    const double u = std::sin(0.9 * t) - 0.2 * x;  // any held input
    const Eigen::Vector2d wk((Eigen::Matrix2d() << std::cos(omega * t), std::sin(omega * t), -std::sin(omega * t),
                              std::cos(omega * t)).finished() * w0);
    x = stepper.step(t, t + h, Eigen::VectorXd::Constant(1, x), Eigen::VectorXd::Constant(1, u), {W, V, wk})[0];
    x_exact = closed_form(a, b, c, omega, x_exact, u, wk, h);
    ASSERT_NEAR(x, x_exact, 1e-9 * (1.0 + std::abs(x_exact))) << "step " << k;
  }
}

TEST(PlantStepper, DisturbanceIsContinuousInsideTheStepNotHeld) {
  // Over one long step the held-sample answer and the continuous one differ; the stepper must give the latter.
  const double a = -1.0, b = 1.0, c = 1.0, omega = 5.0, dt = 0.5;
  PlantStepper stepper(testing::scalar_plant(a, b), IntegratorOptions{IntegrationMethod::Bdf, 1e-12, 1e-14, 100000});
  const Eigen::MatrixXd W = (Eigen::MatrixXd(2, 2) << 0, omega, -omega, 0).finished();
  const Eigen::MatrixXd V = (Eigen::MatrixXd(1, 2) << c, 0).finished();
  const Eigen::Vector2d w0(1.0, 0.0);
  const double x = stepper.step(0.0, dt, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), {W, V, w0})[0];
  const double continuous = closed_form(a, b, c, omega, 0.0, 0.0, w0, dt);
  const double held = b * c * (std::exp(a * dt) - 1.0) / a;  // d frozen at d(0) = c
  EXPECT_NEAR(x, continuous, 1e-10);
  EXPECT_GT(std::abs(x - held), 0.1);
}

TEST(PlantStepper, RefusesSegmentsThatDoNotFit) {
  PlantStepper stepper(testing::a4d_plant(), IntegratorOptions{});
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(4), u = Eigen::VectorXd::Zero(1);
  EXPECT_THROW(stepper.step(0, 0.001, x, u, {Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 2), Eigen::VectorXd::Zero(2)}),
               std::invalid_argument);
  EXPECT_THROW(stepper.step(0, 0.001, Eigen::VectorXd::Zero(3), u, {testing::a4d_W(), testing::a4d_V(), Eigen::VectorXd::Zero(2)}),
               std::invalid_argument);
}

TEST(CvodeIntegrator, RhsExceptionsComeBackOutOfAdvance) {
  CvodeIntegrator integ(1, [](double t, const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> zdot) {
    if (t > 0.5) throw std::domain_error("boom at t > 0.5");
    zdot[0] = 1.0;
  });
  integ.reset(0.0, Eigen::VectorXd::Zero(1));
  EXPECT_NEAR(integ.advance_to(0.4)[0], 0.4, 1e-9);
  EXPECT_THROW(integ.advance_to(1.0), std::domain_error);
}

TEST(CvodeIntegrator, NonFiniteDerivativeIsAnError) {
  CvodeIntegrator integ(1, [](double, const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> zdot) {
    zdot[0] = NAN;
  });
  integ.reset(0.0, Eigen::VectorXd::Zero(1));
  EXPECT_THROW(integ.advance_to(1.0), std::runtime_error);
}

TEST(CvodeIntegrator, AdamsAndBdfAgreeOnExponentialDecay) {
  for (auto method : {IntegrationMethod::Bdf, IntegrationMethod::Adams}) {
    CvodeIntegrator integ(1, [](double, const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::VectorXd> zdot) {
      zdot[0] = -2.0 * z[0];
    }, IntegratorOptions{method, 1e-11, 1e-13, 100000});
    integ.reset(0.0, Eigen::VectorXd::Ones(1));
    EXPECT_NEAR(integ.advance_to(1.5)[0], std::exp(-3.0), 1e-9);
  }
}

// dopri5 (ARKODE ERKStep) against the closed forms the CVODE methods are held to.
TEST(ErkIntegrator, ExponentialDecayAndRestartsMatchTheClosedForm) {
  ErkIntegrator integ(1, [](double, const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::VectorXd> zdot) {
    zdot[0] = -2.0 * z[0];
  }, IntegratorOptions{IntegrationMethod::Dopri5, 1e-11, 1e-13, 100000});
  integ.reset(0.0, Eigen::VectorXd::Ones(1));
  EXPECT_NEAR(integ.advance_to(1.5)[0], std::exp(-3.0), 1e-10);
  // A restart at an earlier time with another state: the kept step-size history must not carry the old solution.
  integ.reset(0.25, Eigen::VectorXd::Constant(1, 3.0));
  EXPECT_DOUBLE_EQ(integ.time(), 0.25);
  EXPECT_NEAR(integ.advance_to(0.75)[0], 3.0 * std::exp(-1.0), 1e-10);
  EXPECT_DOUBLE_EQ(integ.time(), 0.75);  // stopped at t1 exactly, not past it
}

TEST(ErkIntegrator, RhsExceptionsAndNonFiniteDerivativesComeBackOutOfAdvance) {
  const IntegratorOptions dopri{IntegrationMethod::Dopri5, 1e-10, 1e-12, 100000};
  ErkIntegrator integ(1, [](double t, const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> zdot) {
    zdot[0] = t < 0.45 ? 1.0 : std::nan("");
  }, dopri);
  integ.reset(0.0, Eigen::VectorXd::Zero(1));
  EXPECT_NEAR(integ.advance_to(0.4)[0], 0.4, 1e-12);
  EXPECT_THROW(integ.advance_to(1.0), std::runtime_error);
  ErkIntegrator thrower(1, [](double t, const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> zdot) {
    if (t > 0.5) throw std::domain_error("boom at t > 0.5");
    zdot[0] = 1.0;
  }, dopri);
  thrower.reset(0.0, Eigen::VectorXd::Zero(1));
  EXPECT_THROW(thrower.advance_to(1.0), std::domain_error);
}

TEST(ErkIntegrator, EachClassRefusesTheOthersMethods) {
  const auto rhs = [](double, const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> zdot) { zdot.setZero(); };
  EXPECT_THROW(ErkIntegrator(1, rhs, IntegratorOptions{IntegrationMethod::Adams}), std::invalid_argument);
  EXPECT_THROW(CvodeIntegrator(1, rhs, IntegratorOptions{IntegrationMethod::Dopri5}), std::invalid_argument);
  EXPECT_THROW(ErkIntegrator(1, rhs, IntegratorOptions{IntegrationMethod::Dopri5, 0.0, 1e-12, 10}), std::invalid_argument);
  EXPECT_NE(dynamic_cast<ErkIntegrator*>(make_integrator(2, rhs, {IntegrationMethod::Dopri5}).get()), nullptr);
  EXPECT_NE(dynamic_cast<CvodeIntegrator*>(make_integrator(2, rhs, {IntegrationMethod::Adams}).get()), nullptr);
}

// The sampled-data plant under each method, step after step with a held input that jumps at every sample, against
// the closed form of the scalar plant under a harmonic disturbance (as above, for every method).
class PlantStepperMethods : public ::testing::TestWithParam<IntegrationMethod> {};

TEST_P(PlantStepperMethods, ScalarPlantUnderHarmonicDisturbanceMatchesClosedForm) {
  const double a = -0.7, b = 1.3, c = 2.0, omega = 5.0, h = 0.001;
  PlantStepper stepper(testing::scalar_plant(a, b), IntegratorOptions{GetParam(), 1e-12, 1e-14, 100000});
  const Eigen::MatrixXd W = (Eigen::MatrixXd(2, 2) << 0, omega, -omega, 0).finished();
  const Eigen::MatrixXd V = (Eigen::MatrixXd(1, 2) << c, 0).finished();
  double x = 0.4, x_exact = 0.4;
  const Eigen::Vector2d w0(1.0, 0.0);
  for (int k = 0; k < 2000; ++k) {
    const double t = k * h;
    const double u = (k % 2 == 0 ? 1.0 : -1.0) - 0.2 * x;  // jumps at every sample
    const Eigen::Vector2d wk((Eigen::Matrix2d() << std::cos(omega * t), std::sin(omega * t), -std::sin(omega * t),
                              std::cos(omega * t)).finished() * w0);
    x = stepper.step(t, t + h, Eigen::VectorXd::Constant(1, x), Eigen::VectorXd::Constant(1, u), {W, V, wk})[0];
    x_exact = closed_form(a, b, c, omega, x_exact, u, wk, h);
    ASSERT_NEAR(x, x_exact, 1e-9 * (1.0 + std::abs(x_exact))) << "step " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Each, PlantStepperMethods,
                         ::testing::Values(IntegrationMethod::Bdf, IntegrationMethod::Adams, IntegrationMethod::Dopri5));

}  // namespace
}  // namespace dobcsim::sim
