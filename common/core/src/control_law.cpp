#include "dobcsim/control/control_law.h"

#include "dobcsim/model/plant_model.h"

#include <stdexcept>

namespace dobcsim::control {

ControlLaw::ControlLaw(LawKind kind, Eigen::MatrixXd K) : kind_(kind), K_(std::move(K)) {
  if (K_.size() == 0) throw std::invalid_argument("control law: K is empty");
  model::require_finite(K_, "K");
}

Eigen::VectorXd ControlLaw::evaluate(const Eigen::Ref<const Eigen::VectorXd>& x,
                                     const Eigen::Ref<const Eigen::VectorXd>& d_hat) const {
  Eigen::VectorXd u;
  evaluate(x, d_hat, u);
  return u;
}

void ControlLaw::evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& d_hat,
                          Eigen::VectorXd& u) const {
  if (x.size() != K_.cols()) throw std::invalid_argument("control law: x has the wrong size");
  u.resize(K_.rows());
  u.noalias() = K_ * x;  // u = K x
  if (kind_ == LawKind::StateFeedback) return;
  if (d_hat.size() != K_.rows()) throw std::invalid_argument("control law: d̂ has the wrong size");
  u -= d_hat;  // u = −d̂ + K x
}

}  // namespace dobcsim::control
