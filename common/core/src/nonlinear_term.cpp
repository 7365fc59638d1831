#include "dobcsim/model/nonlinear_term.h"

#include "dobcsim/util/counter_random.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>

namespace dobcsim::model {
namespace {
constexpr std::array<std::pair<TermKind, std::string_view>, 6> kKindNames{{
    {TermKind::SinTimeState, "sin_time_state"},
    {TermKind::State, "state"},
    {TermKind::SinState, "sin_state"},
    {TermKind::TanhState, "tanh_state"},
    {TermKind::Saturation, "saturation"},
    {TermKind::RandomTimeState, "random_time_state"},
}};

double term_value(const NonlinearTerm& term, double t, double xj) {
  switch (term.kind) {
    case TermKind::SinTimeState: return term.amplitude * std::sin(term.omega * t + term.phase) * xj;
    case TermKind::State: return term.amplitude * xj;
    case TermKind::SinState: return term.amplitude * std::sin(xj);
    case TermKind::TanhState: return term.amplitude * std::tanh(xj);
    case TermKind::Saturation: return term.amplitude * std::clamp(xj, -term.limit, term.limit);
    case TermKind::RandomTimeState:
      return term.amplitude * random_level(term.seed, static_cast<std::int64_t>(std::floor(t / term.period))) * xj;
  }
  return 0.0;
}
}  // namespace

double random_level(std::uint64_t seed, std::int64_t m) {
  const std::uint64_t bits = util::draw_bits(seed, {static_cast<std::uint64_t>(m)});
  // The top 53 bits as a double in [0, 1), mapped to [−1, 1).
  return 2.0 * static_cast<double>(bits >> 11) * 0x1.0p-53 - 1.0;
}

std::string_view to_string(TermKind kind) {
  for (const auto& [k, name] : kKindNames) {
    if (k == kind) return name;
  }
  return "unknown";
}

std::optional<TermKind> term_kind_from_string(std::string_view name) {
  for (const auto& [k, n] : kKindNames) {
    if (n == name) return k;
  }
  return std::nullopt;
}

std::string term_kind_names() {
  std::string out;
  for (const auto& [k, name] : kKindNames) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

NonlinearFunction::NonlinearFunction(int q, std::vector<NonlinearTerm> terms) : q_(q), terms_(std::move(terms)) {
  if (q_ < 0) throw std::invalid_argument("nonlinearity dimension must be non-negative");
  for (const auto& term : terms_) {
    if (term.component < 0 || term.component >= q_) {
      throw std::invalid_argument("term '" + std::string(to_string(term.kind)) + "' writes component " +
                                  std::to_string(term.component + 1) + " but f has " + std::to_string(q_) +
                                  " components");
    }
    if (term.state < 0) throw std::invalid_argument("term state index must be ≥ 1");
    if (!std::isfinite(term.amplitude) || !std::isfinite(term.omega) || !std::isfinite(term.phase) ||
        !std::isfinite(term.limit)) {
      throw std::invalid_argument("term '" + std::string(to_string(term.kind)) + "' has a non-finite parameter");
    }
    if (term.kind == TermKind::Saturation && !(term.limit > 0.0)) {
      throw std::invalid_argument("saturation limit must be > 0");
    }
    if (term.kind == TermKind::RandomTimeState && !(term.period > 0.0 && std::isfinite(term.period))) {
      throw std::invalid_argument("random_time_state period must be > 0 and finite");
    }
  }
}

void NonlinearFunction::check_state_dimension(int n) const {
  for (const auto& term : terms_) {
    if (term.state >= n) {
      throw std::invalid_argument("term '" + std::string(to_string(term.kind)) + "' reads x" +
                                  std::to_string(term.state + 1) + " but the state has " + std::to_string(n) +
                                  " components");
    }
  }
}

void NonlinearFunction::evaluate(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                 Eigen::Ref<Eigen::VectorXd> out) const {
  out.setZero();
  for (const auto& term : terms_) out[term.component] += term_value(term, t, x[term.state]);
}

void NonlinearFunction::accumulate(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                   const Eigen::Ref<const Eigen::MatrixXd>& F, Eigen::Ref<Eigen::VectorXd> out) const {
  for (const auto& term : terms_) out += F.col(term.component) * term_value(term, t, x[term.state]);
}

Eigen::VectorXd NonlinearFunction::operator()(double t, const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::VectorXd out(q_);
  evaluate(t, x, out);
  return out;
}

std::optional<LipschitzViolation> lipschitz_violation(const NonlinearFunction& f, const Eigen::MatrixXd& U,
                                                      int samples, unsigned seed, double scale, double t_max) {
  if (f.empty()) return std::nullopt;
  const auto n = U.cols();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> xs(-scale, scale);
  std::uniform_real_distribution<double> ts(0.0, t_max);
  Eigen::VectorXd x1(n), x2(n);
  for (int s = 0; s < samples; ++s) {
    for (Eigen::Index i = 0; i < n; ++i) {
      x1[i] = xs(rng);
      // Half the pairs are close together so that local slopes are probed, not only secants.
      x2[i] = (s % 2 == 0) ? xs(rng) : x1[i] + 1e-3 * xs(rng);
    }
    const double t = ts(rng);
    const double lhs = (f(t, x1) - f(t, x2)).norm();
    const double rhs = (U * (x1 - x2)).norm();
    if (lhs > rhs * (1.0 + 1e-12) + 1e-300) return LipschitzViolation{x1, x2, t, lhs, rhs};
  }
  return std::nullopt;
}

}  // namespace dobcsim::model
