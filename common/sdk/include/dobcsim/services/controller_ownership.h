#pragma once
// Whom the plant obeys, as one controller reads it from the runner's run commands, and from which step each change
// holds for it. Pure: no clock, no messages sent; the controller service feeds it every RunUntil and asks it, step by
// step, whether it owns the step it is about to compute.
//
//   owner(list) = the controller of the list with the highest strength; ties go to the name that sorts first
//                 (the plant's owner rule, plant_service.h, without its liveliness part: a controller does not see
//                 the other controllers' liveliness)
//
//   A RunUntil(S) with a list L, after a previous RunUntil(S′):
//     S > S′ > 0   a resume after the hold at S′ (the plant holds before S′ while the runner acts there): L holds
//                  from step S′, where the plant switches to it, however far this controller lags
//     otherwise    the start (S′ = 0), a hold requested (S ≤ S′), or the list resent with a change while the loop
//                  runs (a crashed controller dropped): L holds at once, from the next step this controller computes
//   A change never holds from before one already scheduled, and a later list for the same step replaces the earlier.
//
// Exact at every change the runner makes at a hold (a timeline start, stop or kill; a controller started by hand:
// the incumbent owner has computed every step before the hold). A list the runner changes while the loop runs
// takes effect at the plant at its current step, which a controller running ahead of the plant has passed. A plant
// failing over on a lost liveliness lease (a controller the runner does not supervise) is not seen here.
#include "dobcsim/runtime/messages.h"

#include <cstdint>
#include <string>
#include <vector>

namespace dobcsim::services {

/// owner(list) above; nullptr for an empty list.
const runtime::RunCommand::Member* strongest(const std::vector<runtime::RunCommand::Member>& controllers);

class OwnershipSchedule {
 public:
  explicit OwnershipSchedule(std::string name) : name_(std::move(name)) {}

  /// A RunUntil(until_step) listing `controllers` (RunCommand::controllers).
  void on_run_until(std::uint64_t until_step, const std::vector<runtime::RunCommand::Member>& controllers);
  /// Whether this controller owns step k by the lists received so far (false before any). Called with k increasing
  /// from call to call (the steps it computes, in order): changes held from before k are let go.
  bool owns(std::uint64_t k);

 private:
  struct Change {
    std::uint64_t from;  ///< the first step the list holds for
    bool owner;
  };
  std::string name_;
  std::uint64_t until_ = 0;      // of the previous RunUntil
  std::vector<Change> changes_;  // by `from`, nondecreasing; the first holds now
};

}  // namespace dobcsim::services
