// The component life cycle (runtime/lifecycle.h) as a pure machine: every row of its table taken, every other
// (state, event) refused with nothing changed, what each state reports on the wire and the exit code of each end.
#include "dobcsim/runtime/lifecycle.h"
#include "dobcsim/util/exit_codes.h"

#include <gtest/gtest.h>

#include <set>
#include <utility>
#include <vector>

namespace dobcsim::runtime {
namespace {
using S = LifeState;
using E = LifeEvent;

constexpr S kStates[] = {S::Starting, S::Ready,    S::Running,      S::Paused,   S::Done,
                         S::Draining, S::ShuttingDown, S::Finalized, S::Failed};
constexpr E kEvents[] = {E::Configure, E::Run, E::Hold, E::Complete, E::Drain, E::Finish, E::Close, E::Fail};

// A machine brought to `target` by allowed events (Draining and ShuttingDown from Running, Finalized by Close).
Lifecycle in_state(S target) {
  Lifecycle l;
  if (target == S::Starting) return l;
  if (target == S::Failed) {
    l.apply(E::Fail);
    return l;
  }
  l.apply(E::Configure);
  switch (target) {
    case S::Ready: break;
    case S::Running: l.apply(E::Run); break;
    case S::Paused: l.apply(E::Hold); break;
    case S::Done: l.apply(E::Complete); break;
    case S::Draining:
      l.apply(E::Run);
      l.apply(E::Drain);
      break;
    case S::ShuttingDown:
      l.apply(E::Run);
      l.apply(E::Finish, EndReason::Stopped);
      break;
    case S::Finalized:
      l.apply(E::Run);
      l.apply(E::Close);
      break;
    default: break;
  }
  EXPECT_EQ(l.state(), target);
  return l;
}

// The table of lifecycle.h, as the header states it.
const std::vector<std::pair<std::pair<S, E>, S>>& table() {
  static const std::vector<std::pair<std::pair<S, E>, S>> t = [] {
    std::vector<std::pair<std::pair<S, E>, S>> rows = {{{S::Starting, E::Configure}, S::Ready}};
    for (const S s : {S::Ready, S::Running, S::Paused, S::Done}) {
      rows.push_back({{s, E::Run}, S::Running});
      if (s != S::Done) rows.push_back({{s, E::Hold}, S::Paused});
      rows.push_back({{s, E::Complete}, S::Done});
      rows.push_back({{s, E::Drain}, S::Draining});
    }
    for (const E e : {E::Run, E::Hold, E::Complete}) rows.push_back({{S::Draining, e}, S::Draining});
    for (const S s : {S::Ready, S::Running, S::Paused, S::Done, S::Draining}) rows.push_back({{s, E::Finish}, S::ShuttingDown});
    for (const S s : {S::Ready, S::Running, S::Paused, S::Done, S::Draining, S::ShuttingDown}) {
      rows.push_back({{s, E::Close}, S::Finalized});
    }
    for (const S s : kStates) {
      if (s != S::Failed) rows.push_back({{s, E::Fail}, S::Failed});
    }
    return rows;
  }();
  return t;
}

TEST(Lifecycle, TheTableIsTheHeadersEveryRowTakenAndEveryOtherPairRefused) {
  std::set<std::pair<S, E>> allowed;
  for (const auto& [pair, to] : table()) {
    allowed.insert(pair);
    EXPECT_EQ(lifecycle_next(pair.first, pair.second), to)
        << life_state_name(pair.first) << " + " << life_event_name(pair.second);
  }
  for (const S s : kStates) {
    for (const E e : kEvents) {
      if (allowed.count({s, e}) == 0) {
        EXPECT_FALSE(lifecycle_next(s, e).has_value()) << life_state_name(s) << " + " << life_event_name(e) << " is not in the table";
      }
    }
  }
}

TEST(Lifecycle, EachAllowedTransitionIsTakenByTheMachine) {
  for (const auto& [pair, to] : table()) {
    auto l = in_state(pair.first);
    ASSERT_TRUE(l.allows(pair.second)) << life_state_name(pair.first) << " + " << life_event_name(pair.second);
    l.apply(pair.second, EndReason::Aborted);
    EXPECT_EQ(l.state(), to) << life_state_name(pair.first) << " + " << life_event_name(pair.second);
  }
}

TEST(Lifecycle, ARefusedTransitionThrowsNamingStateAndEventAndChangesNothing) {
  for (const S s : kStates) {
    for (const E e : kEvents) {
      if (lifecycle_next(s, e)) continue;
      auto l = in_state(s);
      const auto reported = l.reported();
      const auto reason = l.end_reason();
      EXPECT_FALSE(l.allows(e));
      try {
        l.apply(e);
        ADD_FAILURE() << life_state_name(s) << " + " << life_event_name(e) << " was taken";
      } catch (const LifecycleError& err) {
        EXPECT_EQ(err.from(), s);
        EXPECT_EQ(err.event(), e);
        EXPECT_NE(std::string(err.what()).find("'" + std::string(life_event_name(e)) + "' is not a transition of state '" +
                                               std::string(life_state_name(s)) + "'"),
                  std::string::npos)
            << err.what();
      }
      EXPECT_EQ(l.state(), s);
      EXPECT_EQ(l.reported(), reported);
      EXPECT_EQ(l.end_reason(), reason);
    }
  }
}

TEST(Lifecycle, StartingTakesOnlyConfigureAndFailAndReportsStarting) {
  Lifecycle l;
  EXPECT_EQ(l.state(), S::Starting);
  EXPECT_EQ(l.reported(), ComponentState::Starting);
  EXPECT_FALSE(l.finished());
  EXPECT_THROW(l.report(ComponentState::Running), LifecycleError);  // a sample before begin()
  l.apply(E::Configure);
  EXPECT_EQ(l.reported(), ComponentState::Ready);
  EXPECT_THROW(l.apply(E::Configure), LifecycleError);  // configured once
}

TEST(Lifecycle, ServicesReportRunningPausedAndDoneOnlyWhereTheTableAllows) {
  auto l = in_state(S::Ready);
  l.report(ComponentState::Paused);  // the plant holds before step 0
  EXPECT_EQ(l.reported(), ComponentState::Paused);
  l.report(ComponentState::Running);
  l.report(ComponentState::Running);
  l.report(ComponentState::Paused);
  l.report(ComponentState::Done);
  EXPECT_EQ(l.reported(), ComponentState::Done);
  EXPECT_THROW(l.report(ComponentState::Paused), LifecycleError);  // done does not hold
  l.report(ComponentState::Running);  // the disturbance source re-reports running at a run command, then done
  l.report(ComponentState::Done);
  // Starting, Ready and Failed are the component's own.
  EXPECT_THROW(l.report(ComponentState::Ready), std::logic_error);
  EXPECT_THROW(l.report(ComponentState::Failed), std::logic_error);
  EXPECT_THROW(l.report(ComponentState::Starting), std::logic_error);
  EXPECT_EQ(l.state(), S::Done);
}

TEST(Lifecycle, DrainingGoesOnWithTheStepsAndReportsWhatTheyReport) {
  auto l = in_state(S::Running);
  l.apply(E::Drain);
  EXPECT_TRUE(l.draining());
  EXPECT_FALSE(l.finished());
  EXPECT_EQ(l.reported(), ComponentState::Running);
  l.report(ComponentState::Paused);
  EXPECT_EQ(l.state(), S::Draining);
  EXPECT_EQ(l.reported(), ComponentState::Paused);
  l.report(ComponentState::Done);
  EXPECT_EQ(l.reported(), ComponentState::Done);
  EXPECT_THROW(l.report(ComponentState::Paused), LifecycleError);  // what it reports could not take it
  EXPECT_EQ(l.reported(), ComponentState::Done);
  EXPECT_THROW(l.apply(E::Drain), LifecycleError);  // a second request finishes it instead
  l.apply(E::Finish, EndReason::Stopped);
  EXPECT_EQ(l.state(), S::ShuttingDown);
  EXPECT_EQ(l.reported(), ComponentState::Done);
  EXPECT_EQ(l.exit_code(), kExitStopped);
}

TEST(Lifecycle, EachEndReasonGivesItsExitCodeAndFinalizedReportsDoneOnlyAtTheEndOfTheRun) {
  const std::pair<EndReason, int> ends[] = {{EndReason::EndOfRun, kExitOk},
                                            {EndReason::Stopped, kExitStopped},
                                            {EndReason::Aborted, kExitStopped},
                                            {EndReason::Refused, kExitBadInput}};
  for (const auto& [reason, code] : ends) {
    auto l = in_state(S::Running);
    EXPECT_EQ(l.exit_code(), kExitOk);
    EXPECT_FALSE(l.end_reason().has_value());
    l.apply(E::Finish, reason);
    EXPECT_TRUE(l.finished());
    EXPECT_EQ(l.end_reason(), reason);
    EXPECT_EQ(l.exit_code(), code);
    EXPECT_EQ(l.reported(), ComponentState::Running);  // until end() closes it
    EXPECT_THROW(l.report(ComponentState::Running), LifecycleError);
    EXPECT_THROW(l.apply(E::Finish, reason), LifecycleError);
    l.apply(E::Close);
    EXPECT_EQ(l.state(), S::Finalized);
    EXPECT_EQ(l.end_reason(), reason);
    EXPECT_EQ(l.reported(), reason == EndReason::EndOfRun ? ComponentState::Done : ComponentState::Running)
        << end_reason_name(reason);
    EXPECT_EQ(exit_code_of(reason), code);
  }
}

TEST(Lifecycle, AComponentClosedWhileLiveEndsWithTheRun) {
  // end() on a component whose loop has not ended (a scheduler that ends it, InlineLauncher::stop_all).
  auto l = in_state(S::Paused);
  l.apply(E::Close);
  EXPECT_EQ(l.end_reason(), EndReason::EndOfRun);
  EXPECT_EQ(l.reported(), ComponentState::Done);
  EXPECT_EQ(l.exit_code(), kExitOk);
}

TEST(Lifecycle, FailedIsFinalAndReportsFailedFromEveryState) {
  for (const S s : kStates) {
    if (s == S::Failed) continue;
    auto l = in_state(s);
    l.apply(E::Fail);
    EXPECT_TRUE(l.failed());
    EXPECT_TRUE(l.finished());
    EXPECT_EQ(l.reported(), ComponentState::Failed) << life_state_name(s);
    EXPECT_EQ(l.end_reason(), EndReason::Failed);
    EXPECT_EQ(l.exit_code(), kExitFailed);
    for (const E e : kEvents) EXPECT_FALSE(l.allows(e)) << life_event_name(e);
  }
}

}  // namespace
}  // namespace dobcsim::runtime
