// Model (1) on the plant SDK (sdk/plant.h), the same interface a user's plant implements.
#include "dobcsim/sdk/plant.h"

#include <stdexcept>

namespace dobcsim::sdk {

LoopSizes PlantContext::sizes() const {
  const auto& m = scenario.plant.model;
  return {m.states(), m.inputs(), m.outputs(), scenario.disturbance.W.rows()};
}

std::shared_ptr<const model::PlantDynamics> make_plant(const std::vector<PlantComponent>& components,
                                                       const config::Scenario& scenario) {
  const auto& plant = scenario.plant;
  const std::string wanted = plant.component.empty() ? "linear" : plant.component;
  const PlantComponent* found = nullptr;
  std::string offered;
  for (const auto& c : components) {
    if (c.name == wanted) found = &c;
    offered += (offered.empty() ? "" : ", ") + c.name;
  }
  const auto& where = plant.params ? plant.params->where() : plant.where;
  if (found == nullptr) {
    throw config::ConfigError(where, "plant", "the plant runs '" + wanted + "', which this executable does not provide (it "
                                              "provides: " + offered + ")");
  }
  const auto params = Params::parse(plant.params ? &*plant.params : nullptr, found->schema, PlantContext{scenario, Params{}}.sizes(),
                                    plant.where);
  std::shared_ptr<const model::PlantDynamics> dynamics;
  try {
    dynamics = found->make(PlantContext{scenario, params});
    if (!dynamics) throw std::invalid_argument("the component made no plant");
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(where, plant.params ? "plant.params" : "plant", e.what());
  }
  const auto& nominal = plant.model;
  if (dynamics->states() != nominal.states() || dynamics->inputs() != nominal.inputs() || dynamics->outputs() != nominal.outputs()) {
    throw config::ConfigError(where, "plant", "plant '" + wanted + "' has n, m, p = " + std::to_string(dynamics->states()) + ", " +
                                              std::to_string(dynamics->inputs()) + ", " + std::to_string(dynamics->outputs()) +
                                              "; the scenario's plant section (A0, B0, C0) has " +
                                              std::to_string(nominal.states()) + ", " + std::to_string(nominal.inputs()) + ", " +
                                              std::to_string(nominal.outputs()));
  }
  return dynamics;
}

std::vector<PlantComponent> builtin_plants() {
  return {{"linear", "model (1): ẋ = A0 x + F01 f01(x, t) + B0 (u + d), y = C0 x + F02 f02(x, t) + D0 d", ParamSchema{},
           [](const PlantContext& c) -> std::unique_ptr<const model::PlantDynamics> {
             return std::make_unique<model::LinearPlantDynamics>(c.scenario.plant.model);
           }}};
}

}  // namespace dobcsim::sdk
