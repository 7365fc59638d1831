#pragma once
// Named, parameterised nonlinearities f(x, t) ∈ R^q of the paper's model class (1).
//
// f is a sum of terms; each term adds to one component f_i (1-based in scenario files, 0-based here):
//   sin_time_state : f_i += a · sin(ω t + φ) · x_j      (the A4D uncertainty of Section 5)
//   state          : f_i += a · x_j
//   sin_state      : f_i += a · sin(x_j)
//   tanh_state     : f_i += a · tanh(x_j)
//   saturation     : f_i += a · clamp(x_j, −ℓ, ℓ)        (ℓ > 0)
//   random_time_state : f_i += a · F(t) · x_j, F piecewise constant: F(t) = F_m on [mΔ, (m+1)Δ), the F_m
//                    independent and uniform on [−1, 1], drawn from (seed, m) alone (a counter-based generator:
//                    the same seed gives the same F on every process and run). The paper's |F(t)| ≤ 1 uncertainty
//                    as a seeded realisation; Δ > 0 [s] (a multiple of h keeps the switches on step boundaries).
// Every kind satisfies f(0, t) = 0 and |Δf_i| ≤ |a| |Δx_j| per term, as Assumption 1 needs; whether a
// given weight U bounds ‖f(x1,t) − f(x2,t)‖ ≤ ‖U (x1 − x2)‖ is checked by lipschitz_violation().
// Units: t [s], ω [rad/s], φ [rad]; a carries the units of f_i / x_j.
#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dobcsim::model {

enum class TermKind { SinTimeState, State, SinState, TanhState, Saturation, RandomTimeState };

std::string_view to_string(TermKind kind);
/// Parses a kind name as written in scenario files; std::nullopt if unknown.
std::optional<TermKind> term_kind_from_string(std::string_view name);
/// All kind names, for error messages.
std::string term_kind_names();

struct NonlinearTerm {
  TermKind kind = TermKind::State;
  int component = 0;       ///< i, 0-based index into f
  int state = 0;           ///< j, 0-based index into x
  double amplitude = 1.0;  ///< a
  double omega = 0.0;      ///< ω [rad/s] (sin_time_state only)
  double phase = 0.0;      ///< φ [rad]   (sin_time_state only)
  double limit = 1.0;      ///< ℓ         (saturation only)
  double period = 0.1;     ///< Δ [s]     (random_time_state only)
  std::uint64_t seed = 1;  ///< seed of F  (random_time_state only)
};

/// F_m of a random_time_state term: uniform on [−1, 1], a pure function of (seed, m) (splitmix64 of both).
double random_level(std::uint64_t seed, std::int64_t m);

/// f(x, t) = Σ terms; dimension q fixed at construction. An empty term list is f ≡ 0.
class NonlinearFunction {
 public:
  NonlinearFunction() = default;
  /// Throws std::invalid_argument if a term's component is outside [0, q) or a parameter is invalid;
  /// state indices are checked against n by check_state_dimension().
  NonlinearFunction(int q, std::vector<NonlinearTerm> terms);

  int dimension() const { return q_; }
  const std::vector<NonlinearTerm>& terms() const { return terms_; }
  bool empty() const { return terms_.empty(); }
  /// Throws std::invalid_argument if a term reads x_j with j ≥ n.
  void check_state_dimension(int n) const;

  /// out = f(x, t); out must have size q.
  void evaluate(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> out) const;
  Eigen::VectorXd operator()(double t, const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// out += F f(x, t), term by term (F has q columns): no temporary, so it allocates nothing.
  void accumulate(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::MatrixXd>& F,
                  Eigen::Ref<Eigen::VectorXd> out) const;

 private:
  int q_ = 0;
  std::vector<NonlinearTerm> terms_;
};

/// A witness that U does not bound f: ‖f(x1,t) − f(x2,t)‖ > ‖U(x1 − x2)‖.
struct LipschitzViolation {
  Eigen::VectorXd x1, x2;
  double t = 0.0;
  double lhs = 0.0;  ///< ‖f(x1,t) − f(x2,t)‖
  double rhs = 0.0;  ///< ‖U (x1 − x2)‖
};

/// Samples `samples` pairs (x1, x2, t) from a generator seeded with `seed` (x in [−scale, scale]^n,
/// t in [0, t_max]) and returns the first violation of Assumption 1's bound, if any (relative slack 1e-12).
std::optional<LipschitzViolation> lipschitz_violation(const NonlinearFunction& f, const Eigen::MatrixXd& U,
                                                      int samples = 2000, unsigned seed = 1, double scale = 10.0,
                                                      double t_max = 10.0);

}  // namespace dobcsim::model
