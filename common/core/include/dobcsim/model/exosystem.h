#pragma once
// The exosystem (2) that generates the disturbance:
//
//   ẇ = W w,   d = V w
//
// w ∈ R^q, d ∈ Rᵐ. Propagated exactly, w(t0 + τ) = e^{Wτ} w(t0), so unbounded outputs (ramps, W with
// eigenvalues at 0 of multiplicity > 1) are represented as exactly as bounded ones (harmonics).
#include <Eigen/Core>

namespace dobcsim::model {

class Exosystem {
 public:
  /// Throws std::invalid_argument if W is not square, V's columns differ from W's size, or an entry is not finite.
  Exosystem(Eigen::MatrixXd W, Eigen::MatrixXd V);

  const Eigen::MatrixXd& W() const { return W_; }
  const Eigen::MatrixXd& V() const { return V_; }
  Eigen::Index states() const { return W_.rows(); }
  Eigen::Index outputs() const { return V_.rows(); }

  /// e^{Wτ} (scaling and squaring with Padé approximants, Eigen's MatrixFunctions).
  Eigen::MatrixXd transition(double tau) const;
  /// w(t0 + τ) = e^{Wτ} w0.
  Eigen::VectorXd state_after(double tau, const Eigen::Ref<const Eigen::VectorXd>& w0) const;
  /// d = V w.
  Eigen::VectorXd output(const Eigen::Ref<const Eigen::VectorXd>& w) const { return V_ * w; }

 private:
  Eigen::MatrixXd W_;
  Eigen::MatrixXd V_;
};

}  // namespace dobcsim::model
