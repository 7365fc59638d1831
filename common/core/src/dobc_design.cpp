#include "dobcsim/design/dobc_design.h"

#include "dobcsim/design/lmi.h"
#include "dobcsim/linalg/linalg.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace dobcsim::design {
namespace {
using Mat = Eigen::MatrixXd;
using V = Variables;

Mat I(Eigen::Index n) { return Mat::Identity(n, n); }

Eigen::VectorXcd eig(const Mat& M) { return linalg::eigenvalues(M); }
double decay(const Eigen::VectorXcd& e) { return -e.real().maxCoeff(); }
double lambda_min(const Mat& M) {
  return linalg::symmetric_eigenvalues(0.5 * (M + M.transpose())).minCoeff();
}

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

// The Schur form of (16)/(11) with λ = 1 and K's part R: [[sym(A Q + B R) + F Fᵀ, Q Uᵀ], [U Q, −I]].
Mat lmi16(const Mat& A, const Mat& B, const Mat& F, const Mat& U, const Mat& Q, const Mat& R) {
  const auto n = A.rows(), q1 = F.cols();
  Mat G(n + q1, n + q1);
  G.topLeftCorner(n, n) = sym(A * Q + B * R) + F * F.transpose();
  G.topRightCorner(n, q1) = Q * U.transpose();
  G.bottomLeftCorner(q1, n) = U * Q;
  G.bottomRightCorner(q1, q1) = -I(q1);
  return G;
}

// The Schur form of (12): [[sym(P A − R C) + λ⁻² Ū, λ [P F1, R F2]], [·ᵀ, −I]].
Mat lmi12(const Augmented& s, const Mat& A, const Mat& P, const Mat& R, double lambda) {
  const auto N = A.rows(), q1 = s.F1.cols(), q2 = s.F2.cols();
  const Mat Ubar = s.U1bar.transpose() * s.U1bar + s.U2bar.transpose() * s.U2bar;
  Mat G(N + q1 + q2, N + q1 + q2);
  G.topLeftCorner(N, N) = sym(P * A - R * s.C) + Ubar / (lambda * lambda);
  Mat Fbar(N, q1 + q2);
  Fbar << P * s.F1, R * s.F2;
  G.topRightCorner(N, q1 + q2) = lambda * Fbar;
  G.bottomLeftCorner(q1 + q2, N) = lambda * Fbar.transpose();
  G.bottomRightCorner(q1 + q2, q1 + q2) = -I(q1 + q2);
  return G;
}

// [[t I, Rᵀ], [R, I]] ⪰ 0  ⇔  RᵀR ⪯ t I.
Mat norm_bound(const Mat& R, double t) {
  Mat B(R.cols() + R.rows(), R.cols() + R.rows());
  B << t * I(R.cols()), R.transpose(), R, I(R.rows());
  return B;
}

}  // namespace

Augmented augment(const model::PlantModel& p, const Mat& W, const Mat& Vd) {
  const auto n = p.states(), q = W.rows();
  Augmented s;
  s.A = Mat::Zero(n + q, n + q);
  s.A.topLeftCorner(n, n) = p.A0;
  s.A.topRightCorner(n, q) = p.B0 * Vd;
  s.A.bottomRightCorner(q, q) = W;
  s.B = Mat::Zero(n + q, p.inputs());
  s.B.topRows(n) = p.B0;
  s.C.resize(p.outputs(), n + q);
  s.C << p.C0, p.D0 * Vd;
  s.F1 = Mat::Zero(n + q, p.F01.cols());
  s.F1.topRows(n) = p.F01;
  s.F2 = p.F02;
  s.U1bar = Mat::Zero(p.U1.rows(), n + q);
  s.U1bar.leftCols(n) = p.U1;
  s.U2bar = Mat::Zero(p.U2.rows(), n + q);
  s.U2bar.leftCols(n) = p.U2;
  return s;
}

