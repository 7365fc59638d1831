#pragma once
// The whole main of a component executable: arguments → scenario → DDS endpoint (in the run's partition) →
// service → run() → exit code. A user's controller executable is
//
//   int main(int argc, char** argv) { return dobcsim::sdk::controller_main(argc, argv, {my_controller()}, "what it is"); }
//   int main(int argc, char** argv) { return dobcsim::sdk::observer_main(argc, argv, {my_observer()}, "what it is"); }
//
// Options (every component): --scenario FILE --name NAME --domain N --run-id ID [--qos FILE] [--dds-profile P]
// [--timing FILE] (its compute time per step, written as JSON when it ends: record/step_timing.h);
// every one also: --check (load the scenario, build the named controller's law, check its params, exit) and
// --params (print each provided component's declared parameters as a Markdown table). `--help` lists them.
//
// Exit codes: 0 done (or --check passed); 1 failed at run time (the status topic says why); 2 stopped by Abort or
// a signal; 64 bad arguments or scenario (the message names file:line:column, key and value).
#include "dobcsim/runtime/messages.h"
#include "dobcsim/sdk/controller.h"
#include "dobcsim/sdk/disturbance.h"
#include "dobcsim/sdk/observer.h"
#include "dobcsim/sdk/plant.h"

#include <string>
#include <vector>

namespace dobcsim::sdk {

/// The main of an executable that provides the controllers `components` (dobcsim-controller: builtin_controllers()).
int controller_main(int argc, char** argv, std::vector<ControllerComponent> components, const std::string& description);

/// The main of an executable that provides the observers `components` (dobcsim-observer: builtin_observers()).
int observer_main(int argc, char** argv, std::vector<ObserverComponent> components, const std::string& description);

/// The main of an executable that provides the plants `components` (dobcsim-plant: builtin_plants()).
int plant_main(int argc, char** argv, std::vector<PlantComponent> components, const std::string& description);

/// The main of an executable that provides the disturbance sources `components` (dobcsim-disturbance:
/// builtin_disturbances()).
int disturbance_main(int argc, char** argv, std::vector<DisturbanceComponent> components, const std::string& description);

}  // namespace dobcsim::sdk
