#pragma once
// Semidefinite programs in LMI form, solved with CSDP (Debian's libsdp, CSDP 6.2):
//
//   minimise cᵀ y   subject to   F_b(y) = F_b0 + Σ_i y_i F_bi ⪰ 0   for every block b.
//
// This is CSDP's dual form (Z = Σ y_i A_i − C ⪰ 0 with A_i = F_i, C = −F_0). CSDP is not thread-safe, prints to
// stdout and can call exit(): calls are serialised by a mutex, stdout is silenced while it runs, and every
// variable is checked to appear in some block before CSDP sees the problem (the exit(206) case). A returned
// solution is only CSDP's claim: callers verify it with Eigen (evaluate_block() gives each F_b(y)).
#include <Eigen/Core>

#include <string>
#include <vector>

namespace dobcsim::design {

struct LmiBlock {
  std::string name;                 ///< for messages, e.g. "LMI (16)"
  Eigen::MatrixXd F0;               ///< symmetric, size×size
  std::vector<Eigen::MatrixXd> Fi;  ///< one symmetric matrix per variable (same size as F0)
};

struct SdpProblem {
  Eigen::Index variables = 0;
  std::vector<LmiBlock> blocks;
  Eigen::VectorXd c;  ///< objective, size = variables (zero: feasibility)
};

enum class SdpStatus { Optimal, Infeasible, Unbounded, Inaccurate, Failed };
std::string to_string(SdpStatus status);

struct SdpResult {
  SdpStatus status = SdpStatus::Failed;
  int solver_code = -1;  ///< CSDP's return code (0 success, 1 primal infeasible, 2 dual infeasible, 3 partial, ...)
  Eigen::VectorXd y;
  double objective = 0.0;
};

/// Throws std::invalid_argument if a block is not symmetric, sizes disagree, or a variable appears in no block.
SdpResult solve_sdp(const SdpProblem& problem);

/// F_b(y) for block b.
Eigen::MatrixXd evaluate_block(const LmiBlock& block, const Eigen::VectorXd& y);

}  // namespace dobcsim::design
