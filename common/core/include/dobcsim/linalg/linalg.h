#pragma once
// Dense linear algebra behind plain functions: the Eigen decompositions the project uses, each instantiated once
// (common/core/src/linalg.cpp; the matrix exponential in common/core/src/matrix_exp.cpp), so that a caller includes
// <Eigen/Core> only instead of <Eigen/Dense>, <Eigen/Eigenvalues> or <unsupported/Eigen/MatrixFunctions> (each of
// which cost every file that used it tens of seconds of compile time).
//
// Every function runs exactly the Eigen algorithm the callers ran before on the same doubles (the same class, the
// same options, a plain MatrixXd/VectorXd in and out), so results are bit-identical: an out-of-line call changes no
// rounding on x86-64 (no FMA contraction in the baseline ISA, no -ffast-math). Arguments are evaluated into plain
// matrices by the call; where a caller used to pass an expression `X ± Y*Z`, it evaluates Y*Z into a matrix first
// and then X ± that, which is what Eigen did inside the decomposition.
#include <Eigen/Core>

namespace dobcsim::linalg {

/// The eigenvalues λ of a general real square A, det(λI − A) = 0, in the order of Eigen's real Schur form
/// (Eigen::EigenSolver<MatrixXd>(A, /*computeEigenvectors=*/false): Hessenberg reduction, Francis QR).
Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& A);

/// The eigenvalues of the symmetric matrix whose lower triangle is that of S (the strict upper triangle is not
/// read), ascending (Eigen::SelfAdjointEigenSolver<MatrixXd>(S, Eigen::EigenvaluesOnly): tridiagonalisation,
/// implicit symmetric QR).
Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& S);

/// The singular values σ₁ ≥ … ≥ σ_min(m,n) ≥ 0 of a complex m×n matrix M, σᵢ² the eigenvalues of Mᴴ M
/// (Eigen::JacobiSVD<MatrixXcd>(M): column-pivoting QR preconditioner, two-sided Jacobi; no U, V).
Eigen::VectorXd singular_values(const Eigen::MatrixXcd& M);

/// A⁻¹ of a square invertible A (A.inverse(): LU with partial pivoting, P A = L U, then A⁻¹ = U⁻¹ L⁻¹ P).
Eigen::MatrixXd inverse(const Eigen::MatrixXd& A);

/// A⁻¹ of a square A from its LU factorisation with partial pivoting P A = L U (Eigen::PartialPivLU<MatrixXd>),
/// and the diagonal of U in *u_diagonal (so |det A| = Π |U_ii|).
Eigen::MatrixXd lu_inverse(const Eigen::MatrixXd& A, Eigen::VectorXd* u_diagonal);

/// X = A⁻¹ B for a symmetric positive (semi)definite A, from its robust Cholesky factorisation
/// Pᵀ A P = L D Lᵀ (A.ldlt().solve(B); the lower triangle of A is read).
Eigen::MatrixXd ldlt_solve(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

/// x = A⁻¹ b for a square A, by LU with complete pivoting P A Q = L U (A.fullPivLu().solve(b)).
Eigen::VectorXd full_piv_lu_solve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);

/// The least-squares solution X of A X = B (min ‖A X − B‖_F) by Householder QR with column pivoting
/// A P = Q R (Eigen::ColPivHouseholderQR<MatrixXd>), and the numerical rank of A it found (Eigen's default
/// threshold). X is computed whatever the rank; it is the least-squares solution when rank = cols(A).
struct QrSolution {
  Eigen::Index rank = 0;
  Eigen::MatrixXd X;
};
QrSolution col_piv_qr_solve(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

/// The Kronecker product A ⊗ B = [a_ij B] (rows(A)·rows(B) × cols(A)·cols(B); Eigen::kroneckerProduct).
Eigen::MatrixXd kronecker(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

/// e^A = Σₖ Aᵏ/k! of a square A (A.exp() of unsupported/Eigen/MatrixFunctions: scaling and squaring with a Padé
/// approximant of degree 3–13 chosen from ‖A‖₁, Higham 2005). In its own file, matrix_exp.cpp, which needs Eigen
/// only (the DOBC FMU compiles it too: services/fmu_export).
Eigen::MatrixXd expm(const Eigen::MatrixXd& A);

}  // namespace dobcsim::linalg
