// The dense decompositions of dobcsim::linalg (linalg.h states each one's maths), instantiated here once.
#include "dobcsim/linalg/linalg.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/KroneckerProduct>

namespace dobcsim::linalg {

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& A) { return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues(); }

Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& S) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S, Eigen::EigenvaluesOnly).eigenvalues();
}

Eigen::VectorXd singular_values(const Eigen::MatrixXcd& M) { return Eigen::JacobiSVD<Eigen::MatrixXcd>(M).singularValues(); }

Eigen::MatrixXd inverse(const Eigen::MatrixXd& A) { return A.inverse(); }

Eigen::MatrixXd lu_inverse(const Eigen::MatrixXd& A, Eigen::VectorXd* u_diagonal) {
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A);
  if (u_diagonal) *u_diagonal = lu.matrixLU().diagonal();
  return lu.inverse();
}

Eigen::MatrixXd ldlt_solve(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) { return A.ldlt().solve(B); }

Eigen::VectorXd full_piv_lu_solve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) { return A.fullPivLu().solve(b); }

QrSolution col_piv_qr_solve(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  return {qr.rank(), qr.solve(B)};
}

Eigen::MatrixXd kronecker(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) { return Eigen::kroneckerProduct(A, B); }

}  // namespace dobcsim::linalg
