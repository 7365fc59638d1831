#pragma once
// What the runner's supervision measures besides the phases (supervision.h): the heartbeats of the members and the
// progress of the recording. Pure: times in seconds on any monotonic clock, given by the caller.
//
// HeartbeatWatch: a member whose last status is older than `timeout` stopped answering — counted from when the
// runner was last listening. A tick that comes more than timeout / 3 after the one before (the runner itself was
// stopped, or starved) restarts the listening, so no member is blamed for a silence the runner did not hear
// (scripts/chaos --kinds stall-runner).
//
// ProgressWatch: the run progresses when at least `min_rows` more rows are recorded (or every row left before the
// target, the next hold or the end, if fewer). A lockstep that crawls (a few steps a second) is a stall, not progress.
#include "dobcsim/config/scenario.h"

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>

namespace dobcsim::services {

class HeartbeatWatch {
 public:
  explicit HeartbeatWatch(double timeout, double now = 0) : timeout_(timeout), last_tick_(now), listening_since_(now) {}
  /// The runner's loop came round at `now`.
  void tick(double now);
  /// A status from `name` came at `now`.
  void heard(const std::string& name, double now) { last_[name] = now; }
  struct Silence {
    std::string name;
    double seconds = 0;  ///< since its last status
  };
  /// The first (by name) of the members heard from that `watched` accepts whose silence, counted from when the runner
  /// was listening, exceeds the timeout.
  std::optional<Silence> silent(double now, const std::function<bool(const std::string&)>& watched) const;
  double timeout() const { return timeout_; }

 private:
  double timeout_;
  double last_tick_;
  double listening_since_;
  std::map<std::string, double> last_;
};

class ProgressWatch {
 public:
  explicit ProgressWatch(std::uint64_t min_rows) : min_rows_(min_rows) {}
  /// The clock restarts (a Release, a Resume, a Finish): progress is counted from `now`.
  void restart(double now) { last_ = now; }
  /// `rows` are recorded at `now`; the plant may run to `target` (the next hold, or the end).
  void observe(std::uint64_t rows, std::uint64_t target, double now);
  /// [s] since the run last progressed.
  double since(double now) const { return now - last_; }
  std::uint64_t min_rows() const { return min_rows_; }

 private:
  std::uint64_t min_rows_;
  std::uint64_t rows_ = 0;  // at the last progress
  double last_ = 0;
};

/// One record batch (50 rows) in lockstep; in real time, where the plant makes stall_timeout / h steps in the
/// stall timeout, half of those if it is fewer (at least 1).
std::uint64_t min_progress_rows(const config::Scenario& scenario);

}  // namespace dobcsim::services
