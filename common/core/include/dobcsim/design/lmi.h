#pragma once
// Building SDP data from matrix-valued decision variables. An LMI block is an affine map y ↦ F(y) of the stacked
// variables; affine_block() turns it into exact SDP data by evaluating it at y = 0 and at every unit vector.
#include "dobcsim/design/sdp.h"

#include <Eigen/Core>

#include <functional>
#include <string>

namespace dobcsim::design {

class Variables {
 public:
  struct Symmetric {
    Eigen::Index offset = 0, n = 0;  ///< n(n+1)/2 entries, column by column of the upper triangle
  };
  struct Full {
    Eigen::Index offset = 0, rows = 0, cols = 0;
  };
  struct Scalar {
    Eigen::Index offset = 0;
  };

  Symmetric symmetric(Eigen::Index n);
  Full full(Eigen::Index rows, Eigen::Index cols);
  Scalar scalar();
  Eigen::Index count() const { return count_; }

  static Eigen::MatrixXd value(const Symmetric& v, const Eigen::VectorXd& y);
  static Eigen::MatrixXd value(const Full& v, const Eigen::VectorXd& y);
  static double value(const Scalar& v, const Eigen::VectorXd& y) { return y[v.offset]; }

 private:
  Eigen::Index count_ = 0;
};

using AffineMap = std::function<Eigen::MatrixXd(const Eigen::VectorXd& y)>;

/// The block F(y) ⪰ 0 as SDP data. Throws std::logic_error if F is not affine (checked at a probe point).
LmiBlock affine_block(std::string name, Eigen::Index variables, const AffineMap& F);

/// sym(M) = M + Mᵀ.
inline Eigen::MatrixXd sym(const Eigen::MatrixXd& M) { return M + M.transpose(); }

}  // namespace dobcsim::design
