#include "dobcsim/services/timed_link.h"

namespace dobcsim::services {

runtime::LinkReport TimedLink::report() const {
  const auto& c = queue_.counts();
  const auto& d = queue_.delays();
  runtime::LinkReport r;
  r.link = queue_.model().instance();
  r.sent = c.sent;
  r.delivered = c.delivered;
  r.lost = c.lost;
  r.late = c.late;
  r.unarrived = c.unarrived + queue_.held();  // in flight still: at the end, never used
  if (d.count() > 0) {
    r.delay_mean_ms = d.mean() * 1e3;
    r.delay_p50_ms = d.quantile(0.50) * 1e3;
    r.delay_p99_ms = d.quantile(0.99) * 1e3;
    r.delay_max_ms = d.max() * 1e3;
    r.transport_mean_ms = queue_.transport().mean() * 1e3;
  }
  return r;
}

}  // namespace dobcsim::services
