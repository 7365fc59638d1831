#pragma once
// The parameters of the built-in observers and laws, declared with the same schema a user component declares its
// own with (params.h). Each declaration is the whole of a built-in parameter, but for the code that reads it:
// - the scenario's key (`observers.NAME.w_hat0`, `controllers.NAME.K`) is parsed against it, at the file:line
//   of the value, with the loop's sizes (n states, m inputs, p outputs, q exosystem states);
// - the resolved scenario writes it back, and the key reference in docs/scenarios.md is generated from it;
// - the component reads it from its settings' `values` (`settings.values.vector("w_hat0")`), as a user component
//   reads its Params.
// The rules across keys (either a gain or its LMI design; the Hurwitz checks of (14), A − LC and A0 + B0 K; the
// Riccati solution of the robust law) are the sections' checks (sections_components.cpp).
//
//   disturbance (13):  L (q × n), w_hat0 (q), discretization (zoh | euler)
//   full_order (4):    L ((n + q) × p), w_hat0 (q), x_hat0 (n)
//   dobc, state_feedback: K (m × n)
//   robust:            epsilon, Q (n × n), D (n × r), E (s × n)
#include "dobcsim/config/params.h"
#include "dobcsim/config/scenario.h"

#include <string>
#include <vector>

namespace dobcsim::config {

/// The schema of a built-in observer kind (Disturbance or FullOrder); Component has none (empty).
const ParamSchema& observer_schema(ObserverKind kind);
/// The schema of a built-in law (Dobc, StateFeedback or Robust); Component and Fmu have none (empty).
const ParamSchema& law_schema(ControllerLaw law);

/// The built-in kinds, in the order the reference lists them.
inline const std::vector<ObserverKind>& builtin_observer_kinds() {
  static const std::vector<ObserverKind> kinds = {ObserverKind::Disturbance, ObserverKind::FullOrder};
  return kinds;
}
inline const std::vector<ControllerLaw>& builtin_laws() {
  static const std::vector<ControllerLaw> laws = {ControllerLaw::Dobc, ControllerLaw::Robust, ControllerLaw::StateFeedback};
  return laws;
}

/// The loop's sizes of a scenario whose plant and disturbance are loaded: n, m, p and q.
LoopSizes loop_sizes(const Scenario& s);

}  // namespace dobcsim::config
