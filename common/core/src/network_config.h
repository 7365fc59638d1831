#pragma once
// The scenario's `network:` section (docs/scenarios.md, docs/networked.md): read with the scenario's error
// discipline, written back in the canonical form the reader accepts.
//
//   network:
//     seed: 7                                  # the links' realisations; default 1
//     links:
//       <kind>:                                # plant->observer | plant->controller | observer->controller |
//                                              # controller->plant | disturbance->plant
//         delay: τ [s]  | {uniform: [lo, hi]} | {normal: {mean, std, min, max}} | {empirical: [τ1, τ2, ...]}
//         loss:  p      | {gilbert_elliott: {p, r, loss_good, loss_bad}}
//         on_missing: hold | predict           # predict: plant->observer only
#include "dobcsim/config/config_node.h"
#include "dobcsim/net/link.h"

#include <yaml-cpp/yaml.h>

namespace dobcsim::config {

/// Delays must lie in [0, max_delay] (the run's duration); modelled links need lockstep (realtime: refused).
net::NetworkSettings parse_network(const ConfigNode& node, double max_delay, bool realtime);
void emit_network(YAML::Emitter& e, const net::NetworkSettings& network);

}  // namespace dobcsim::config
