#pragma once
// The receiving end of a modelled link in a real-time run (docs/networked.md, "In real time"): net::TimedLinkQueue on
// the steady (monotonic) clock. Sample k, received at r_k, is held until r_k + τ_k and lost with the same seeded
// draws as in lockstep; the receiver reports what it measured (runtime::LinkReport) in its status.
#include "dobcsim/net/link.h"
#include "dobcsim/runtime/messages.h"

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace dobcsim::services {

class TimedLink {
 public:
  using Clock = std::chrono::steady_clock;
  explicit TimedLink(net::LinkModel model) : queue_(std::move(model)) {}
  /// Sample k arrives now, `transport` [s] after its sender wrote it; false if the model loses it (or a re-send).
  bool send(std::uint64_t k, double transport) { return queue_.send(k, seconds(Clock::now()), transport); }
  /// At a sample instant (now): the newest sample held past its arrival, if new.
  std::optional<std::uint64_t> take() { return queue_.take(seconds(Clock::now())); }
  /// Event-driven: what arrives before `until`, with each arrival's time.
  std::vector<net::TimedArrival> due(Clock::time_point until) { return queue_.due(seconds(until)); }
  runtime::LinkReport report() const;
  /// A time point of the clock as seconds on the queue's timeline.
  static double seconds(Clock::time_point t) { return std::chrono::duration<double>(t.time_since_epoch()).count(); }

 private:
  net::TimedLinkQueue queue_;
};

}  // namespace dobcsim::services
