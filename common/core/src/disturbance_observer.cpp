#include "dobcsim/estimation/disturbance_observer.h"

#include "dobcsim/linalg/linalg.h"

#include "dobcsim/estimation/zoh.h"

#include <stdexcept>

namespace dobcsim::estimation {

DisturbanceObserver::DisturbanceObserver(const model::PlantModel& plant, Eigen::MatrixXd W, Eigen::MatrixXd V,
                                         Eigen::MatrixXd L, double h, Discretization discretization)
    : plant_(plant), W_(std::move(W)), V_(std::move(V)), L_(std::move(L)), h_(h) {
  const auto n = plant_.states();
  const auto m = plant_.inputs();
  const auto q = W_.rows();
  const auto q1 = plant_.f01.dimension();
  if (W_.cols() != q || q == 0) throw std::invalid_argument("observer: W must be square and non-empty");
  if (V_.rows() != m || V_.cols() != q) throw std::invalid_argument("observer: V must be (columns of B0)×(rows of W)");
  if (L_.rows() != q || L_.cols() != n) {
    throw std::invalid_argument("observer: L is " + std::to_string(L_.rows()) + "×" + std::to_string(L_.cols()) +
                                ", expected " + std::to_string(q) + "×" + std::to_string(n) +
                                " (rows of W × states)");
  }
  if (!(h_ > 0.0)) throw std::invalid_argument("observer: the sample step must be > 0");
  model::require_finite(L_, "L");

  // M = W + L B0 V;  v̇ = M v + G ξ,  ξ = [x; u; f01],  G = [L A0 − M L,  L B0,  L F01]
  M_ = W_ + L_ * plant_.B0 * V_;
  W_step_ = linalg::expm(W_ * h_);
  G_.resize(q, n + m + q1);
  G_ << L_ * plant_.A0 - M_ * L_, L_ * plant_.B0, L_ * plant_.F01;

  if (discretization == Discretization::ZeroOrderHold) {
    auto zoh = zoh_discretize(M_, G_, h_);
    Phi_ = std::move(zoh.Phi);
    Gamma_ = std::move(zoh.Gamma);
  } else {
    Phi_ = Eigen::MatrixXd::Identity(q, q) + h_ * M_;
    Gamma_ = h_ * G_;
  }
}

Eigen::VectorXd DisturbanceObserver::initial_v(const Eigen::Ref<const Eigen::VectorXd>& x0,
                                               const Eigen::Ref<const Eigen::VectorXd>& w_hat0) const {
  return w_hat0 + L_ * x0;
}

Eigen::VectorXd DisturbanceObserver::v_dot(double t, const Eigen::Ref<const Eigen::VectorXd>& v,
                                           const Eigen::Ref<const Eigen::VectorXd>& x,
                                           const Eigen::Ref<const Eigen::VectorXd>& u) const {
  // v̇ = (W + L B0 V)(v − L x) + L (A0 x + B0 u + F01 f01(x, t))
  Eigen::VectorXd drift = plant_.A0 * x + plant_.B0 * u;
  if (!plant_.f01.empty()) drift += plant_.F01 * plant_.f01(t, x);
  return M_ * (v - L_ * x) + L_ * drift;
}

Eigen::VectorXd DisturbanceObserver::next_v(double t_k, const Eigen::Ref<const Eigen::VectorXd>& v_k,
                                            const Eigen::Ref<const Eigen::VectorXd>& x_k,
                                            const Eigen::Ref<const Eigen::VectorXd>& u_k) const {
  Eigen::VectorXd v_next;
  next_v(t_k, v_k, x_k, u_k, v_next);
  return v_next;
}

void DisturbanceObserver::next_v(double t_k, const Eigen::Ref<const Eigen::VectorXd>& v_k,
                                 const Eigen::Ref<const Eigen::VectorXd>& x_k, const Eigen::Ref<const Eigen::VectorXd>& u_k,
                                 Eigen::VectorXd& v_next) const {
  const auto n = plant_.states();
  const auto m = plant_.inputs();
  if (v_k.size() != Phi_.rows() || x_k.size() != n || u_k.size() != m) {
    throw std::invalid_argument("disturbance observer: v, x, u have " + std::to_string(v_k.size()) + ", " +
                                std::to_string(x_k.size()) + ", " + std::to_string(u_k.size()) + " entries, expected " +
                                std::to_string(Phi_.rows()) + ", " + std::to_string(n) + ", " + std::to_string(m));
  }
  // v_{k+1} = Φ v_k + Γ ξ_k with ξ_k = [x_k; u_k; f01(x_k, t_k)], Γ taken by its column blocks (no ξ is formed)
  v_next.resize(Phi_.rows());
  v_next.noalias() = Phi_ * v_k;
  v_next.noalias() += Gamma_.leftCols(n) * x_k;
  v_next.noalias() += Gamma_.middleCols(n, m) * u_k;
  plant_.f01.accumulate(t_k, x_k, Gamma_.rightCols(plant_.f01.dimension()), v_next);
}

}  // namespace dobcsim::estimation
