#pragma once
// Gain synthesis and verification with the LMIs of Guo & Chen (2002), solved by CSDP and verified with Eigen.
//
// State feedback K — LMI (16) (Theorem 2; identical to (11) of Theorem 1), with a decay rate α (A0 → A0 + αI):
//   [[sym((A0 + αI)Q1 + B0 R1) + λ² F01 F01ᵀ,  (1/λ) Q1 U1ᵀ],
//    [(1/λ) U1 Q1,                             −I        ]] ≺ 0,   Q1 ≻ 0,   K = R1 Q1⁻¹.
//   λ only rescales Q1 (Q1 = λ² Q̂ gives the same K for every λ > 0), so λ = 1. Well posed: minimise s with
//   [[Q1, R1ᵀ], [R1, s I]] ⪰ 0, i.e. K Q1 Kᵀ ⪯ s I.
// Disturbance observer L — LMI (17) (Theorem 2), with decay rate α (W → W + αI):
//   sym(P2 (W + αI) + R2 B0 V) ≺ 0,   P2 ⪰ I,   L = P2⁻¹ R2;   minimise t with R2ᵀR2 ⪯ t I (‖L‖ ≤ √t).
// Full-order observer L — LMI (12) (Theorem 1) on the augmented system (3), z = [x; w]:
//   A = [[A0, B0V], [0, W]], C = [C0, D0V], F1 = [F01; 0], F2 = F02, Ū1 = [U1 0], Ū2 = [U2 0],
//   [[sym(P2 (A + αI) − R2 C) + λ⁻²(Ū1ᵀŪ1 + Ū2ᵀŪ2),  λ [P2 F1, R2 F2]],
//    [λ [P2 F1, R2 F2]ᵀ,                              −I             ]] ≺ 0,   P2 ⪰ I,   L = P2⁻¹ R2,
//   with a search over λ (it matters here), minimising t with R2ᵀR2 ⪯ t I. The observer is
//   ż̂ = A ẑ + F1 f1(x̂, t) + B u + L (y − ŷ): (12) makes A − LC the error dynamics, so the printed
//   "+ L(ŷ − y)" in (4) must read L(y − ŷ) (the sign of the L F2 term in (6) then flips, which (12) does not see).
//
// Every answer is verified with Eigen — each block's eigenvalues at the solution (the margin), P ≻ 0, and the
// closed-loop eigenvalues against α — and a design that fails throws DesignError naming the LMI and the best
// margin a relaxation reached. The verify_* functions check given gains (for example the paper's).
#include "dobcsim/design/sdp.h"
#include "dobcsim/model/plant_model.h"

#include <Eigen/Core>

#include <limits>
#include <stdexcept>
#include <string>

namespace dobcsim::design {

class DesignError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DesignOptions {
  double alpha = 0.0;          ///< required decay rate [1/s]
  double margin = 1e-6;        ///< strictness: each LMI must hold with λ_min ≥ margin
  double lambda_min = 1e-2;    ///< λ search for (12): log grid over [lambda_min, lambda_max]
  double lambda_max = 1e2;
  int lambda_grid = 13;
};

struct Certificate {
  std::string lmi;                 ///< "(16)", "(17)", "(12)"
  bool holds = false;              ///< every block holds strictly (checked with Eigen)
  SdpStatus status = SdpStatus::Failed;
  int solver_code = -1;
  double margin = -std::numeric_limits<double>::infinity();  ///< min over blocks of λ_min, Eigen
  double lambda = std::numeric_limits<double>::quiet_NaN();
  double bound = std::numeric_limits<double>::quiet_NaN();   ///< s or t at the optimum
  Eigen::MatrixXd P;               ///< Q1⁻¹ (state feedback) or P2 (observers): the Lyapunov matrix
  Eigen::VectorXcd eigenvalues;    ///< of A0 + B0K, W + L B0 V, or A − LC
  double decay_rate = 0.0;         ///< −max Re of those eigenvalues
  std::string message;
  /// What a reviewer can accept as a proof: it holds (checked again in double precision at the solver's point) and
  /// CSDP reports an optimum — "inaccurate" is a partial success, possibly not a feasible point — with the margin
  /// well above CSDP's own tolerances (1e-8). A gain that holds but is not certified still stabilises the nominal
  /// plant (its eigenvalues say so); its LMI is then shown numerically, not proven by the solver.
  static constexpr double kCertifiedMargin = 1e-7;
  bool certified() const { return holds && status == SdpStatus::Optimal && margin >= kCertifiedMargin; }
  /// Why it is not certified ("" when it is).
  std::string not_certified_because() const;
};

struct GainDesign {
  Eigen::MatrixXd gain;  ///< K (m×n) or L (q×n for (17), (n+q)×p for (12))
  Certificate certificate;
};

GainDesign design_state_feedback(const model::PlantModel& plant, const DesignOptions& options = {});
GainDesign design_disturbance_observer(const model::PlantModel& plant, const Eigen::MatrixXd& W, const Eigen::MatrixXd& V,
                                       const DesignOptions& options = {});
GainDesign design_full_order_observer(const model::PlantModel& plant, const Eigen::MatrixXd& W, const Eigen::MatrixXd& V,
                                      const DesignOptions& options = {});

/// Whether LMI (16) admits Q1 ≻ 0 for this K (and decay α): the best margin over Q1 (> 0: it holds).
Certificate verify_state_feedback(const model::PlantModel& plant, const Eigen::MatrixXd& K, double alpha = 0.0);
/// (17) for this L holds iff W + L B0 V + αI is Hurwitz; P2 solves the Lyapunov equation, margin = λ_min of
/// −sym(P2 (W + αI + L B0 V)) for ‖P2‖ normalised to 1.
Certificate verify_disturbance_observer(const model::PlantModel& plant, const Eigen::MatrixXd& W, const Eigen::MatrixXd& V,
                                        const Eigen::MatrixXd& L, double alpha = 0.0);
/// Whether (12) admits P2 ⪰ I for this L (R2 = P2 L), with a λ search: the best margin.
Certificate verify_full_order_observer(const model::PlantModel& plant, const Eigen::MatrixXd& W, const Eigen::MatrixXd& V,
                                       const Eigen::MatrixXd& L, double alpha = 0.0, const DesignOptions& options = {});

/// The composite system (3).
struct Augmented {
  Eigen::MatrixXd A, B, C, F1, F2, U1bar, U2bar;
};
Augmented augment(const model::PlantModel& plant, const Eigen::MatrixXd& W, const Eigen::MatrixXd& V);

/// Observability of (A, C) by the rank of [C; CA; ...; CA^{n−1}] (SVD, relative tolerance 1e-10). `sigma_min`
/// receives the smallest singular value relative to the largest.
bool observable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, double* sigma_min = nullptr);

}  // namespace dobcsim::design
