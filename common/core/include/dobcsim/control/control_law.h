#pragma once
// Static control laws evaluated once per sample.
//
//   DOBC (7), Section 4:  u = −d̂ + K x        (x measured)
//   DOBC (7), Section 3:  u = −d̂ + K x̂        (the caller passes x̂)
//   State feedback:       u = K x              (the Petersen–Hollot robust law, K = K_r)
//
// Inputs: x (or x̂) ∈ Rⁿ, d̂ ∈ Rᵐ. Output: u ∈ Rᵐ.
#include <Eigen/Core>

namespace dobcsim::control {

enum class LawKind { Dobc, StateFeedback };

class ControlLaw {
 public:
  /// K is m×n. Throws std::invalid_argument if K has a non-finite entry.
  ControlLaw(LawKind kind, Eigen::MatrixXd K);

  LawKind kind() const { return kind_; }
  const Eigen::MatrixXd& K() const { return K_; }
  bool needs_estimate() const { return kind_ == LawKind::Dobc; }

  /// u = −d̂ + K x (DOBC) or u = K x; d_hat is ignored for state feedback. Sizes are checked.
  Eigen::VectorXd evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& d_hat) const;
  /// The same into u (resized to m if it is not: no allocation once it is).
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& d_hat,
                Eigen::VectorXd& u) const;

 private:
  LawKind kind_;
  Eigen::MatrixXd K_;
};

}  // namespace dobcsim::control
