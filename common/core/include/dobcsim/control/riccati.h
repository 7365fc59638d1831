#pragma once
// Continuous algebraic Riccati equations with an indefinite quadratic term, and the Petersen–Hollot (1986)
// robust state-feedback gain built on one.
//
//   CARE:  Aᵀ P + P A − P G P + Q = 0,  G = Gᵀ (possibly indefinite), Q = Qᵀ;
//          the stabilising solution has A − G P Hurwitz. Hamiltonian H = [[A, −G], [−Q, −Aᵀ]].
//   Petersen–Hollot:  A0ᵀP + PA0 − P(B0B0ᵀ/ε − DDᵀ)P + EᵀE + εQ = 0,   K_r = −(1/(2ε)) B0ᵀ P,
//          for the uncertain plant ẋ = (A0 + D F(t) E) x + B0 u, ‖F(t)‖ ≤ 1. For A4D, D = 50·e3, E = e2ᵀ.
//
// Solver: the matrix sign function of H (Newton iteration with determinant scaling), then P from
// [S12; S22 + I] P = −[S11 + I; S21] (Roberts 1980) by least squares. Every solution is verified before it is
// returned — relative residual, symmetry, P > 0 when required, A − G P and A0 + B0 K_r Hurwitz — and a
// RiccatiError names the check that failed. Nothing here is iterative in time or depends on a clock.
#include <Eigen/Core>

#include <stdexcept>
#include <string>

namespace dobcsim::control {

class RiccatiError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CareResult {
  Eigen::MatrixXd P;
  double relative_residual = 0.0;      ///< ‖AᵀP + PA − PGP + Q‖_F / max(1, ‖Q‖_F)
  double min_hamiltonian_real = 0.0;   ///< min |Re λ(H)|, distance of H's spectrum from the imaginary axis
  Eigen::VectorXcd closed_loop_eigenvalues;  ///< λ(A − G P)
  int sign_iterations = 0;
};

struct CareOptions {
  double residual_tolerance = 1e-8;  ///< accepted relative residual
  double axis_tolerance = 1e-9;      ///< |Re λ(H)| below this · max(1, ‖H‖) counts as on the imaginary axis
  int max_iterations = 100;
};

/// Stabilising solution of Aᵀ P + P A − P G P + Q = 0. Throws std::invalid_argument on bad sizes or
/// non-finite data, RiccatiError if no stabilising solution exists or the solution fails a check.
CareResult solve_care(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& G,
                      const Eigen::Ref<const Eigen::MatrixXd>& Q, const CareOptions& options = {});

struct RobustGainResult {
  Eigen::MatrixXd K;                   ///< K_r = −(1/(2ε)) B0ᵀ P, m×n
  Eigen::MatrixXd P;                   ///< P = Pᵀ > 0
  double epsilon = 0.0;
  double relative_residual = 0.0;
  double min_eigenvalue_P = 0.0;
  Eigen::VectorXcd closed_loop_eigenvalues;  ///< λ(A0 + B0 K_r), all with negative real part
};

struct RobustDesign {
  double epsilon = 0.1;  ///< ε > 0
  Eigen::MatrixXd Q;     ///< n×n, Q = Qᵀ > 0
  Eigen::MatrixXd D;     ///< n×r uncertainty input
  Eigen::MatrixXd E;     ///< s×n uncertainty output
};

/// The Petersen–Hollot gain. Throws RiccatiError (with the reason and the ε given) if the Riccati equation has
/// no stabilising positive-definite solution for this ε, std::invalid_argument on sizes or non-finite data.
RobustGainResult petersen_hollot_gain(const Eigen::Ref<const Eigen::MatrixXd>& A0,
                                      const Eigen::Ref<const Eigen::MatrixXd>& B0, const RobustDesign& design);

/// The interval (0, ε_max) of ε for which petersen_hollot_gain succeeds, found by scanning ε on a logarithmic
/// grid in [eps_lo, eps_hi] and bisecting the first failure to a relative width of 1e-6. `found` is false if no
/// grid point succeeds.
struct EpsilonRange {
  bool found = false;
  double lo = 0.0;  ///< smallest ε of the grid that succeeded
  double hi = 0.0;  ///< largest ε known to succeed (the boundary, to 1e-6 relative)
};
EpsilonRange petersen_hollot_epsilon_range(const Eigen::Ref<const Eigen::MatrixXd>& A0,
                                           const Eigen::Ref<const Eigen::MatrixXd>& B0, const RobustDesign& design,
                                           double eps_lo = 1e-6, double eps_hi = 1e3);

}  // namespace dobcsim::control
