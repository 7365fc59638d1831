#include "dobcsim/estimation/zoh.h"

#include "dobcsim/linalg/linalg.h"

namespace dobcsim::estimation {

ZohMatrices zoh_discretize(const Eigen::MatrixXd& M, const Eigen::MatrixXd& G, double h) {
  const auto n = M.rows(), cols = G.cols();
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(n + cols, n + cols);
  block.topLeftCorner(n, n) = M * h;
  block.topRightCorner(n, cols) = G * h;
  const Eigen::MatrixXd e = linalg::expm(block);
  return {e.topLeftCorner(n, n), e.topRightCorner(n, cols)};
}

}  // namespace dobcsim::estimation