bool observable(const Mat& A, const Mat& C, double* sigma_min) {
  // PBH: rank [λI − A; C] = n for every eigenvalue λ of A.
  const auto n = A.rows();
  const double scale = std::max(1.0, std::max(A.norm(), C.norm()));
  double worst = std::numeric_limits<double>::infinity();
  for (const auto& l : eig(A)) {
    Eigen::MatrixXcd M(n + C.rows(), n);
    M << l * Eigen::MatrixXcd::Identity(n, n) - A.cast<std::complex<double>>(), C.cast<std::complex<double>>();
    worst = std::min(worst, linalg::singular_values(M).minCoeff() / scale);
  }
  if (sigma_min) *sigma_min = worst;
  return worst > 1e-10;
}

// Scale of an LMI's data, so that margins are relative (A4D's F01 F01ᵀ is 2500: an absolute 1e-6 is noise).
static double scale_of(std::initializer_list<double> norms) {
  double s = 1.0;
  for (double v : norms) s = std::max(s, v);
  return s;
}

GainDesign design_state_feedback(const model::PlantModel& p, const DesignOptions& o) {
  const auto n = p.states(), m = p.inputs(), q1 = p.F01.cols();
  const Mat A = p.A0 + o.alpha * I(n);
  const double scale = scale_of({A.norm(), p.B0.norm(), (p.F01 * p.F01.transpose()).norm()});
  const double mu = 1e-3;  // Q1 ⪰ μ I keeps the optimum off the boundary Q1 → 0 (λ = 1 fixes Q1's scale)
  // Decision variables: Q1, R1 and either the gain bound s (design) or the margin τ (relaxation).
  Variables v;
  const auto Q = v.symmetric(n);
  const auto R = v.full(m, n);
  const auto s = v.scalar();
  const auto k = v.count();
  auto problem = [&](bool relax) {
    SdpProblem prob;
    prob.variables = k;
    prob.blocks.push_back(affine_block("LMI (16)", k, [&, relax](const Eigen::VectorXd& y) {
      const double shift = relax ? V::value(s, y) : o.margin;  // −(16) ⪰ shift · scale · I
      return Mat(-lmi16(A, p.B0, p.F01, p.U1, V::value(Q, y), V::value(R, y)) - shift * scale * I(n + q1));
    }));
    prob.blocks.push_back(affine_block("Q1 > 0", k, [&](const Eigen::VectorXd& y) { return Mat(V::value(Q, y) - mu * I(n)); }));
    if (relax) {
      prob.blocks.push_back(affine_block("bounds", k, [&](const Eigen::VectorXd& y) {
        Mat B = Mat::Zero(n + n + m, n + n + m);
        B.topLeftCorner(n, n) = 1e4 * I(n) - V::value(Q, y);
        B.bottomRightCorner(n + m, n + m) = norm_bound(V::value(R, y), 1e8);
        return B;
      }));
    } else {
      prob.blocks.push_back(affine_block("K Q1 Kᵀ ≤ s", k, [&](const Eigen::VectorXd& y) {
        Mat B(n + m, n + m);
        B << V::value(Q, y), V::value(R, y).transpose(), V::value(R, y), V::value(s, y) * I(m);
        return B;
      }));
    }
    prob.c = Eigen::VectorXd::Zero(k);
    prob.c[s.offset] = relax ? -1.0 : 1.0;
    return prob;
  };
  auto prob = problem(false);
  const auto r = solve_sdp(prob);
  GainDesign out;
  auto& c = out.certificate;
  c.lmi = "(16)";
  c.status = r.status;
  c.solver_code = r.solver_code;
  c.lambda = 1.0;
  if (r.status == SdpStatus::Optimal || r.status == SdpStatus::Inaccurate) {
    const Mat Q1 = V::value(Q, r.y), R1 = V::value(R, r.y);
    c.bound = V::value(s, r.y);
    out.gain = R1 * linalg::inverse(Q1);  // K = R1 Q1⁻¹
    c.P = linalg::inverse(Q1);
    c.margin = std::min(lambda_min(-lmi16(A, p.B0, p.F01, p.U1, Q1, R1)) / scale, lambda_min(Q1));
    c.eigenvalues = eig(p.A0 + p.B0 * out.gain);
    c.decay_rate = decay(c.eigenvalues);
    c.holds = c.margin > 0.0 && out.gain.allFinite() && c.decay_rate > o.alpha;
  }
  if (!c.holds) {
    // The well-posed problem failed: maximise the margin instead. A positive margin still certifies a gain (one
    // that is not norm-minimal, typically near the largest feasible α); otherwise report how far off it is.
    auto relaxed = problem(true);
    const auto rr = solve_sdp(relaxed);
    const double best = rr.status == SdpStatus::Failed ? std::nan("") : V::value(s, rr.y);
    if (best > o.margin) {
      const Mat Q1 = V::value(Q, rr.y), R1 = V::value(R, rr.y);
      out.gain = R1 * linalg::inverse(Q1);
      c.P = linalg::inverse(Q1);
      c.margin = std::min(lambda_min(-lmi16(A, p.B0, p.F01, p.U1, Q1, R1)) / scale, lambda_min(Q1));
      c.eigenvalues = eig(p.A0 + p.B0 * out.gain);
      c.decay_rate = decay(c.eigenvalues);
      c.status = rr.status;
      c.solver_code = rr.solver_code;
      c.bound = (out.gain * Q1 * out.gain.transpose()).maxCoeff();
      c.holds = c.margin > 0.0 && out.gain.allFinite() && c.decay_rate > o.alpha;
      if (c.holds) {
        c.message = "LMI (16) holds with relative margin " + fmt(c.margin) + " (the gain bound could not be minimised so close "
                    "to the largest feasible α; this gain is feasible, not norm-minimal); decay rate " + fmt(c.decay_rate);
        return out;
      }
    }
    throw DesignError("LMI (16) is infeasible for decay rate α = " + fmt(o.alpha) + " (CSDP: " + to_string(r.status) +
                      "); the best margin reachable is " + fmt(best) + " (relative to the LMI's scale " + fmt(scale) +
                      "; > 0 is needed): lower α");
  }
  c.message = "LMI (16) holds with relative margin " + fmt(c.margin) + "; eig(A0 + B0 K) has decay rate " + fmt(c.decay_rate);
  return out;
}

