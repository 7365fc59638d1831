#pragma once
// An FMU (FMI 2.0 or 3.0) as the plant that runs (scenario `plant.fmu`, docs/fmi.md), stepped sample by sample as
// sim::PlantSimulator says. The scenario's plant matrices (A0, B0, …) stay the nominal model of the observers and
// the designs: model mismatch is a scenario, not a fork.
//
// Inputs: each FMU input named in `inputs` gets u, d or u + d (m entries), d(t) = V w(t) from the exosystem
// segment of the interval. Parameters and start values are set by name before initialization (FMI 3 structural
// parameters first, in Configuration Mode). x is the concatenated values of the `state` variables; y those of the
// `output` variables, or y = C0 x + F02 f02(x, t) + D0 d (the nominal output map) without them.
//
// Model exchange: the plant's integrator (plant.integrator: CVODE BDF/Adams or ARKODE dopri5) integrates
//   ż = [ẋ_c; ẇ] = [der(x_c)(t, x_c, inputs(t)); W w]
// over [t_k, t_{k+1}] from the FMU's continuous states x_c, its inputs set at every evaluation (u_k held, d = V w
// continuous). The FMU's event indicators are the integrator's root functions: at a crossing (a state event), a
// time event the FMU announced (nextEventTime), or when completedIntegratorStep asks for it, the FMU's event
// iteration runs (fmi2NewDiscreteStates / fmi3UpdateDiscreteStates), its continuous states are read again if it
// changed them, and the integrator restarts there. completedIntegratorStep is called at each sample instant and
// event. An input switch inside the interval (a network link) restarts the integration at the switch.
// Co-simulation: `substeps` doStep calls per sample interval of h/substeps each, the inputs held over each at
// their value at its midpoint (u_k held; d(t) at the midpoint: second-order accurate for a smooth d); the exosystem
// state w is propagated exactly, w(t_{k+1}) = e^{W h} w_k.
//
// Errors: a bad binding (an unknown variable, a wrong causality or size) is a config::ConfigError at the
// scenario's file:line; an FMI call that fails throws fmi::FmuError naming the FMU, the function, the status and
// the time, which fails the plant (the runner's verdict quotes it). The FMU's log messages go to stderr, the
// plant's log, as "plant: FMU <file> <status> [<category>]: <message>" (status Ok only with plant.fmu.logging).
// Not in-process-safe: an FMU that crashes takes its process with it; a distributed run keeps it in the plant's.
#include "dobcsim/config/scenario.h"
#include "dobcsim/sim/plant_simulator.h"

#include <memory>

namespace dobcsim::sdk {

/// The scenario's plant.fmu, opened, instantiated and initialized at t = 0. Throws config::ConfigError for a
/// binding the FMU does not have, std::runtime_error (fmi::PackageError, fmi::FmuError) for an FMU that cannot be
/// loaded or initialized.
std::unique_ptr<sim::PlantSimulator> make_fmu_plant(const config::Scenario& scenario);

/// The names and units of x (plant.fmu.state) and y (plant.fmu.output, when it names variables) from the FMU's
/// modelDescription.xml, for a scenario whose `signals:` does not declare them, so that the plots, tables and
/// run.json `signals` carry the FMU's units: each variable's unit (its own, or its declaredType's; none: no unit),
/// and its name (an array's entries "name[1]", "name[2]", …). Unpacks the FMU into a temporary folder and parses
/// the description: no binary is loaded. A list the scenario declares is kept; a list whose sizes cannot be told
/// without instantiating (several arrays sized by structural parameters) is left undeclared. Returns a note for the
/// log ("" when nothing was taken). Throws what the FMU loader throws for a package it cannot read.
std::string complete_signals_from_fmu(config::Scenario& scenario);

}  // namespace dobcsim::sdk
