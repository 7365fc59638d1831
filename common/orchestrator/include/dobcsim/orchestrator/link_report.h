#pragma once
// A real-time run's network (run.json "network", docs/networked.md "In real time"): per modelled link instance, what
// the scenario configured beside what its receiver measured on the monotonic clock and reported in its last status
// (runtime::LinkReport, services/timed_link.h). Pure: the runner gives the scenario and the reports.
#include "dobcsim/config/scenario.h"
#include "dobcsim/runtime/messages.h"

#include <optional>
#include <string>
#include <vector>

namespace dobcsim::services {

struct MeasuredLink {
  net::LinkKind kind{};
  std::string link;                  ///< the instance, "plant->dob"
  double configured_delay_mean = 0;  ///< [s], the model's mean (DelayModel::mean)
  double configured_delay_max = 0;   ///< [s], the largest delay it can draw
  double configured_loss_rate = 0;   ///< the long-run fraction lost (LossModel::stationary_rate)
  /// What the receiver measured; none for the disturbance link (the plant applies its model to segments that come
  /// ahead of time: exactly as in lockstep, nothing to hold) and for an instance nobody reported (its receiver did
  /// not run, or its status never came).
  std::optional<runtime::LinkReport> measured;
  double measured_loss_rate() const;  ///< lost / sent; 0 without samples
};

/// Every modelled link instance of the scenario (record::link_instances' order), with the report of the same
/// instance among `reports` (the first one wins).
std::vector<MeasuredLink> measured_links(const config::Scenario& scenario, const std::vector<runtime::LinkReport>& reports);

/// One line of the run's summary, e.g. "plant->dob: delay 4 ms configured (mean), 4.31 ms measured (p99 5.02 ms, of
/// which transport 0.21 ms); loss 10 % configured, 9.85 % measured (197 of 2000)".
std::string describe(const MeasuredLink& link);

}  // namespace dobcsim::services