std::string Certificate::not_certified_because() const {
  if (certified()) return {};
  if (!holds) return "the LMI does not hold";
  if (status != SdpStatus::Optimal) {
    return "CSDP reported '" + to_string(status) + "' (code " + std::to_string(solver_code) +
           "), not an optimum: the LMI holds when checked in double precision, but the solver did not prove it";
  }
  return "the margin " + fmt(margin) + " is below " + fmt(kCertifiedMargin) + ", too close to CSDP's tolerance (1e-8)";
}

Certificate verify_state_feedback(const model::PlantModel& p, const Mat& K, double alpha) {
  const auto n = p.states();
  if (K.rows() != p.inputs() || K.cols() != n) throw std::invalid_argument("K must be (inputs)×(states)");
  const Mat Acl = p.A0 + p.B0 * K + alpha * I(n);
  const double scale = scale_of({Acl.norm(), (p.F01 * p.F01.transpose()).norm()});
  Variables v;
  const auto Q = v.symmetric(n);
  const auto tau = v.scalar();
  const auto k = v.count();
  SdpProblem prob;
  prob.variables = k;
  const auto q1 = p.F01.cols();
  // max τ:  −(16)(Q, K Q) ⪰ τ I,  Q ⪰ τ I,  Q ⪯ 10⁴ I   (λ = 1: λ only rescales Q)
  prob.blocks.push_back(affine_block("LMI (16)", k, [&](const Eigen::VectorXd& y) {
    return Mat(-lmi16(Acl, Mat::Zero(n, 0), p.F01, p.U1, V::value(Q, y), Mat::Zero(0, n)) - V::value(tau, y) * scale * I(n + q1));
  }));
  prob.blocks.push_back(affine_block("Q1 > 0", k, [&](const Eigen::VectorXd& y) { return Mat(V::value(Q, y) - V::value(tau, y) * I(n)); }));
  prob.blocks.push_back(affine_block("Q1 bounded", k, [&](const Eigen::VectorXd& y) { return Mat(1e4 * I(n) - V::value(Q, y)); }));
  prob.c = Eigen::VectorXd::Zero(k);
  prob.c[tau.offset] = -1.0;
  const auto r = solve_sdp(prob);
  Certificate c;
  c.lmi = "(16)";
  c.status = r.status;
  c.solver_code = r.solver_code;
  c.lambda = 1.0;
  c.eigenvalues = eig(p.A0 + p.B0 * K);
  c.decay_rate = decay(c.eigenvalues);
  if (r.status != SdpStatus::Failed) {
    const Mat Q1 = V::value(Q, r.y);
    c.P = linalg::inverse(Q1);
    c.margin = std::min(lambda_min(-lmi16(Acl, Mat::Zero(n, 0), p.F01, p.U1, Q1, Mat::Zero(0, n))) / scale, lambda_min(Q1));
  }
  c.holds = c.margin > 0.0 && c.decay_rate > alpha;
  c.message = std::string("LMI (16) ") + (c.holds ? "holds" : "does not hold") + " for this K: best margin " + fmt(c.margin) +
              " over Q1 (needs > 0); eig(A0 + B0 K) decay rate " + fmt(c.decay_rate);
  return c;
}

