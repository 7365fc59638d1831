#include "dobcsim/config/builtin_params.h"

namespace dobcsim::config {

namespace {
// L of either observer, its shape given; the check (14) or A − L C is the section's.
ParamSchema& observer_gain(ParamSchema& s, std::string rows, std::string cols, const std::string& hurwitz) {
  return s.matrix("L", std::move(rows), std::move(cols), "",
                  "the gain; " + hurwitz + " must be Hurwitz (checked). Either L or design", false);
}

ParamSchema& w_hat0(ParamSchema& s) {
  return s.vector("w_hat0", "q", "", "ŵ(0), the exosystem state's initial estimate", false, ParamFill::Zeros);
}
}  // namespace

const ParamSchema& observer_schema(ObserverKind kind) {
  static const ParamSchema disturbance = [] {
    ParamSchema s;
    observer_gain(s, "q", "n", "W + L B0 V (14)");
    w_hat0(s);
    s.choice("discretization", {"zoh", "euler"}, "zoh is exact for held inputs; euler exists only to show why not", "zoh");
    return s;
  }();
  static const ParamSchema full_order = [] {
    ParamSchema s;
    observer_gain(s, "n+q", "p", "A − L C");
    w_hat0(s);
    s.vector("x_hat0", "n", "state units", "x̂(0)", false, ParamFill::Zeros);
    return s;
  }();
  static const ParamSchema none;
  switch (kind) {
    case ObserverKind::Disturbance: return disturbance;
    case ObserverKind::FullOrder: return full_order;
    case ObserverKind::Component: break;
  }
  return none;
}

const ParamSchema& law_schema(ControllerLaw law) {
  static const ParamSchema state_feedback = [] {
    ParamSchema s;
    s.matrix("K", "m", "n", "", "the state feedback gain; A0 + B0 K must be Hurwitz (checked). Either K or design", false);
    return s;
  }();
  static const ParamSchema robust = [] {
    ParamSchema s;
    s.number("epsilon", "", "ε of the Riccati equation; refused, with the solvable range, if no stabilising P > 0 exists",
             {0.0, 1e6, true})
        .matrix("Q", "n", "n", "", "the Riccati equation's weight", false, ParamFill::Identity)
        .matrix("D", "n", "", "", "the uncertainty's input matrix")
        .matrix("E", "", "n", "", "the uncertainty's output matrix");
    return s;
  }();
  static const ParamSchema none;
  switch (law) {
    case ControllerLaw::Dobc:
    case ControllerLaw::StateFeedback: return state_feedback;
    case ControllerLaw::Robust: return robust;
    case ControllerLaw::Component:
    case ControllerLaw::Fmu: break;
  }
  return none;
}

LoopSizes loop_sizes(const Scenario& s) {
  return {s.plant.model.states(), s.plant.model.inputs(), s.plant.model.outputs(), s.disturbance.W.rows()};
}

}  // namespace dobcsim::config
