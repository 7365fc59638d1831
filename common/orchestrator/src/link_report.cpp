#include "dobcsim/orchestrator/link_report.h"

#include "dobcsim/record/network_report.h"

#include <cstdio>

namespace dobcsim::services {

double MeasuredLink::measured_loss_rate() const {
  if (!measured || measured->sent == 0) return 0.0;
  return static_cast<double>(measured->lost) / static_cast<double>(measured->sent);
}

std::vector<MeasuredLink> measured_links(const config::Scenario& scenario, const std::vector<runtime::LinkReport>& reports) {
  std::vector<MeasuredLink> out;
  for (const auto& li : record::link_instances(scenario)) {
    const auto* spec = scenario.network.find(li.kind);
    if (spec == nullptr) continue;
    MeasuredLink m;
    m.kind = li.kind;
    m.link = net::instance_name(li.from, li.to);
    m.configured_delay_mean = spec->delay.mean();
    m.configured_delay_max = spec->delay.bound();
    m.configured_loss_rate = spec->loss.stationary_rate();
    if (li.kind != net::LinkKind::DisturbanceToPlant) {
      for (const auto& r : reports) {
        if (r.link == m.link) {
          m.measured = r;
          break;
        }
      }
    }
    out.push_back(std::move(m));
  }
  return out;
}

std::string describe(const MeasuredLink& l) {
  char buf[512];
  if (!l.measured) {
    std::snprintf(buf, sizeof buf, "%s: delay %.4g ms, loss %.4g %% configured; %s", l.link.c_str(), 1e3 * l.configured_delay_mean,
                  100.0 * l.configured_loss_rate,
                  l.kind == net::LinkKind::DisturbanceToPlant ? "applied by the plant's model (segments come ahead), as in lockstep"
                                                              : "not measured (its receiver sent no report)");
    return buf;
  }
  const auto& r = *l.measured;
  std::snprintf(buf, sizeof buf,
                "%s: delay %.4g ms configured (mean), %.4g ms measured (p99 %.4g ms, max %.4g ms; real transport %.3g ms of "
                "it); loss %.4g %% configured, %.4g %% measured (%llu of %llu); %llu late, %llu unarrived",
                l.link.c_str(), 1e3 * l.configured_delay_mean, r.delay_mean_ms, r.delay_p99_ms, r.delay_max_ms, r.transport_mean_ms,
                100.0 * l.configured_loss_rate, 100.0 * l.measured_loss_rate(), static_cast<unsigned long long>(r.lost),
                static_cast<unsigned long long>(r.sent), static_cast<unsigned long long>(r.late),
                static_cast<unsigned long long>(r.unarrived));
  return buf;
}

}  // namespace dobcsim::services
