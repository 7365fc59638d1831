#include "dobcsim/control/control_law.h"
#include "dobcsim/sdk/controller.h"
#include "dobcsim/sdk/fmu_law.h"

#include "registry.h"

#include <stdexcept>

namespace dobcsim::sdk {

LoopSizes ControllerContext::sizes() const {
  const auto& m = scenario.plant.model;
  return {m.states(), m.inputs(), m.outputs(), scenario.disturbance.W.rows()};
}

std::unique_ptr<ControlLaw> make_control_law(const std::vector<ControllerComponent>& components,
                                             const config::Scenario& scenario, const config::ControllerSettings& settings) {
  return detail::make_from_registry(
      components, settings.kind_name(), "controller '" + settings.name + "'", "controllers." + settings.name, settings.params,
      settings.where, [&](const Params& p) { return ControllerContext{scenario, settings, p}; }, "control law");
}

namespace {
// The paper's laws, on the same interface as any user's: u = −d̂ + K x (DOBC, (7)) or u = K x (robust, state feedback).
class StaticLaw final : public ControlLaw {
 public:
  StaticLaw(control::LawKind kind, const Eigen::MatrixXd& K) : law_(kind, K) {}
  Eigen::VectorXd update(const ControlInput& in) override { return law_.evaluate(in.x, in.d_hat); }
  void update_into(const ControlInput& in, Eigen::VectorXd& u) override { law_.evaluate(in.x, in.d_hat, u); }

 private:
  control::ControlLaw law_;
};

ControllerComponent builtin(std::string name, std::string description, control::LawKind kind) {
  return {std::move(name), std::move(description), ParamSchema{},
          [kind](const ControllerContext& c) { return std::make_unique<StaticLaw>(kind, c.settings.K); }};
}
}  // namespace

std::vector<ControllerComponent> builtin_controllers() {
  return {builtin("dobc", "DOBC (7): u = −d̂ + K x, K from the scenario or LMI (16)", control::LawKind::Dobc),
          builtin("robust", "Petersen–Hollot robust state feedback u = K_r x (Riccati gain computed at load)",
                  control::LawKind::StateFeedback),
          builtin("state_feedback", "state feedback u = K x", control::LawKind::StateFeedback),
          {"fmu", "a co-simulation FMU as the law (controllers.NAME.fmu: x in, u out; docs/fmi.md)", ParamSchema{},
           [](const ControllerContext& c) { return make_fmu_law(c); }}};
}

}  // namespace dobcsim::sdk
