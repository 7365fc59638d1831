#pragma once
// Section 3 full-order observer (4) of Guo & Chen (2002), on the composite system (3), z = [x; w]:
//
//   ż̂ = A ẑ + F1 f1(x̂, t) + B u + L (y − ŷ),   ŷ = C ẑ + F2 f2(x̂, t)
//   A = [[A0, B0 V], [0, W]],  B = [B0; 0],  C = [C0, D0 V],  F1 = [F01; 0],  F2 = F02;   d̂ = V ŵ
//
// (The printed "+L(ŷ − y)" must read L(y − ŷ): LMI (12) certifies A − LC.) Only y is measured; the DOBC law
// uses u = −d̂ + K x̂.
//
// Sampled-data form, exact for the linear part with u and y held over [t_k, t_k + h) and the nonlinear terms
// evaluated at the sample and held:
//   ẑ_{k+1} = Φ ẑ_k + Γ [u_k; y_k; f01(x̂_k, t_k); f02(x̂_k, t_k)],
//   Φ = e^{(A − LC)h},  Γ = ∫₀ʰ e^{(A − LC)τ} dτ [B, L, F1, −L F2]   (one block exponential, as in (13)).
// Inputs (per sample k): y_k, u_{k−1}. Output: ẑ_k (so x̂_k, ŵ_k, d̂_k), a one-step prediction from data up to k−1.
#include "dobcsim/model/plant_model.h"

#include <Eigen/Core>

namespace dobcsim::estimation {

class FullOrderObserver {
 public:
  /// Throws std::invalid_argument if L is not (n + q)×p or h ≤ 0.
  FullOrderObserver(const model::PlantModel& plant, Eigen::MatrixXd W, Eigen::MatrixXd V, Eigen::MatrixXd L, double h);

  Eigen::Index states() const { return n_; }
  const Eigen::MatrixXd& error_dynamics() const { return M_; }  ///< A − L C
  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& C() const { return C_; }

  Eigen::VectorXd initial_z(const Eigen::Ref<const Eigen::VectorXd>& x_hat0, const Eigen::Ref<const Eigen::VectorXd>& w_hat0) const;
  /// Continuous-time ż̂ of (4).
  Eigen::VectorXd z_dot(double t, const Eigen::Ref<const Eigen::VectorXd>& z, const Eigen::Ref<const Eigen::VectorXd>& u,
                        const Eigen::Ref<const Eigen::VectorXd>& y) const;
  /// ẑ_{k+1} from ẑ_k and u_k, y_k held over [t_k, t_k + h).
  Eigen::VectorXd next_z(double t_k, const Eigen::Ref<const Eigen::VectorXd>& z_k, const Eigen::Ref<const Eigen::VectorXd>& u_k,
                         const Eigen::Ref<const Eigen::VectorXd>& y_k) const;
  /// next_z() into z_next (resized once; must not alias z_k): allocates nothing once sized.
  void next_z(double t_k, const Eigen::Ref<const Eigen::VectorXd>& z_k, const Eigen::Ref<const Eigen::VectorXd>& u_k,
              const Eigen::Ref<const Eigen::VectorXd>& y_k, Eigen::VectorXd& z_next) const;
  const Eigen::MatrixXd& V() const { return V_; }
  /// ẑ_{k+1} open loop, when no y_k came: y_k replaced by its prediction ŷ_k = C ẑ_k + F2 f2(x̂_k, t_k), so that the
  /// innovation is zero and only the model A ẑ + F1 f1 + B u is propagated.
  Eigen::VectorXd predict_z(double t_k, const Eigen::Ref<const Eigen::VectorXd>& z_k, const Eigen::Ref<const Eigen::VectorXd>& u_k) const;
  Eigen::VectorXd x_hat(const Eigen::Ref<const Eigen::VectorXd>& z) const { return z.head(n_); }
  Eigen::VectorXd w_hat(const Eigen::Ref<const Eigen::VectorXd>& z) const { return z.tail(z.size() - n_); }
  Eigen::VectorXd d_hat(const Eigen::Ref<const Eigen::VectorXd>& z) const { return V_ * w_hat(z); }

 private:
  Eigen::VectorXd nonlinear(double t, const Eigen::Ref<const Eigen::VectorXd>& x_hat) const;  // [f01; f02]
  model::PlantModel plant_;
  Eigen::MatrixXd V_, L_, A_, B_, C_, F1_, M_, Phi_, Gamma_;
  Eigen::Index n_;
};

}  // namespace dobcsim::estimation
