// dc-motor: a DC motor with Coulomb friction as a user plant of dobcsim (one class and a three-line main;
// docs/sdk.md). The scenario's `plant:` matrices are the nominal linear model (no friction) that the observers and
// the LMI designs use; this executable is the plant that runs.
//
//   x = [θ, ω]  (shaft angle [rad], speed [rad/s]),  u, d: armature current [A] (d: a load torque / K_t)
//   θ̇ = ω
//   J ω̇ = −b ω − τ_c tanh(ω / ω_s) + K_t (u + d)          τ_c tanh(ω/ω_s): Coulomb friction, smoothed over ω_s
//   y = x                                                    (both states measured)
//
// With τ_c = 0 it is exactly the nominal model A0 = [[0, 1], [0, −b/J]], B0 = [0; K_t/J]. Parameters (scenario
// `plant.params`): J [kg m², > 0], b [N m s, ≥ 0], K_t [N m/A, > 0], tau_c [N m, ≥ 0, default 0],
// omega_s [rad/s, > 0, default 0.01].
#include "dobcsim/sdk/main.h"

#include <cmath>

namespace {

class DcMotor final : public dobcsim::model::PlantDynamics {
 public:
  DcMotor(double J, double b, double K_t, double tau_c, double omega_s)
      : J_(J), b_(b), K_t_(K_t), tau_c_(tau_c), omega_s_(omega_s) {}
  Eigen::Index states() const override { return 2; }
  Eigen::Index inputs() const override { return 1; }
  Eigen::Index outputs() const override { return 2; }
  void derivative(double, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                  const Eigen::Ref<const Eigen::VectorXd>& d, Eigen::Ref<Eigen::VectorXd> xdot) const override {
    const double omega = x[1];
    xdot[0] = omega;
    xdot[1] = (-b_ * omega - tau_c_ * std::tanh(omega / omega_s_) + K_t_ * (u[0] + d[0])) / J_;
  }
  Eigen::VectorXd output(double, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>&) const override {
    return x;
  }

 private:
  double J_, b_, K_t_, tau_c_, omega_s_;
};

dobcsim::sdk::PlantComponent dc_motor() {
  dobcsim::sdk::PlantComponent c;
  c.name = "dc-motor";
  c.description = "DC motor J ω̇ = −b ω − τ_c tanh(ω/ω_s) + K_t (u + d), θ̇ = ω, y = [θ, ω]";
  c.schema.number("J", "kg m^2", "rotor inertia", {0.0, 1e6, true})
      .number("b", "N m s", "viscous friction", {0.0, 1e6})
      .number("K_t", "N m/A", "torque constant", {0.0, 1e6, true})
      .number("tau_c", "N m", "Coulomb friction torque", {0.0, 1e6}, 0.0)
      .number("omega_s", "rad/s", "speed over which the Coulomb friction is smoothed", {0.0, 1e6, true}, 0.01);
  c.make = [](const dobcsim::sdk::PlantContext& ctx) -> std::unique_ptr<const dobcsim::model::PlantDynamics> {
    const auto& p = ctx.params;
    return std::make_unique<DcMotor>(p.number("J"), p.number("b"), p.number("K_t"), p.number("tau_c"), p.number("omega_s"));
  };
  return c;
}
}  // namespace

int main(int argc, char** argv) {
  return dobcsim::sdk::plant_main(argc, argv, {dc_motor()}, "dc-motor: a DC motor with Coulomb friction");
}
