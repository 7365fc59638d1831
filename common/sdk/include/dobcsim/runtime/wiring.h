#pragma once
// Who publishes and who subscribes what (docs/protocol.md has the table). The runner uses the same table to
// know how many peers every endpoint must have matched before the run may start.
#include "dobcsim/runtime/endpoint.h"

#include <functional>
#include <string>
#include <vector>

namespace dobcsim::runtime {

/// The endpoint of a component. `needs_estimate`: a controller whose law uses d̂ (it reads dobcsim/estimate
/// instead of dobcsim/plant/output).
EndpointSpec endpoint_spec(Role role, const std::string& name, bool needs_estimate = false);

/// For `self` among `all` (which includes self): the number of peers each of its data endpoints must match.
/// dobcsim/run/status is excluded: it is re-published periodically and read only by the runner.
std::vector<EndpointMatch> expected_matches(const EndpointSpec& self, const std::vector<EndpointSpec>& all);

/// Endpoints of `have` that match fewer peers than `want` says, as "writer dobcsim/control: 1 of 2".
std::vector<std::string> missing_matches(const std::vector<EndpointMatch>& want, const std::vector<EndpointMatch>& have);

/// missing_matches of `self` among `all`, saying whom each endpoint short of its peers has not matched: "writer
/// dobcsim/control: 0 of 1 matched, not with plant". `have(name)` is what a participant reported (its endpoints'
/// matches), nullptr if it reported nothing yet; `label(name)` how a message names it. A peer on the other side of
/// the topic is named if it reported nothing or is itself short of peers on that topic; when those are not exactly
/// as many as are missing, every peer of the topic is listed instead ("1 of 2 matched, expected plant and runner").
/// Empty if `self` reported nothing.
std::vector<std::string> unmatched_peers(const EndpointSpec& self, const std::vector<EndpointSpec>& all,
                                         const std::function<const std::vector<EndpointMatch>*(const std::string&)>& have,
                                         const std::function<std::string(const std::string&)>& label);

}  // namespace dobcsim::runtime
