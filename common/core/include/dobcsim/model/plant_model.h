#pragma once
// The plant of Guo & Chen (2002), model class (1):
//
//   ẋ = A0 x + F01 f01(x, t) + B0 (u + d)
//   y = C0 x + F02 f02(x, t) + D0 d
//
// x ∈ Rⁿ state, u ∈ Rᵐ control, d ∈ Rᵐ disturbance (u and d enter through the same B0), y ∈ Rᵖ output.
// f01: Rⁿ×R → R^q1 and f02: Rⁿ×R → R^q2 are NonlinearFunctions with Lipschitz weights U1 (q1×n), U2 (q2×n)
// (Assumption 1: ‖f0i(x1,t) − f0i(x2,t)‖ ≤ ‖Ui (x1 − x2)‖). The model is const and pure: no state, no I/O.
#include "dobcsim/model/nonlinear_term.h"

#include <Eigen/Core>

namespace dobcsim::model {

struct PlantModel {
  Eigen::MatrixXd A0;   ///< n×n
  Eigen::MatrixXd B0;   ///< n×m
  Eigen::MatrixXd F01;  ///< n×q1
  NonlinearFunction f01;
  Eigen::MatrixXd U1;   ///< q1×n
  Eigen::MatrixXd C0;   ///< p×n
  Eigen::MatrixXd D0;   ///< p×m
  Eigen::MatrixXd F02;  ///< p×q2
  NonlinearFunction f02;
  Eigen::MatrixXd U2;   ///< q2×n

  Eigen::Index states() const { return A0.rows(); }
  Eigen::Index inputs() const { return B0.cols(); }
  Eigen::Index outputs() const { return C0.rows(); }

  /// Throws std::invalid_argument naming the first matrix whose size disagrees with A0, B0 or the
  /// nonlinearities, or the first non-finite entry.
  void validate() const;

  /// xdot = A0 x + F01 f01(x,t) + B0 (u + d). Sizes: x n, u m, d m, xdot n (not checked: hot path).
  void derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                  const Eigen::Ref<const Eigen::VectorXd>& d, Eigen::Ref<Eigen::VectorXd> xdot) const;
  Eigen::VectorXd derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& u,
                             const Eigen::Ref<const Eigen::VectorXd>& d) const;

  /// y = C0 x + F02 f02(x,t) + D0 d.
  Eigen::VectorXd output(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& d) const;
  /// The same into y (size p, not checked): allocates nothing.
  void output(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& d,
              Eigen::Ref<Eigen::VectorXd> y) const;
};

/// Throws std::invalid_argument("<what> has a non-finite entry (r,c) = value") if any entry is NaN or ±inf.
void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& m, const char* what);

}  // namespace dobcsim::model
