// Whom the plant obeys as one controller reads it from the runner's commands (services/controller_ownership.h):
// the strongest of the list, and from which step a new list holds for it.
#include "dobcsim/services/controller_ownership.h"

#include <gtest/gtest.h>

namespace dobcsim::services {
namespace {
using Members = std::vector<runtime::RunCommand::Member>;

const Members kRobustOnly = {{"robust", 10, true}};
const Members kBoth = {{"robust", 10, true}, {"dobc", 20, true}};

TEST(ControllerOwnership, TheStrongestOwnsTiesGoToTheNameThatSortsFirst) {
  EXPECT_EQ(strongest({}), nullptr);
  EXPECT_EQ(strongest(kBoth)->name, "dobc");
  EXPECT_EQ(strongest({{"b", 5, false}, {"a", 5, false}, {"c", 1, false}})->name, "a");
}

TEST(ControllerOwnership, NothingIsOwnedBeforeTheFirstList) {
  OwnershipSchedule robust("robust");
  EXPECT_FALSE(robust.owns(0));
  robust.on_run_until(10000, kRobustOnly);  // the start: at once
  EXPECT_TRUE(robust.owns(0));
}

TEST(ControllerOwnership, AResumeAfterAHoldHoldsFromTheHoldStepHoweverFarTheControllerLags) {
  OwnershipSchedule robust("robust");
  robust.on_run_until(10000, kRobustOnly);  // start: run until the hold at 10000
  EXPECT_TRUE(robust.owns(9990));
  robust.on_run_until(15000, kBoth);  // resume after the hold: dobc owns from 10000
  EXPECT_TRUE(robust.owns(9995));    // behind the plant: steps before the hold were still its own
  EXPECT_TRUE(robust.owns(9999));
  EXPECT_FALSE(robust.owns(10000));
  EXPECT_FALSE(robust.owns(14000));
  robust.on_run_until(20001, kRobustOnly);  // dobc killed at the hold at 15000: robust takes over there
  EXPECT_FALSE(robust.owns(14999));
  EXPECT_TRUE(robust.owns(15000));

  OwnershipSchedule dobc("dobc");  // the joiner reads its first list at the resume
  dobc.on_run_until(15000, kBoth);
  EXPECT_TRUE(dobc.owns(10000));
}

TEST(ControllerOwnership, AListChangedWhileTheLoopRunsHoldsAtOnce) {
  OwnershipSchedule robust("robust");
  robust.on_run_until(20001, kBoth);
  EXPECT_FALSE(robust.owns(7999));
  robust.on_run_until(20001, kRobustOnly);  // dobc crashed: the runner resends the command without it
  EXPECT_TRUE(robust.owns(8000));
}

TEST(ControllerOwnership, AHoldRequestedAndAResumeFromItHoldAtOnce) {
  // A controller started by hand: RunUntil(0) holds the plant wherever it is, then the resume lists the joiner.
  OwnershipSchedule robust("robust");
  robust.on_run_until(20001, kRobustOnly);
  EXPECT_TRUE(robust.owns(4000));
  robust.on_run_until(0, kRobustOnly);
  robust.on_run_until(20001, kBoth);  // from the plant's hold, which is this owner's next step
  EXPECT_FALSE(robust.owns(4001));
}

TEST(ControllerOwnership, AChangeNeverHoldsFromBeforeOneScheduledAndTheLaterListForAStepWins) {
  OwnershipSchedule robust("robust");
  robust.on_run_until(10000, kRobustOnly);
  robust.on_run_until(15000, kBoth);        // from 10000
  robust.on_run_until(15000, kRobustOnly);  // dobc crashed at once after the resume: from 10000 too, not earlier
  EXPECT_TRUE(robust.owns(9000));
  EXPECT_TRUE(robust.owns(10000));
  EXPECT_TRUE(robust.owns(12000));
}

}  // namespace
}  // namespace dobcsim::services
