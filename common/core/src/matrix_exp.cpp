// dobcsim::linalg::expm (linalg.h): e^A by Eigen's scaling and squaring, instantiated here once. Eigen only, so the
// DOBC FMU (services/fmu_export) compiles this file too.
#include "dobcsim/linalg/linalg.h"

#include <unsupported/Eigen/MatrixFunctions>

namespace dobcsim::linalg {

Eigen::MatrixXd expm(const Eigen::MatrixXd& A) { return A.exp(); }

}  // namespace dobcsim::linalg
