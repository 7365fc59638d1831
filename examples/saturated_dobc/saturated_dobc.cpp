// saturated-dobc: the paper's DOBC (7) with an input limit and anti-windup of the disturbance compensation, as a
// user component of dobcsim (one class and a three-line main; docs/sdk.md).
//
//   u_c,k = K x_k − c_k                      the DOBC law with the compensation c_k in place of d̂_k
//   u_k   = sat(u_c,k),  |u_k,i| ≤ u_max     the input limit (elementwise)
//   c_k   follows d̂ through a first-order lag of time constant τ, discretised exactly for a step h:
//   c_{k+1} = c_k + (1 − e^{−h/τ}) (d̂_k − c_k)   — with anti_windup, frozen (conditional integration) while u_k
//                                                  is saturated and the update would push u_c further out
//   τ = 0: c_k = d̂_k, i.e. the paper's DOBC followed by saturation (and, unsaturated, exactly the paper's DOBC).
//   c_{k₀} = d̂_{k₀} at its first sample k₀ (the SDK's on_activate or on_standby with first(): the start, or a join
//   of a running loop, as the owner or a standby), so a law that joins late starts with no jump in its compensation.
//
// Inputs: x_k (or x̂_k), d̂_k from the controller's observer. Output: u_k. Parameters (scenario `params:`):
//   K (m × n), u_max [input units, > 0], tau [s, ≥ 0, default 0], anti_windup [default true].
#include "dobcsim/sdk/main.h"

#include <cmath>
#include <stdexcept>

namespace {
using dobcsim::sdk::ControlInput;
using dobcsim::sdk::Handover;

class SaturatedDobc final : public dobcsim::sdk::ControlLaw {
 public:
  SaturatedDobc(Eigen::MatrixXd K, double u_max, double tau, bool anti_windup, double h)
      : K_(std::move(K)), u_max_(u_max), blend_(tau > 0 ? 1.0 - std::exp(-h / tau) : 1.0), anti_windup_(anti_windup) {}

  // Its first sample, whether its output counts from there (on_activate) or another controller's does (on_standby):
  // c starts from the current estimate.
  void on_activate(const Handover& h) override { start(h); }
  void on_standby(const Handover& h) override { start(h); }

  Eigen::VectorXd update(const ControlInput& in) override {
    if (in.d_hat.size() != K_.rows()) throw std::invalid_argument("saturated-dobc needs d̂ from an observer");
    if (c_.size() != in.d_hat.size()) throw std::logic_error("saturated-dobc: update() before its first on_activate/on_standby");
    if (blend_ == 1.0) c_ = in.d_hat;  // τ = 0: no lag, nothing to wind up
    const Eigen::VectorXd uc = K_ * in.x - c_;
    const Eigen::VectorXd u = uc.cwiseMax(-u_max_).cwiseMin(u_max_);
    const Eigen::VectorXd step = blend_ * (in.d_hat - c_);
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      // A larger c lowers u_c: block the update while it would deepen the saturation.
      const bool high = uc[i] > u_max_ && step[i] < 0.0, low = uc[i] < -u_max_ && step[i] > 0.0;
      if (!anti_windup_ || (!high && !low)) c_[i] += step[i];
    }
    return u;
  }

 private:
  void start(const Handover& h) {
    if (h.first()) c_ = h.in.d_hat;  // c_{k₀} = d̂_{k₀}
  }

  Eigen::MatrixXd K_;
  double u_max_;
  double blend_;  // 1 − e^{−h/τ}
  bool anti_windup_;
  Eigen::VectorXd c_;
};

dobcsim::sdk::ControllerComponent saturated_dobc() {
  dobcsim::sdk::ControllerComponent c;
  c.name = "saturated-dobc";
  c.description = "DOBC u = sat(K x − c), c following d̂ with a lag τ and conditional-integration anti-windup";
  c.schema.matrix("K", "m", "n", "", "state-feedback gain of the DOBC law (7)")
      .number("u_max", "input units", "input limit |u_i| ≤ u_max", {0.0, 1e12, true})
      .number("tau", "s", "time constant of the compensation's lag (0: c = d̂)", {0.0, 1e3}, 0.0)
      .boolean("anti_windup", "freeze the compensation while it would deepen the saturation", true);
  c.make = [](const dobcsim::sdk::ControllerContext& ctx) -> std::unique_ptr<dobcsim::sdk::ControlLaw> {
    if (ctx.settings.observer.empty()) throw std::invalid_argument("saturated-dobc needs an observer (observer: NAME)");
    return std::make_unique<SaturatedDobc>(ctx.params.matrix("K"), ctx.params.number("u_max"), ctx.params.number("tau"),
                                           ctx.params.boolean("anti_windup"), ctx.scenario.time.step);
  };
  return c;
}
}  // namespace

int main(int argc, char** argv) {
  return dobcsim::sdk::controller_main(argc, argv, {saturated_dobc()}, "saturated-dobc: DOBC with an input limit and anti-windup");
}
