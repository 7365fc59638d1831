#pragma once
// An independent check of the sampled-data, distributed loop: the same closed loop in continuous time, as a
// single ODE integrated by CVODE at a tight tolerance, in one process. It shares the plant model and the
// scenario with the distributed run, but none of the sampled-data code: no zero-order hold, no discretised
// observer, no messages.
//
//   z = [x; w; v]:   ẋ = A0 x + F01 f01(x,t) + B0 (u + V w)
//                    ẇ = W w
//                    v̇ = (W + L B0 V)(v − L x) + L (A0 x + B0 u + F01 f01(x,t))      (observer (13))
//   DOBC:            u = −V (v − L x) + K x   (u = −d̂ + K x, continuous)
//   robust / state feedback: u = K x
// The result is sampled at t_k = k h, k = 0..N−1, into a Recording for record::compute_metrics.
#include "dobcsim/config/scenario.h"
#include "dobcsim/record/metrics.h"

#include <string>

namespace dobcsim::record {

struct ReferenceOptions {
  double rtol = 1e-12;
  double atol = 1e-13;
};

/// Simulates the loop closed by `controller` (and, for its d̂ column, every observer of the scenario). Throws
/// std::invalid_argument for an unknown controller and std::runtime_error if integration fails.
Recording simulate_reference(const config::Scenario& scenario, const std::string& controller, ReferenceOptions options = {});

}  // namespace dobcsim::record
