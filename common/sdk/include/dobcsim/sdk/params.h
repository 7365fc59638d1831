#pragma once
// A component's declared parameters: the SDK's name for the one parameter system (dobcsim/config/params.h), which
// the built-in observers and laws declare their keys with too (dobcsim/config/builtin_params.h).
//
//   controllers:
//     mine: {component: saturated-dobc, observer: dob, params: {K: [[...]], u_max: 20}}
#include "dobcsim/config/params.h"

namespace dobcsim::sdk {
using config::LoopSizes;
using config::ParamKind;
using config::ParamRange;
using config::Params;
using config::ParamSchema;
using config::ParamSpec;
}  // namespace dobcsim::sdk
