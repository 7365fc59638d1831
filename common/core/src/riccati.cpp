#include "dobcsim/control/riccati.h"

#include "dobcsim/linalg/linalg.h"
#include "dobcsim/model/plant_model.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace dobcsim::control {
namespace {

void require_square(const Eigen::Ref<const Eigen::MatrixXd>& M, Eigen::Index n, const char* what) {
  if (M.rows() != n || M.cols() != n) {
    std::ostringstream os;
    os << what << " is " << M.rows() << "×" << M.cols() << ", expected " << n << "×" << n;
    throw std::invalid_argument(os.str());
  }
}

double max_real(const Eigen::VectorXcd& eigs) {
  double m = -std::numeric_limits<double>::infinity();
  for (const auto& l : eigs) m = std::max(m, l.real());
  return m;
}

std::string format_eigs(const Eigen::VectorXcd& eigs) {
  std::ostringstream os;
  os.precision(6);
  for (Eigen::Index i = 0; i < eigs.size(); ++i) {
    if (i > 0) os << ", ";
    os << eigs[i].real() << (eigs[i].imag() >= 0 ? "+" : "") << eigs[i].imag() << "j";
  }
  return os.str();
}

// sign(H) by the scaled Newton iteration Z ← ½(Z/c + c Z⁻¹), c = |det Z|^{1/N}.
Eigen::MatrixXd matrix_sign(const Eigen::MatrixXd& H, int max_iterations, int& iterations) {
  const auto N = static_cast<double>(H.rows());
  Eigen::MatrixXd Z = H;
  bool scaling = true;
  for (iterations = 1; iterations <= max_iterations; ++iterations) {
    Eigen::VectorXd U_diagonal;
    const Eigen::MatrixXd Z_inverse = linalg::lu_inverse(Z, &U_diagonal);  // P Z = L U
    double log_det = 0.0;
    for (Eigen::Index i = 0; i < U_diagonal.size(); ++i) log_det += std::log(std::abs(U_diagonal(i)));
    if (!std::isfinite(log_det)) throw RiccatiError("the sign iteration met a singular matrix (an eigenvalue of the Hamiltonian on the imaginary axis)");
    const double c = scaling ? std::exp(log_det / N) : 1.0;
    Eigen::MatrixXd next = 0.5 * (Z / c + c * Z_inverse);
    const double change = (next - Z).lpNorm<1>() / std::max(1.0, next.lpNorm<1>());
    Z = std::move(next);
    if (!Z.allFinite()) throw RiccatiError("the sign iteration diverged");
    if (change < 1e-3) scaling = false;  // quadratic convergence from here on; scaling would only perturb it
    if (change < 1e-14) return Z;
  }
  throw RiccatiError("the sign iteration did not converge in " + std::to_string(max_iterations) + " iterations");
}

}  // namespace

CareResult solve_care(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& G,
                      const Eigen::Ref<const Eigen::MatrixXd>& Q, const CareOptions& options) {
  const auto n = A.rows();
  require_square(A, n, "A");
  require_square(G, n, "G");
  require_square(Q, n, "Q");
  model::require_finite(A, "A");
  model::require_finite(G, "G");
  model::require_finite(Q, "Q");
  if ((G - G.transpose()).norm() > 1e-12 * std::max(1.0, G.norm())) throw std::invalid_argument("G is not symmetric");
  if ((Q - Q.transpose()).norm() > 1e-12 * std::max(1.0, Q.norm())) throw std::invalid_argument("Q is not symmetric");

  // H = [[A, −G], [−Q, −Aᵀ]]
  Eigen::MatrixXd H(2 * n, 2 * n);
  H << A, -G, -Q, -A.transpose();

  CareResult result;
  const Eigen::VectorXcd h_eigs = linalg::eigenvalues(H);
  result.min_hamiltonian_real = std::numeric_limits<double>::infinity();
  for (const auto& l : h_eigs) result.min_hamiltonian_real = std::min(result.min_hamiltonian_real, std::abs(l.real()));
  if (result.min_hamiltonian_real <= options.axis_tolerance * std::max(1.0, H.norm())) {
    std::ostringstream os;
    os << "the Hamiltonian has eigenvalues on the imaginary axis (min |Re λ| = " << result.min_hamiltonian_real
       << "): no stabilising solution";
    throw RiccatiError(os.str());
  }

  const Eigen::MatrixXd S = matrix_sign(H, options.max_iterations, result.sign_iterations);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  // (S + I) [I; P] = 0  ⇒  [S12; S22 + I] P = −[S11 + I; S21]
  Eigen::MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  lhs << S.topRightCorner(n, n), S.bottomRightCorner(n, n) + I;
  rhs << -(S.topLeftCorner(n, n) + I), -S.bottomLeftCorner(n, n);
  auto qr = linalg::col_piv_qr_solve(lhs, rhs);
  if (qr.rank < n) throw RiccatiError("the stable invariant subspace is not a graph [I; P]: no stabilising solution");
  Eigen::MatrixXd P = std::move(qr.X);
  P = 0.5 * (P + P.transpose()).eval();
  if (!P.allFinite()) throw RiccatiError("the computed P is not finite");

  const Eigen::MatrixXd residual = A.transpose() * P + P * A - P * G * P + Q;
  const double scale = Q.norm() + 2.0 * A.norm() * P.norm() + G.norm() * P.squaredNorm();
  result.relative_residual = residual.norm() / std::max(1.0, scale);
  // A − G P, formed as Eigen formed it inside EigenSolver (the product into a temporary, then the difference).
  const Eigen::MatrixXd GP = G * P;
  result.closed_loop_eigenvalues = linalg::eigenvalues(A - GP);
  if (!(result.relative_residual <= options.residual_tolerance)) {
    std::ostringstream os;
    os << "the Riccati residual is " << result.relative_residual << " (accepted ≤ " << options.residual_tolerance << ")";
    throw RiccatiError(os.str());
  }
  if (!(max_real(result.closed_loop_eigenvalues) < 0.0)) {
    throw RiccatiError("A − G P is not Hurwitz: eigenvalues " + format_eigs(result.closed_loop_eigenvalues));
  }
  result.P = std::move(P);
  return result;
}