GainDesign design_disturbance_observer(const model::PlantModel& p, const Mat& W, const Mat& Vd, const DesignOptions& o) {
  const auto n = p.states(), q = W.rows();
  double sv = 0;
  if (!observable(W, p.B0 * Vd, &sv)) {
    throw DesignError("Assumption 2 fails: (W, B0 V) is not observable (PBH margin " + fmt(sv) + "), so no L makes W + L B0 V Hurwitz");
  }
  const Mat Wa = W + o.alpha * I(q);
  const double scale = scale_of({Wa.norm(), (p.B0 * Vd).norm()});
  Variables v;
  const auto P = v.symmetric(q);
  const auto R = v.full(q, n);
  const auto t = v.scalar();
  const auto k = v.count();
  auto problem = [&](bool relax) {
    SdpProblem prob;
    prob.variables = k;
    prob.blocks.push_back(affine_block("LMI (17)", k, [&, relax](const Eigen::VectorXd& y) {
      const double shift = relax ? V::value(t, y) : o.margin;
      return Mat(-sym(V::value(P, y) * Wa + V::value(R, y) * p.B0 * Vd) - shift * scale * I(q));
    }));
    prob.blocks.push_back(affine_block("P2 ⪰ I", k, [&](const Eigen::VectorXd& y) { return Mat(V::value(P, y) - I(q)); }));
    if (relax) {
      prob.blocks.push_back(affine_block("bounds", k, [&](const Eigen::VectorXd& y) {
        Mat B = Mat::Zero(q + n + q, q + n + q);
        B.topLeftCorner(q, q) = 1e4 * I(q) - V::value(P, y);
        B.bottomRightCorner(n + q, n + q) = norm_bound(V::value(R, y), 1e8);
        return B;
      }));
    } else {
      prob.blocks.push_back(affine_block("R2ᵀR2 ⪯ t I", k, [&](const Eigen::VectorXd& y) { return norm_bound(V::value(R, y), V::value(t, y)); }));
    }
    prob.c = Eigen::VectorXd::Zero(k);
    prob.c[t.offset] = relax ? -1.0 : 1.0;
    return prob;
  };
  auto prob = problem(false);
  const auto r = solve_sdp(prob);
  GainDesign out;
  auto& c = out.certificate;
  c.lmi = "(17)";
  c.status = r.status;
  c.solver_code = r.solver_code;
  if (r.status == SdpStatus::Optimal || r.status == SdpStatus::Inaccurate) {
    const Mat P2 = V::value(P, r.y), R2 = V::value(R, r.y);
    c.bound = V::value(t, r.y);
    out.gain = linalg::ldlt_solve(P2, R2);  // L = P2⁻¹ R2
    c.P = P2;
    c.margin = std::min(lambda_min(-sym(P2 * Wa + R2 * p.B0 * Vd)) / scale, lambda_min(P2));
    c.eigenvalues = eig(W + out.gain * p.B0 * Vd);
    c.decay_rate = decay(c.eigenvalues);
    c.holds = c.margin > 0.0 && out.gain.allFinite() && c.decay_rate > o.alpha;
  }
  if (!c.holds) {
    auto relaxed = problem(true);
    const auto rr = solve_sdp(relaxed);
    const double best = rr.status == SdpStatus::Failed ? std::nan("") : V::value(t, rr.y);
    throw DesignError("LMI (17) is infeasible for decay rate α = " + fmt(o.alpha) + " (CSDP: " + to_string(r.status) +
                      "); the best margin reachable is " + fmt(best) + " (relative; > 0 is needed)");
  }
  c.message = "LMI (17) holds with relative margin " + fmt(c.margin) + "; eig(W + L B0 V) has decay rate " + fmt(c.decay_rate);
  return out;
}

