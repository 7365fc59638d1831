#pragma once
// A co-simulation FMU (FMI 2.0 or 3.0) as a control law (scenario `law: fmu`, `controllers.NAME.fmu`, docs/fmi.md),
// e.g. the paper's DOBC that dobcsim-fmu-export writes. The same loader as the FMU plant (dobcsim::fmi).
//
// At sample k (t_k): doStep(t_{k−1}, h) if the FMU has stepped from a sample before (it advances the FMU's state
// with the inputs set at t_{k−1}); then the `state` inputs are set to x_k and u_k is read from the `output`
// variables. The FMU is initialized at the first sample the law sees (start time t_{k0}), after its parameters
// (`parameters:`, set by name when the law is made; FMI 3 structural parameters first, in Configuration Mode).
//
// Errors: a binding the FMU does not have, of the wrong causality or size, is a config::ConfigError at the
// scenario's file:line; an FMU that cannot be loaded is a std::runtime_error (fmi::PackageError); an FMI call that
// fails during the run throws fmi::FmuError (the controller fails, the verdict quotes it). The FMU's messages go to
// stderr (the controller's log) as "controller NAME: FMU <file> <status> [<category>]: <message>".
#include "dobcsim/sdk/controller.h"

#include <memory>

namespace dobcsim::sdk {

/// `context.settings.fmu`, opened, instantiated and its parameters set (initialized at the first update).
std::unique_ptr<ControlLaw> make_fmu_law(const ControllerContext& context);

}  // namespace dobcsim::sdk
