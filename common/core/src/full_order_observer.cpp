#include "dobcsim/estimation/full_order_observer.h"

#include "dobcsim/estimation/zoh.h"

#include <stdexcept>

namespace dobcsim::estimation {

FullOrderObserver::FullOrderObserver(const model::PlantModel& plant, Eigen::MatrixXd W, Eigen::MatrixXd V, Eigen::MatrixXd L,
                                     double h)
    : plant_(plant), V_(std::move(V)), L_(std::move(L)), n_(plant.states()) {
  const auto n = n_, q = W.rows(), m = plant_.inputs(), p = plant_.outputs();
  const auto q1 = plant_.F01.cols(), q2 = plant_.F02.cols();
  if (W.cols() != q || V_.rows() != m || V_.cols() != q) throw std::invalid_argument("full-order observer: W, V do not fit");
  if (L_.rows() != n + q || L_.cols() != p) {
    throw std::invalid_argument("full-order observer: L is " + std::to_string(L_.rows()) + "×" + std::to_string(L_.cols()) +
                                ", expected " + std::to_string(n + q) + "×" + std::to_string(p) + " (states + rows of W) × outputs");
  }
  if (!(h > 0.0)) throw std::invalid_argument("full-order observer: the sample step must be > 0");
  model::require_finite(L_, "L");
  // Composite system (3)
  A_ = Eigen::MatrixXd::Zero(n + q, n + q);
  A_.topLeftCorner(n, n) = plant_.A0;
  A_.topRightCorner(n, q) = plant_.B0 * V_;
  A_.bottomRightCorner(q, q) = W;
  B_ = Eigen::MatrixXd::Zero(n + q, m);
  B_.topRows(n) = plant_.B0;
  C_.resize(p, n + q);
  C_ << plant_.C0, plant_.D0 * V_;
  F1_ = Eigen::MatrixXd::Zero(n + q, q1);
  F1_.topRows(n) = plant_.F01;
  M_ = A_ - L_ * C_;
  // ż̂ = (A − LC) ẑ + G ξ,  ξ = [u; y; f01; f02],  G = [B, L, F1, −L F2]
  Eigen::MatrixXd G(n + q, m + p + q1 + q2);
  G << B_, L_, F1_, -L_ * plant_.F02;
  auto zoh = zoh_discretize(M_, G, h);
  Phi_ = std::move(zoh.Phi);
  Gamma_ = std::move(zoh.Gamma);
}

Eigen::VectorXd FullOrderObserver::initial_z(const Eigen::Ref<const Eigen::VectorXd>& x_hat0,
                                             const Eigen::Ref<const Eigen::VectorXd>& w_hat0) const {
  Eigen::VectorXd z(x_hat0.size() + w_hat0.size());
  z << x_hat0, w_hat0;
  return z;
}

Eigen::VectorXd FullOrderObserver::nonlinear(double t, const Eigen::Ref<const Eigen::VectorXd>& x_hat) const {
  const auto q1 = plant_.F01.cols(), q2 = plant_.F02.cols();
  Eigen::VectorXd f(q1 + q2);
  if (q1 > 0) f.head(q1) = plant_.f01(t, x_hat);
  if (q2 > 0) f.tail(q2) = plant_.f02(t, x_hat);
  return f;
}

Eigen::VectorXd FullOrderObserver::z_dot(double t, const Eigen::Ref<const Eigen::VectorXd>& z, const Eigen::Ref<const Eigen::VectorXd>& u,
                                         const Eigen::Ref<const Eigen::VectorXd>& y) const {
  const auto x_hat = z.head(n_);
  Eigen::VectorXd y_hat = C_ * z;  // ŷ = C ẑ + F2 f2(x̂, t)
  if (plant_.F02.cols() > 0) y_hat += plant_.F02 * plant_.f02(t, x_hat);
  Eigen::VectorXd zd = A_ * z + B_ * u + L_ * (y - y_hat);  // ż̂ = A ẑ + F1 f1 + B u + L (y − ŷ)
  if (plant_.F01.cols() > 0) zd += F1_ * plant_.f01(t, x_hat);
  return zd;
}

Eigen::VectorXd FullOrderObserver::next_z(double t_k, const Eigen::Ref<const Eigen::VectorXd>& z_k,
                                          const Eigen::Ref<const Eigen::VectorXd>& u_k, const Eigen::Ref<const Eigen::VectorXd>& y_k) const {
  Eigen::VectorXd xi(Gamma_.cols());
  xi << u_k, y_k, nonlinear(t_k, z_k.head(n_));
  return Phi_ * z_k + Gamma_ * xi;  // ẑ_{k+1} = Φ ẑ_k + Γ ξ_k
}

Eigen::VectorXd FullOrderObserver::predict_z(double t_k, const Eigen::Ref<const Eigen::VectorXd>& z_k,
                                             const Eigen::Ref<const Eigen::VectorXd>& u_k) const {
  Eigen::VectorXd y_hat = C_ * z_k;
  if (plant_.F02.cols() > 0) y_hat += plant_.F02 * plant_.f02(t_k, z_k.head(n_));
  return next_z(t_k, z_k, u_k, y_hat);
}

}  // namespace dobcsim::estimation
