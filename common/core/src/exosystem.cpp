#include "dobcsim/model/exosystem.h"

#include "dobcsim/model/plant_model.h"

#include "dobcsim/linalg/linalg.h"

#include <stdexcept>

namespace dobcsim::model {

Exosystem::Exosystem(Eigen::MatrixXd W, Eigen::MatrixXd V) : W_(std::move(W)), V_(std::move(V)) {
  if (W_.rows() != W_.cols() || W_.rows() == 0) throw std::invalid_argument("W must be square and non-empty");
  if (V_.cols() != W_.rows()) throw std::invalid_argument("V must have as many columns as W has rows");
  require_finite(W_, "W");
  require_finite(V_, "V");
}

Eigen::MatrixXd Exosystem::transition(double tau) const { return linalg::expm(W_ * tau); }

Eigen::VectorXd Exosystem::state_after(double tau, const Eigen::Ref<const Eigen::VectorXd>& w0) const {
  return transition(tau) * w0;
}

}  // namespace dobcsim::model
