#pragma once
// The report of a run's network (scenario `network:`, net/link.h), computed from the links' realisations with the
// rules the receivers apply, so it is the same whichever process or mode ran the loop.
//
//   link_figures:  per link instance, over the samples it carries in a run (observers and the disturbance link
//                  k = 0..N, controllers and the actuator k = 0..N−1): sent, delivered, lost, late, unarrived, and the delay
//                  distribution of the samples not lost (mean, p50, p99, max). A controller started mid-run used
//                  only its part of the realisation; the figures are of the whole run.
//   network_csv:   one row per sample k = 0..N−1 (the rows of recording.csv): step, then per instance the delay τ_k [s] of the sample sent at t_k, or
//                  empty when it was lost (the plots mark those). Given a sink, the text goes to it a block
//                  of rows at a time (a long run's network.csv is never whole in memory).
//   Memory: link_figures holds the delays of one instance at a time (8 bytes a sample, sorted for the exact
//   quantiles and summed in that order for the mean), then frees them.
#include "dobcsim/config/scenario.h"
#include "dobcsim/record/metrics.h"

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace dobcsim::record {

struct LinkInstance {
  net::LinkKind kind;
  std::string from, to;
  std::uint64_t samples;  ///< it carries samples 0..samples−1
};

/// Every modelled link instance of the scenario, in the order plant→observers, →controllers, actuator, disturbance.
std::vector<LinkInstance> link_instances(const config::Scenario& scenario);
std::vector<LinkFigures> link_figures(const config::Scenario& scenario);
std::string network_csv(const config::Scenario& scenario);
void network_csv(const config::Scenario& scenario, const std::function<void(std::string_view)>& sink);

}  // namespace dobcsim::record
