// gust: a Gauss–Markov (first-order Dryden) gust as a user disturbance source of dobcsim (one class and a
// three-line main; docs/sdk.md). Per input channel i = 1..m, coloured noise from white noise n held over each
// sample interval (band-limited white noise of unit two-sided PSD: n_k ~ N(0, 1/h), independent):
//
//   ż_i = −z_i/τ + σ √(2/τ) n_i,      d_i = z_i                     (PSD of d: 2σ²τ / (1 + ω²τ²))
//
// Over [t_k, t_{k+1}) that is exactly the local exosystem w = [z; n] (q = 2m),
//   W = [[−I/τ, g I], [0, 0]],  V = [I 0],  g = σ √(2/τ),
// so the plant integrates d(t) exactly inside the interval, and the source carries z on with the same solution:
//   z_{k+1} = a z_k + (1 − a) τ g n_k,   a = e^{−h/τ};   stationary Var z_k = 2σ²τ (1 − a) / (h (1 + a)) → σ² as h/τ → 0.
// z_0 = 0. The noise comes from a generator the source owns: mt19937_64 seeded with `seed`, Box–Muller on its 53-bit
// uniforms (the same numbers with every compiler). Parameters (`disturbance.params`): sigma [units of d, ≥ 0],
// tau [s, > 0], seed (integer ≥ 0, default 1).
#include "dobcsim/sdk/main.h"

#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>

namespace {

class Gust final : public dobcsim::sdk::DisturbanceSource {
 public:
  Gust(Eigen::Index m, double h, double sigma, double tau, std::uint64_t seed)
      : m_(m), h_(h), tau_(tau), g_(sigma * std::sqrt(2.0 / tau)), a_(std::exp(-h / tau)), z_(Eigen::VectorXd::Zero(m)),
        rng_(seed) {}

  dobcsim::sdk::DisturbanceSegment segment(std::uint64_t, double) override {
    Eigen::VectorXd n(m_);
    for (Eigen::Index i = 0; i < m_; ++i) n[i] = normal() / std::sqrt(h_);  // n_k ~ N(0, 1/h)
    dobcsim::sdk::DisturbanceSegment s;
    s.W = Eigen::MatrixXd::Zero(2 * m_, 2 * m_);
    s.W.topLeftCorner(m_, m_).diagonal().setConstant(-1.0 / tau_);
    s.W.topRightCorner(m_, m_).diagonal().setConstant(g_);
    s.V = Eigen::MatrixXd::Identity(m_, 2 * m_);
    s.w.resize(2 * m_);
    s.w << z_, n;
    z_ = a_ * z_ + (1.0 - a_) * tau_ * g_ * n;  // z at the next sample, the exact solution over the interval
    return s;
  }

 private:
  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }  // [0, 1), 53 bits
  double normal() {  // Box–Muller; the second variate is kept for the next call
    if (spare_) {
      const double v = *spare_;
      spare_.reset();
      return v;
    }
    const double u1 = 1.0 - uniform(), u2 = uniform();  // u1 ∈ (0, 1]
    const double r = std::sqrt(-2.0 * std::log(u1)), phi = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(phi);
    return r * std::cos(phi);
  }

  Eigen::Index m_;
  double h_, tau_, g_, a_;
  Eigen::VectorXd z_;
  std::mt19937_64 rng_;
  std::optional<double> spare_;
};

dobcsim::sdk::DisturbanceComponent gust() {
  dobcsim::sdk::DisturbanceComponent c;
  c.name = "gust";
  c.description = "Gauss–Markov gust per input: ż = −z/τ + σ √(2/τ) n, d = z (n: white noise held over each sample)";
  c.schema.number("sigma", "units of d", "standard deviation of the gust (continuous-time limit)", {0.0, 1e6})
      .number("tau", "s", "correlation time", {0.0, 1e6, true})
      .integer("seed", "seed of the source's own noise generator", {0, 9.0e15}, 1);
  c.make = [](const dobcsim::sdk::DisturbanceContext& ctx) -> std::unique_ptr<dobcsim::sdk::DisturbanceSource> {
    const auto sizes = ctx.sizes();
    if (sizes.q != 2 * sizes.m) {
      throw std::invalid_argument("the gust's exosystem is [z; n], 2m = " + std::to_string(2 * sizes.m) + " states; the "
                                  "scenario's disturbance.W has q = " + std::to_string(sizes.q));
    }
    const auto& p = ctx.params;
    return std::make_unique<Gust>(sizes.m, ctx.scenario.time.step, p.number("sigma"), p.number("tau"),
                                  static_cast<std::uint64_t>(p.integer("seed")));
  };
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  return dobcsim::sdk::disturbance_main(argc, argv, {gust()}, "gust: a Gauss–Markov gust (first-order Dryden) per input");
}