Certificate verify_disturbance_observer(const model::PlantModel& p, const Mat& W, const Mat& Vd, const Mat& L, double alpha) {
  const auto q = W.rows();
  if (L.rows() != q || L.cols() != p.states()) throw std::invalid_argument("L must be (rows of W)×(states)");
  Certificate c;
  c.lmi = "(17)";
  const Mat M = W + L * p.B0 * Vd;
  c.eigenvalues = eig(M);
  c.decay_rate = decay(c.eigenvalues);
  c.status = SdpStatus::Optimal;
  c.solver_code = 0;
  const Mat Ma = M + alpha * I(q);
  if (decay(eig(Ma)) > 0.0) {
    // (17) holds iff M + αI is Hurwitz; P2 from the Lyapunov equation Maᵀ P2 + P2 Ma = −I (Kronecker form).
    const Mat MaT = Ma.transpose();
    const Mat K = linalg::kronecker(I(q), MaT) + linalg::kronecker(MaT, I(q));
    const Eigen::VectorXd vecP = linalg::full_piv_lu_solve(K, -Eigen::Map<const Eigen::VectorXd>(I(q).data(), q * q));
    Mat P2 = Eigen::Map<const Mat>(vecP.data(), q, q);
    P2 = 0.5 * (P2 + P2.transpose()).eval();
    const double scale = linalg::symmetric_eigenvalues(P2).maxCoeff();
    c.P = P2 / scale;
    c.margin = std::min(lambda_min(-sym(c.P * Ma)), lambda_min(c.P));
  } else {
    c.margin = decay(eig(Ma));  // ≤ 0: M + αI has an eigenvalue with Re ≥ 0
  }
  c.holds = c.margin > 0.0;
  c.message = std::string("LMI (17) ") + (c.holds ? "holds" : "does not hold") + " for this L: W + L B0 V has decay rate " +
              fmt(c.decay_rate) + " (needs > α = " + fmt(alpha) + ")";
  return c;
}

