#include "dobcsim/config/builtin_params.h"
#include "dobcsim/control/control_law.h"
#include "dobcsim/sdk/controller.h"
#include "dobcsim/sdk/fmu_law.h"

#include "registry.h"

#include <stdexcept>

namespace dobcsim::sdk {

LoopSizes ControllerContext::sizes() const { return config::loop_sizes(scenario); }

std::unique_ptr<ControlLaw> make_control_law(const std::vector<ControllerComponent>& components,
                                             const config::Scenario& scenario, const config::ControllerSettings& settings) {
  return detail::make_from_registry(
      components, settings.kind_name(), "controller '" + settings.name + "'", "controllers." + settings.name, settings.params,
      settings.where, [&](const Params& p) { return ControllerContext{scenario, settings, p}; }, "control law",
      settings.law == config::ControllerLaw::Component || settings.law == config::ControllerLaw::Fmu ? nullptr : &settings.values);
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

// K (and for robust epsilon, Q, D, E, of which it was computed) are declared in config::law_schema and read as a
// user law reads its own parameters; K is the gain in use (given, designed or K_r).
ControllerComponent builtin(std::string name, std::string description, control::LawKind kind, config::ControllerLaw law) {
  return {std::move(name), std::move(description), config::law_schema(law),
          [kind](const ControllerContext& c) { return std::make_unique<StaticLaw>(kind, c.params.matrix("K")); }};
}
}  // namespace

std::vector<ControllerComponent> builtin_controllers() {
  return {builtin("dobc", "DOBC (7): u = −d̂ + K x, K from the scenario or LMI (16)", control::LawKind::Dobc, config::ControllerLaw::Dobc),
          builtin("robust", "Petersen–Hollot robust state feedback u = K_r x (Riccati gain computed at load)",
                  control::LawKind::StateFeedback, config::ControllerLaw::Robust),
          builtin("state_feedback", "state feedback u = K x", control::LawKind::StateFeedback, config::ControllerLaw::StateFeedback),
          {"fmu", "a co-simulation FMU as the law (controllers.NAME.fmu: x in, u out; docs/fmi.md)", ParamSchema{},
           [](const ControllerContext& c) { return make_fmu_law(c); }}};
}

}  // namespace dobcsim::sdk
