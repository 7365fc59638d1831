#pragma once
// Section 4 disturbance observer (13) of Guo & Chen (2002), for a plant whose full state x is measured:
//
//   v̇ = (W + L B0 V)(v − L x) + L (A0 x + B0 u + F01 f01(x, t))
//   ŵ = v − L x,   d̂ = V ŵ
//
// Against plant (1) and exosystem (2) the estimation error e_w = w − ŵ obeys (14): ė_w = (W + L B0 V) e_w,
// whatever u and x do; L is chosen so that M = W + L B0 V is Hurwitz (LMI (17)).
//
// Sampled-data form. With the inputs ξ = [x; u; f01(x,t)] held over [t_k, t_k + h) (zero-order hold),
// v̇ = M v + G ξ with G = [L A0 − M L,  L B0,  L F01] is integrated exactly:
//   v_{k+1} = Φ v_k + Γ ξ_k,   Φ = e^{Mh},   Γ = ∫₀ʰ e^{Mτ} dτ · G,
// both read off one block exponential exp([[M, G], [0, 0]] h) = [[Φ, Γ], [0, I]] (Van Loan, 1978).
// Forward Euler (Φ = I + hM, Γ = hG) is kept only to show, in a test, why it is not good enough.
//
// Inputs (per sample k): x_k (state), u_{k−1} (the control held over the previous interval).
// Outputs (per sample k): ŵ_k, d̂_k. The object is const; the caller owns v.
#include "dobcsim/model/plant_model.h"

#include <Eigen/Core>

namespace dobcsim::estimation {

enum class Discretization { ZeroOrderHold, ForwardEuler };

class DisturbanceObserver {
 public:
  /// Throws std::invalid_argument if L is not q×n (q = rows of W), or W, V do not fit B0, or h ≤ 0.
  DisturbanceObserver(const model::PlantModel& plant, Eigen::MatrixXd W, Eigen::MatrixXd V, Eigen::MatrixXd L,
                      double h, Discretization discretization = Discretization::ZeroOrderHold);

  const Eigen::MatrixXd& L() const { return L_; }
  const Eigen::MatrixXd& V() const { return V_; }
  /// M = W + L B0 V, the error dynamics matrix of (14).
  const Eigen::MatrixXd& error_dynamics() const { return M_; }
  const Eigen::MatrixXd& Phi() const { return Phi_; }
  const Eigen::MatrixXd& Gamma() const { return Gamma_; }
  double step() const { return h_; }

  /// v₀ such that ŵ₀ = v₀ − L x₀ is the given initial estimate.
  Eigen::VectorXd initial_v(const Eigen::Ref<const Eigen::VectorXd>& x0,
                            const Eigen::Ref<const Eigen::VectorXd>& w_hat0) const;
  /// Continuous-time v̇ of (13).
  Eigen::VectorXd v_dot(double t, const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& u) const;
  /// v_{k+1} from v_k and the inputs held over [t_k, t_k + h).
  Eigen::VectorXd next_v(double t_k, const Eigen::Ref<const Eigen::VectorXd>& v_k,
                         const Eigen::Ref<const Eigen::VectorXd>& x_k, const Eigen::Ref<const Eigen::VectorXd>& u_k) const;
  /// next_v() into v_next (resized once; must not alias v_k): allocates nothing once sized.
  void next_v(double t_k, const Eigen::Ref<const Eigen::VectorXd>& v_k, const Eigen::Ref<const Eigen::VectorXd>& x_k,
              const Eigen::Ref<const Eigen::VectorXd>& u_k, Eigen::VectorXd& v_next) const;
  /// ŵ = v − L x.
  Eigen::VectorXd w_hat(const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& x) const {
    return v - L_ * x;
  }
  /// ŵ_{k+1} = e^{Wh} ŵ_k: the exosystem model run open loop over one step (no measurement came).
  Eigen::VectorXd predict_w(const Eigen::Ref<const Eigen::VectorXd>& w_hat) const { return W_step_ * w_hat; }
  /// d̂ = V ŵ.
  Eigen::VectorXd d_hat(const Eigen::Ref<const Eigen::VectorXd>& w_hat) const { return V_ * w_hat; }

 private:
  model::PlantModel plant_;
  Eigen::MatrixXd W_, V_, L_, M_, G_, Phi_, Gamma_, W_step_;  // W_step_ = e^{Wh}
  double h_;
};

}  // namespace dobcsim::estimation