namespace {
struct FullOrderSolve {
  SdpResult r;
  Mat P2, R2;
  double bound = std::numeric_limits<double>::infinity();
  double margin = -std::numeric_limits<double>::infinity();
  bool holds = false;
};

FullOrderSolve solve_lmi12(const Augmented& s, const Mat& Aa, double lambda, double margin) {
  const auto N = s.A.rows(), p = s.C.rows(), q12 = s.F1.cols() + s.F2.cols();
  const double scale = std::max(1.0, Aa.norm() + s.C.norm());
  Variables v;
  const auto P = v.symmetric(N);
  const auto R = v.full(N, p);
  const auto t = v.scalar();
  const auto k = v.count();
  SdpProblem prob;
  prob.variables = k;
  prob.blocks.push_back(affine_block("LMI (12)", k, [&](const Eigen::VectorXd& y) {
    return Mat(-lmi12(s, Aa, V::value(P, y), V::value(R, y), lambda) - margin * scale * I(N + q12));
  }));
  prob.blocks.push_back(affine_block("P2 ⪰ I", k, [&](const Eigen::VectorXd& y) { return Mat(V::value(P, y) - I(N)); }));
  prob.blocks.push_back(affine_block("R2ᵀR2 ⪯ t I", k, [&](const Eigen::VectorXd& y) { return norm_bound(V::value(R, y), V::value(t, y)); }));
  prob.c = Eigen::VectorXd::Zero(k);
  prob.c[t.offset] = 1.0;
  FullOrderSolve f;
  f.r = solve_sdp(prob);
  if (f.r.status == SdpStatus::Optimal || f.r.status == SdpStatus::Inaccurate) {
    f.P2 = V::value(P, f.r.y);
    f.R2 = V::value(R, f.r.y);
    f.bound = V::value(t, f.r.y);
    f.margin = std::min(lambda_min(-lmi12(s, Aa, f.P2, f.R2, lambda)) / scale, lambda_min(f.P2));
    f.holds = f.margin > 0.0 && f.P2.allFinite() && f.R2.allFinite();
  }
  return f;
}

std::vector<double> log_grid(double lo, double hi, int n) {
  std::vector<double> g;
  for (int i = 0; i < n; ++i) g.push_back(lo * std::pow(hi / lo, n > 1 ? static_cast<double>(i) / (n - 1) : 0.0));
  return g;
}
}  // namespace

GainDesign design_full_order_observer(const model::PlantModel& p, const Mat& W, const Mat& Vd, const DesignOptions& o) {
  const auto s = augment(p, W, Vd);
  double sv = 0;
  if (!observable(s.A, s.C, &sv)) {
    throw DesignError("Assumption 2 fails: (A, C) of the composite system (3) is not observable (PBH margin " + fmt(sv) +
                      "): the measured outputs cannot reveal both x and w");
  }
  if (!observable(W, p.B0 * Vd, &sv)) throw DesignError("Assumption 2 fails: (W, B0 V) is not observable");
  const Mat Aa = s.A + o.alpha * I(s.A.rows());
  FullOrderSolve best;
  double best_lambda = std::numeric_limits<double>::quiet_NaN();
  double best_margin_seen = -std::numeric_limits<double>::infinity();
  for (double lambda : log_grid(o.lambda_min, o.lambda_max, o.lambda_grid)) {
    auto f = solve_lmi12(s, Aa, lambda, o.margin);
    best_margin_seen = std::max(best_margin_seen, f.margin);
    if (f.holds && f.bound < best.bound) {
      best = f;
      best_lambda = lambda;
    }
  }
  if (!best.holds) {
    throw DesignError("LMI (12) is infeasible for decay rate α = " + fmt(o.alpha) + " at every λ in [" + fmt(o.lambda_min) +
                      ", " + fmt(o.lambda_max) + "] (best margin " + fmt(best_margin_seen) + "; a margin > 0 is needed)");
  }
  // Golden-section refinement of log λ around the best grid point, minimising the gain bound.
  const double step = std::pow(o.lambda_max / o.lambda_min, 1.0 / std::max(1, o.lambda_grid - 1));
  double a = std::log(best_lambda / step), b = std::log(best_lambda * step);
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int it = 0; it < 12; ++it) {
    const double x1 = b - g * (b - a), x2 = a + g * (b - a);
    const auto f1 = solve_lmi12(s, Aa, std::exp(x1), o.margin), f2 = solve_lmi12(s, Aa, std::exp(x2), o.margin);
    const double inf = std::numeric_limits<double>::infinity();
    const double v1 = f1.holds ? f1.bound : inf, v2 = f2.holds ? f2.bound : inf;
    if (v1 < best.bound) { best = f1; best_lambda = std::exp(x1); }
    if (v2 < best.bound) { best = f2; best_lambda = std::exp(x2); }
    (v1 < v2 ? b : a) = v1 < v2 ? x2 : x1;
  }
  GainDesign out;
  out.gain = linalg::ldlt_solve(best.P2, best.R2);  // L = P2⁻¹ R2
  auto& c = out.certificate;
  c.lmi = "(12)";
  c.status = best.r.status;
  c.solver_code = best.r.solver_code;
  c.lambda = best_lambda;
  c.bound = best.bound;
  c.P = best.P2;
  c.margin = best.margin;
  c.eigenvalues = eig(s.A - out.gain * s.C);
  c.decay_rate = decay(c.eigenvalues);
  c.holds = best.holds && c.decay_rate > o.alpha;
  if (!c.holds) throw DesignError("LMI (12): the solution does not meet the decay rate α = " + fmt(o.alpha));
  c.message = "LMI (12) holds with margin " + fmt(c.margin) + " at λ = " + fmt(best_lambda) + "; eig(A − L C) decay rate " +
              fmt(c.decay_rate);
  return out;
}

