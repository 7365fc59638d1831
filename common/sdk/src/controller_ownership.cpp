#include "dobcsim/services/controller_ownership.h"

#include <algorithm>

namespace dobcsim::services {
using runtime::RunCommand;

const RunCommand::Member* strongest(const std::vector<RunCommand::Member>& controllers) {
  const RunCommand::Member* best = nullptr;
  for (const auto& m : controllers) {
    if (best == nullptr || m.strength > best->strength || (m.strength == best->strength && m.name < best->name)) best = &m;
  }
  return best;
}

void OwnershipSchedule::on_run_until(std::uint64_t until_step, const std::vector<RunCommand::Member>& controllers) {
  const auto* best = strongest(controllers);
  const bool owner = best != nullptr && best->name == name_;
  std::uint64_t from = until_step > until_ && until_ > 0 ? until_ : 0;  // a resume: from the hold; else at once
  until_ = until_step;
  if (!changes_.empty()) from = std::max(from, changes_.back().from);
  if (!changes_.empty() && changes_.back().from == from) {
    changes_.back().owner = owner;  // the later list for the same step
  } else {
    changes_.push_back({from, owner});
  }
}

bool OwnershipSchedule::owns(std::uint64_t k) {
  // Let go of what a later change, already holding at k, replaces.
  const auto held = std::find_if(changes_.begin(), changes_.end(), [&](const Change& c) { return c.from > k; });
  if (held == changes_.begin()) return false;  // nothing holds yet
  changes_.erase(changes_.begin(), std::prev(held));
  return changes_.front().owner;
}

}  // namespace dobcsim::services
