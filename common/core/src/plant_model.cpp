#include "dobcsim/model/plant_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dobcsim::model {
namespace {
void require_size(const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols, const char* what,
                  const char* why) {
  if (m.rows() != rows || m.cols() != cols) {
    std::ostringstream os;
    os << what << " is " << m.rows() << "×" << m.cols() << ", expected " << rows << "×" << cols << " (" << why << ")";
    throw std::invalid_argument(os.str());
  }
}
}  // namespace

void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& m, const char* what) {
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      if (!std::isfinite(m(r, c))) {
        std::ostringstream os;
        os << what << " has a non-finite entry (" << r + 1 << "," << c + 1 << ") = " << m(r, c);
        throw std::invalid_argument(os.str());
      }
    }
  }
}

void PlantModel::validate() const {
  const auto n = A0.rows();
  const auto m = B0.cols();
  const auto p = C0.rows();
  if (n == 0) throw std::invalid_argument("A0 is empty");
  require_size(A0, n, n, "A0", "A0 must be square");
  require_size(B0, n, m, "B0", "rows of A0");
  if (m == 0) throw std::invalid_argument("B0 has no columns: the plant has no input");
  require_size(F01, n, f01.dimension(), "F01", "rows of A0 × dimension of f01");
  require_size(U1, f01.dimension(), n, "U1", "dimension of f01 × states");
  require_size(C0, p, n, "C0", "columns = states");
  require_size(D0, p, m, "D0", "rows of C0 × columns of B0");
  require_size(F02, p, f02.dimension(), "F02", "rows of C0 × dimension of f02");
  require_size(U2, f02.dimension(), n, "U2", "dimension of f02 × states");
  f01.check_state_dimension(static_cast<int>(n));
  f02.check_state_dimension(static_cast<int>(n));
  require_finite(A0, "A0");
  require_finite(B0, "B0");
  require_finite(F01, "F01");
  require_finite(U1, "U1");
  require_finite(C0, "C0");
  require_finite(D0, "D0");
  require_finite(F02, "F02");
  require_finite(U2, "U2");
}

namespace {
constexpr Eigen::Index kScratch = 32;
using Scratch = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kScratch, 1>;  // on the stack
}  // namespace

void PlantModel::derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                            const Eigen::Ref<const Eigen::VectorXd>& u, const Eigen::Ref<const Eigen::VectorXd>& d,
                            Eigen::Ref<Eigen::VectorXd> xdot) const {
  // ẋ = A0 x + B0 (u + d) + F01 f01(x, t). CVODE calls this tens of times per step: for plants of up to kScratch
  // inputs and terms, u + d and f01 go to scratch vectors on the stack, and nothing is allocated.
  xdot.noalias() = A0 * x;
  if (u.size() <= kScratch) {
    Scratch ud = u + d;
    xdot.noalias() += B0 * ud;
  } else {
    xdot.noalias() += B0 * (u + d);
  }
  if (f01.empty()) return;
  if (f01.dimension() <= kScratch) {
    Scratch f(f01.dimension());
    f01.evaluate(t, x, f);
    xdot.noalias() += F01 * f;
  } else {
    xdot.noalias() += F01 * f01(t, x);
  }
}

Eigen::VectorXd PlantModel::derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                       const Eigen::Ref<const Eigen::VectorXd>& u,
                                       const Eigen::Ref<const Eigen::VectorXd>& d) const {
  Eigen::VectorXd xdot(states());
  derivative(t, x, u, d, xdot);
  return xdot;
}

Eigen::VectorXd PlantModel::output(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                   const Eigen::Ref<const Eigen::VectorXd>& d) const {
  Eigen::VectorXd y(outputs());
  output(t, x, d, y);
  return y;
}

void PlantModel::output(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& d,
                        Eigen::Ref<Eigen::VectorXd> y) const {
  // y = C0 x + F02 f02(x, t) + D0 d
  y.noalias() = C0 * x;
  y.noalias() += D0 * d;
  f02.accumulate(t, x, F02, y);
}

}  // namespace dobcsim::model
