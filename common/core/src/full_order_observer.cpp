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
  Eigen::VectorXd z_next;
  next_z(t_k, z_k, u_k, y_k, z_next);
  return z_next;
}

void FullOrderObserver::next_z(double t_k, const Eigen::Ref<const Eigen::VectorXd>& z_k, const Eigen::Ref<const Eigen::VectorXd>& u_k,
                               const Eigen::Ref<const Eigen::VectorXd>& y_k, Eigen::VectorXd& z_next) const {
  // ẑ_{k+1} = Φ ẑ_k + Γ ξ_k with ξ_k = [u_k; y_k; f01(x̂_k, t_k); f02(x̂_k, t_k)], Γ taken by its column blocks
  const auto m = plant_.inputs(), p = plant_.outputs(), q1 = plant_.F01.cols(), q2 = plant_.F02.cols();
  if (z_k.size() != Phi_.rows() || u_k.size() != m || y_k.size() != p) {
    throw std::invalid_argument("full-order observer: z, u, y have " + std::to_string(z_k.size()) + ", " +
                                std::to_string(u_k.size()) + ", " + std::to_string(y_k.size()) + " entries, expected " +
                                std::to_string(Phi_.rows()) + ", " + std::to_string(m) + ", " + std::to_string(p));
  }
  const auto x_hat = z_k.head(n_);
  z_next.resize(Phi_.rows());
  z_next.noalias() = Phi_ * z_k;
  z_next.noalias() += Gamma_.leftCols(m) * u_k;
  z_next.noalias() += Gamma_.middleCols(m, p) * y_k;
  plant_.f01.accumulate(t_k, x_hat, Gamma_.middleCols(m + p, q1), z_next);
  plant_.f02.accumulate(t_k, x_hat, Gamma_.rightCols(q2), z_next);
}

Eigen::VectorXd FullOrderObserver::predict_z(double t_k, const Eigen::Ref<const Eigen::VectorXd>& z_k,
                                             const Eigen::Ref<const Eigen::VectorXd>& u_k) const {
  Eigen::VectorXd y_hat = C_ * z_k;
  if (plant_.F02.cols() > 0) y_hat += plant_.F02 * plant_.f02(t_k, z_k.head(n_));
  return next_z(t_k, z_k, u_k, y_hat);
}

}  // namespace dobcsim::estimation
