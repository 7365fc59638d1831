#pragma once
// Exact discretisation of ż = M z + G ξ for ξ held over a step of length h (zero-order hold), from one block
// exponential (Van Loan, 1978):  exp([[M, G], [0, 0]] h) = [[Φ, Γ], [0, I]],  Φ = e^{Mh},  Γ = ∫₀ʰ e^{Mτ}dτ G,
// so z_{k+1} = Φ z_k + Γ ξ_k exactly.
#include <Eigen/Core>

namespace dobcsim::estimation {

struct ZohMatrices {
  Eigen::MatrixXd Phi;
  Eigen::MatrixXd Gamma;
};

ZohMatrices zoh_discretize(const Eigen::MatrixXd& M, const Eigen::MatrixXd& G, double h);

}  // namespace dobcsim::estimation