Certificate verify_full_order_observer(const model::PlantModel& p, const Mat& W, const Mat& Vd, const Mat& L, double alpha,
                                       const DesignOptions& o) {
  const auto s = augment(p, W, Vd);
  const auto N = s.A.rows(), q12 = s.F1.cols() + s.F2.cols();
  if (L.rows() != N || L.cols() != s.C.rows()) throw std::invalid_argument("L must be (states + rows of W)×(outputs)");
  const Mat Aa = s.A + alpha * I(N);
  Certificate c;
  c.lmi = "(12)";
  c.eigenvalues = eig(s.A - L * s.C);
  c.decay_rate = decay(c.eigenvalues);
  for (double lambda : log_grid(o.lambda_min, o.lambda_max, o.lambda_grid)) {
    Variables v;
    const auto P = v.symmetric(N);
    const auto tau = v.scalar();
    const auto k = v.count();
    SdpProblem prob;
    prob.variables = k;
    prob.blocks.push_back(affine_block("LMI (12)", k, [&](const Eigen::VectorXd& y) {
      const Mat P2 = V::value(P, y);
      return Mat(-lmi12(s, Aa, P2, P2 * L, lambda) - V::value(tau, y) * I(N + q12));
    }));
    prob.blocks.push_back(affine_block("P2 ⪰ I", k, [&](const Eigen::VectorXd& y) { return Mat(V::value(P, y) - I(N)); }));
    prob.blocks.push_back(affine_block("P2 bounded", k, [&](const Eigen::VectorXd& y) { return Mat(1e6 * I(N) - V::value(P, y)); }));
    prob.c = Eigen::VectorXd::Zero(k);
    prob.c[tau.offset] = -1.0;
    const auto r = solve_sdp(prob);
    if (r.status == SdpStatus::Failed) continue;
    const Mat P2 = V::value(P, r.y);
    const double m = std::min(lambda_min(-lmi12(s, Aa, P2, P2 * L, lambda)), lambda_min(P2));
    if (m > c.margin) {
      c.margin = m;
      c.lambda = lambda;
      c.P = P2;
      c.status = r.status;
      c.solver_code = r.solver_code;
    }
  }
  c.holds = c.margin > 0.0 && c.decay_rate > alpha;
  c.message = std::string("LMI (12) ") + (c.holds ? "holds" : "does not hold") + " for this L: best margin " + fmt(c.margin) +
              " (λ = " + fmt(c.lambda) + "); eig(A − L C) decay rate " + fmt(c.decay_rate);
  return c;
}

}  // namespace dobcsim::design
