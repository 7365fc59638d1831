#pragma once
// Plants shared by the core tests: the paper's A4D example (Section 5) and small closed-form cases.
#include "dobcsim/control/riccati.h"
#include "dobcsim/model/plant_model.h"

#include <Eigen/Core>

#include <numbers>

namespace dobcsim::testing {

inline model::PlantModel a4d_plant() {
  model::PlantModel p;
  p.A0.resize(4, 4);
  p.A0 << -0.0605, 32.37, 0, 32.2, -0.00014, -1.475, 1, 0, -0.0111, -34.72, -2.793, 0, 0, 0, 1, 0;
  p.B0.resize(4, 1);
  p.B0 << 0, -0.1064, -33.8, 0;
  p.F01 = Eigen::MatrixXd::Zero(4, 4);
  p.F01(2, 1) = 50;
  p.f01 = model::NonlinearFunction(
      4, {model::NonlinearTerm{model::TermKind::SinTimeState, 1, 1, 1.0, 10 * std::numbers::pi, 0.0, 1.0}});
  p.U1 = Eigen::MatrixXd::Zero(4, 4);
  p.U1(2, 1) = 1;
  p.C0 = Eigen::MatrixXd::Identity(4, 4);
  p.D0 = Eigen::MatrixXd::Zero(4, 1);
  p.F02 = Eigen::MatrixXd::Zero(4, 0);
  p.U2 = Eigen::MatrixXd::Zero(0, 4);
  return p;
}

inline Eigen::MatrixXd a4d_W() { return (Eigen::MatrixXd(2, 2) << 0, 5, -5, 0).finished(); }
inline Eigen::MatrixXd a4d_V() { return (Eigen::MatrixXd(1, 2) << 25, 0).finished(); }
inline Eigen::MatrixXd a4d_L() { return (Eigen::MatrixXd(2, 4) << 0, 0.1255, 0.0008, 0, 0, 0.6470, -0.0019, 0).finished(); }
inline Eigen::MatrixXd a4d_K() { return (Eigen::MatrixXd(1, 4) << 2.3165, 9.9455, 4.0004, 13.8525).finished(); }

/// The Petersen–Hollot uncertainty of A4D: D = 50 e3, E = e2ᵀ, Q = I.
inline control::RobustDesign a4d_robust_design(double epsilon) {
  control::RobustDesign d;
  d.epsilon = epsilon;
  d.Q = Eigen::MatrixXd::Identity(4, 4);
  d.D = Eigen::MatrixXd::Zero(4, 1);
  d.D(2, 0) = 50;
  d.E = Eigen::MatrixXd::Zero(1, 4);
  d.E(0, 1) = 1;
  return d;
}

/// ẋ = a x + b (u + d): scalar, linear, no nonlinearity.
inline model::PlantModel scalar_plant(double a, double b) {
  model::PlantModel p;
  p.A0 = Eigen::MatrixXd::Constant(1, 1, a);
  p.B0 = Eigen::MatrixXd::Constant(1, 1, b);
  p.F01 = Eigen::MatrixXd::Zero(1, 0);
  p.U1 = Eigen::MatrixXd::Zero(0, 1);
  p.C0 = Eigen::MatrixXd::Identity(1, 1);
  p.D0 = Eigen::MatrixXd::Zero(1, 1);
  p.F02 = Eigen::MatrixXd::Zero(1, 0);
  p.U2 = Eigen::MatrixXd::Zero(0, 1);
  return p;
}

}  // namespace dobcsim::testing
