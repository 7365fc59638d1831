#include "dobcsim/orchestrator/watch.h"

#include "dobcsim/runtime/component.h"

#include <algorithm>

namespace dobcsim::services {

void HeartbeatWatch::tick(double now) {
  if (now - last_tick_ > timeout_ / 3) listening_since_ = now;
  last_tick_ = now;
}

std::optional<HeartbeatWatch::Silence> HeartbeatWatch::silent(double now,
                                                               const std::function<bool(const std::string&)>& watched) const {
  for (const auto& [name, at] : last_) {
    if (watched(name) && now - std::max(at, listening_since_) > timeout_) return Silence{name, now - at};
  }
  return std::nullopt;
}

void ProgressWatch::observe(std::uint64_t rows, std::uint64_t target, double now) {
  const std::uint64_t left = target > rows_ ? target - rows_ : 1;
  if (rows >= rows_ + std::min(min_rows_, left)) {
    rows_ = rows;
    last_ = now;
  }
}

std::uint64_t min_progress_rows(const config::Scenario& s) {
  const std::uint64_t kRecordBatch = runtime::ComponentOptions{}.record_batch;  // rows per dobcsim/record message
  if (s.run.mode != config::RunMode::Realtime) return kRecordBatch;
  const double paced = 0.5 * s.run.stall_timeout / s.time.step;
  return std::max<std::uint64_t>(1, std::min<std::uint64_t>(kRecordBatch, static_cast<std::uint64_t>(paced)));
}

}  // namespace dobcsim::services
