#include "dobcsim/design/lmi.h"

#include <stdexcept>

namespace dobcsim::design {

Variables::Symmetric Variables::symmetric(Eigen::Index n) {
  Symmetric v{count_, n};
  count_ += n * (n + 1) / 2;
  return v;
}

Variables::Full Variables::full(Eigen::Index rows, Eigen::Index cols) {
  Full v{count_, rows, cols};
  count_ += rows * cols;
  return v;
}

Variables::Scalar Variables::scalar() { return Scalar{count_++}; }

Eigen::MatrixXd Variables::value(const Symmetric& v, const Eigen::VectorXd& y) {
  Eigen::MatrixXd M(v.n, v.n);
  Eigen::Index k = v.offset;
  for (Eigen::Index c = 0; c < v.n; ++c) {
    for (Eigen::Index r = 0; r <= c; ++r) M(r, c) = M(c, r) = y[k++];
  }
  return M;
}

Eigen::MatrixXd Variables::value(const Full& v, const Eigen::VectorXd& y) {
  Eigen::MatrixXd M(v.rows, v.cols);
  Eigen::Index k = v.offset;
  for (Eigen::Index c = 0; c < v.cols; ++c) {
    for (Eigen::Index r = 0; r < v.rows; ++r) M(r, c) = y[k++];
  }
  return M;
}

LmiBlock affine_block(std::string name, Eigen::Index variables, const AffineMap& F) {
  LmiBlock b;
  b.name = std::move(name);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(variables);
  b.F0 = F(zero);
  b.Fi.reserve(static_cast<std::size_t>(variables));
  Eigen::VectorXd probe = Eigen::VectorXd::Zero(variables);
  for (Eigen::Index i = 0; i < variables; ++i) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(variables);
    e[i] = 1.0;
    b.Fi.push_back(F(e) - b.F0);
    probe[i] = 0.37 + 0.11 * static_cast<double>(i % 7);
  }
  // Affinity check at one point: F(p) = F0 + Σ p_i F_i.
  Eigen::MatrixXd expected = b.F0;
  for (Eigen::Index i = 0; i < variables; ++i) expected += probe[i] * b.Fi[static_cast<std::size_t>(i)];
  if ((F(probe) - expected).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + expected.cwiseAbs().maxCoeff())) {
    throw std::logic_error("LMI block " + b.name + " is not affine in its variables");
  }
  return b;
}

}  // namespace dobcsim::design
