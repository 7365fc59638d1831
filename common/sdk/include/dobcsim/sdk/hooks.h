#pragma once
// What the life-cycle hooks of a user component are told (sdk::ControlLaw and sdk::Observer: controller.h,
// observer.h). The hooks have empty defaults; a component overrides the ones it needs. Like update(), a hook must
// not block, do I/O or read clocks, and is called one at a time with the component's other methods; throwing
// std::exception from one fails the component (the verdict names it), except from on_shutdown of a component that
// has already failed, where it is ignored.
//
//   order:  on_configure  →  [on_activate | on_standby before update(k) at the steps they name] … update() …
//           →  on_shutdown (once, last; also after a failure)
#include "dobcsim/runtime/lifecycle.h"

#include <cstdint>
#include <optional>
#include <string_view>

namespace dobcsim::sdk {

/// on_configure: once, after the component's params were parsed and its object made, before its first sample, when
/// its endpoints exist and before it reports ready.
struct Configuration {
  std::string_view name;       ///< its scenario name
  std::uint64_t first_step;    ///< the earliest sample it may start at: 0, or its timeline start
  std::uint64_t steps;         ///< N: the loop's samples are 0 … N
  double h;                    ///< the sample time [s]
};

/// Why a component ends (runtime::EndReason): EndOfRun (the run is over), Stopped (a timeline stop or kill, a
/// signal), Aborted (the runner aborted the run), Refused (its name was taken), Failed (its own failure).
using ShutdownReason = runtime::EndReason;

/// on_shutdown: once, when its loop has ended, before its last record rows and status are sent.
struct Shutdown {
  ShutdownReason reason = ShutdownReason::EndOfRun;
  std::optional<std::uint64_t> last_k;  ///< the last sample it published its output for (u_k, the estimate k); none
                                        ///< if it published none
  std::string_view message;             ///< why (the stop, abort, refusal or failure); empty at the end of a run
};

}  // namespace dobcsim::sdk