RobustGainResult petersen_hollot_gain(const Eigen::Ref<const Eigen::MatrixXd>& A0,
                                      const Eigen::Ref<const Eigen::MatrixXd>& B0, const RobustDesign& design) {
  const auto n = A0.rows();
  require_square(A0, n, "A0");
  require_square(design.Q, n, "Q");
  if (B0.rows() != n) throw std::invalid_argument("B0 must have as many rows as A0");
  if (design.D.rows() != n) throw std::invalid_argument("D must have as many rows as A0");
  if (design.E.cols() != n) throw std::invalid_argument("E must have as many columns as A0 has rows");
  if (!(design.epsilon > 0.0) || !std::isfinite(design.epsilon)) throw std::invalid_argument("ε must be finite and > 0");
  model::require_finite(design.D, "D");
  model::require_finite(design.E, "E");
  if (linalg::symmetric_eigenvalues(design.Q).minCoeff() <= 0.0) {
    throw std::invalid_argument("Q must be symmetric positive definite");
  }

  const double eps = design.epsilon;
  // A0ᵀP + PA0 − P(B0B0ᵀ/ε − DDᵀ)P + EᵀE + εQ = 0
  const Eigen::MatrixXd G = B0 * B0.transpose() / eps - design.D * design.D.transpose();
  const Eigen::MatrixXd Qc = design.E.transpose() * design.E + eps * design.Q;
  CareResult care;
  try {
    care = solve_care(A0, G, Qc);
  } catch (const RiccatiError& e) {
    std::ostringstream os;
    os << "Petersen–Hollot Riccati equation with ε = " << eps << ": " << e.what();
    throw RiccatiError(os.str());
  }
  RobustGainResult out;
  out.epsilon = eps;
  out.P = care.P;
  out.relative_residual = care.relative_residual;
  out.min_eigenvalue_P = linalg::symmetric_eigenvalues(out.P).minCoeff();
  std::ostringstream os;
  os << "Petersen–Hollot Riccati equation with ε = " << eps << ": ";
  if (!(out.min_eigenvalue_P > 0.0)) {
    os << "the stabilising solution is not positive definite (λ_min(P) = " << out.min_eigenvalue_P << ")";
    throw RiccatiError(os.str());
  }
  out.K = -(0.5 / eps) * B0.transpose() * out.P;  // K_r = −(1/(2ε)) B0ᵀ P
  const Eigen::MatrixXd BK = B0 * out.K;  // as in A − G P above
  out.closed_loop_eigenvalues = linalg::eigenvalues(A0 + BK);
  if (!(max_real(out.closed_loop_eigenvalues) < 0.0)) {
    os << "A0 + B0 K_r is not Hurwitz: eigenvalues " << format_eigs(out.closed_loop_eigenvalues);
    throw RiccatiError(os.str());
  }
  return out;
}

EpsilonRange petersen_hollot_epsilon_range(const Eigen::Ref<const Eigen::MatrixXd>& A0,
                                           const Eigen::Ref<const Eigen::MatrixXd>& B0, const RobustDesign& design,
                                           double eps_lo, double eps_hi) {
  auto solvable = [&](double eps) {
    RobustDesign d = design;
    d.epsilon = eps;
    try {
      petersen_hollot_gain(A0, B0, d);
      return true;
    } catch (const RiccatiError&) {
      return false;
    }
  };
  EpsilonRange range;
  constexpr int kGrid = 91;
  const double ratio = std::pow(eps_hi / eps_lo, 1.0 / (kGrid - 1));
  double last_ok = 0.0;
  double eps = eps_lo;
  for (int i = 0; i < kGrid; ++i, eps *= ratio) {
    const bool ok = solvable(eps);
    if (ok && !range.found) {
      range.found = true;
      range.lo = eps;
    }
    if (ok) last_ok = eps;
    if (!ok && range.found) break;
  }
  if (!range.found) return range;
  if (last_ok >= eps_hi / ratio * (1 + 1e-12) || eps > eps_hi) {
    range.hi = last_ok;
    return range;
  }
  double good = last_ok;
  double bad = eps;
  while ((bad - good) > 1e-6 * good) {
    const double mid = 0.5 * (good + bad);
    (solvable(mid) ? good : bad) = mid;
  }
  range.hi = good;
  return range;
}

}  // namespace dobcsim::control
