#include "dobcsim/runtime/lifecycle.h"

#include "dobcsim/util/exit_codes.h"

#include <string>

namespace dobcsim::runtime {

namespace {
using S = LifeState;
using E = LifeEvent;

struct Row {
  S from;
  E event;
  S to;
};

// The table of lifecycle.h, one row per allowed (state, event).
constexpr Row kTable[] = {
    {S::Starting, E::Configure, S::Ready},
    {S::Ready, E::Run, S::Running},
    {S::Running, E::Run, S::Running},
    {S::Paused, E::Run, S::Running},
    {S::Done, E::Run, S::Running},
    {S::Ready, E::Hold, S::Paused},
    {S::Running, E::Hold, S::Paused},
    {S::Paused, E::Hold, S::Paused},
    {S::Ready, E::Complete, S::Done},
    {S::Running, E::Complete, S::Done},
    {S::Paused, E::Complete, S::Done},
    {S::Done, E::Complete, S::Done},
    {S::Ready, E::Drain, S::Draining},
    {S::Running, E::Drain, S::Draining},
    {S::Paused, E::Drain, S::Draining},
    {S::Done, E::Drain, S::Draining},
    {S::Draining, E::Run, S::Draining},
    {S::Draining, E::Hold, S::Draining},
    {S::Draining, E::Complete, S::Draining},
    {S::Ready, E::Finish, S::ShuttingDown},
    {S::Running, E::Finish, S::ShuttingDown},
    {S::Paused, E::Finish, S::ShuttingDown},
    {S::Done, E::Finish, S::ShuttingDown},
    {S::Draining, E::Finish, S::ShuttingDown},
    {S::Ready, E::Close, S::Finalized},
    {S::Running, E::Close, S::Finalized},
    {S::Paused, E::Close, S::Finalized},
    {S::Done, E::Close, S::Finalized},
    {S::Draining, E::Close, S::Finalized},
    {S::ShuttingDown, E::Close, S::Finalized},
    {S::Starting, E::Fail, S::Failed},
    {S::Ready, E::Fail, S::Failed},
    {S::Running, E::Fail, S::Failed},
    {S::Paused, E::Fail, S::Failed},
    {S::Done, E::Fail, S::Failed},
    {S::Draining, E::Fail, S::Failed},
    {S::ShuttingDown, E::Fail, S::Failed},
    {S::Finalized, E::Fail, S::Failed},
};

bool live(S s) { return s == S::Starting || s == S::Ready || s == S::Running || s == S::Paused || s == S::Done; }

ComponentState wire(S s) {
  switch (s) {
    case S::Starting: return ComponentState::Starting;
    case S::Ready: return ComponentState::Ready;
    case S::Running: return ComponentState::Running;
    case S::Paused: return ComponentState::Paused;
    case S::Done: return ComponentState::Done;
    default: return ComponentState::Failed;  // not a live state: callers map those themselves
  }
}
}  // namespace

std::string_view life_state_name(LifeState s) {
  switch (s) {
    case S::Starting: return "starting";
    case S::Ready: return "ready";
    case S::Running: return "running";
    case S::Paused: return "paused";
    case S::Done: return "done";
    case S::Draining: return "draining";
    case S::ShuttingDown: return "shutting down";
    case S::Finalized: return "finalized";
    case S::Failed: return "failed";
  }
  return "?";
}

std::string_view life_event_name(LifeEvent e) {
  switch (e) {
    case E::Configure: return "configure";
    case E::Run: return "run";
    case E::Hold: return "hold";
    case E::Complete: return "complete";
    case E::Drain: return "drain";
    case E::Finish: return "finish";
    case E::Close: return "close";
    case E::Fail: return "fail";
  }
  return "?";
}

std::string_view end_reason_name(EndReason r) {
  switch (r) {
    case EndReason::EndOfRun: return "end of run";
    case EndReason::Stopped: return "stopped";
    case EndReason::Aborted: return "aborted";
    case EndReason::Refused: return "refused";
    case EndReason::Failed: return "failed";
  }
  return "?";
}

int exit_code_of(EndReason r) {
  switch (r) {
    case EndReason::EndOfRun: return kExitOk;
    case EndReason::Stopped:
    case EndReason::Aborted: return kExitStopped;
    case EndReason::Refused: return kExitBadInput;
    case EndReason::Failed: return kExitFailed;
  }
  return kExitFailed;
}

std::optional<LifeState> lifecycle_next(LifeState from, LifeEvent event) {
  for (const auto& r : kTable) {
    if (r.from == from && r.event == event) return r.to;
  }
  return std::nullopt;
}

LifecycleError::LifecycleError(LifeState from, LifeEvent event)
    : std::logic_error("component life cycle: '" + std::string(life_event_name(event)) + "' is not a transition of state '" +
                       std::string(life_state_name(from)) + "'"),
      from_(from),
      event_(event) {}

ComponentState Lifecycle::reported() const {
  switch (state_) {
    case S::Failed: return ComponentState::Failed;
    case S::Finalized: return reason_ == EndReason::EndOfRun ? ComponentState::Done : wire(live_);
    case S::Draining:
    case S::ShuttingDown: return wire(live_);
    default: return wire(state_);
  }
}

int Lifecycle::exit_code() const { return reason_ ? exit_code_of(*reason_) : kExitOk; }

bool Lifecycle::finished() const { return state_ == S::ShuttingDown || state_ == S::Finalized || state_ == S::Failed; }

bool Lifecycle::allows(LifeEvent event) const {
  if (!lifecycle_next(state_, event)) return false;
  if (state_ != S::Draining || (event != E::Run && event != E::Hold && event != E::Complete)) return true;
  return lifecycle_next(live_, event).has_value();  // what it reports must be able to take it
}

void Lifecycle::apply(LifeEvent event, EndReason why) {
  if (!allows(event)) throw LifecycleError(state_, event);
  const S to = *lifecycle_next(state_, event);
  if (state_ == S::Draining && to == S::Draining) {
    live_ = *lifecycle_next(live_, event);  // the steps before the hold go on
    return;
  }
  switch (event) {
    case E::Finish: reason_ = why; break;
    case E::Close:
      if (!reason_) reason_ = EndReason::EndOfRun;
      break;
    case E::Fail: reason_ = EndReason::Failed; break;
    default: break;
  }
  state_ = to;
  if (live(to)) live_ = to;
}

std::optional<LifeEvent> Lifecycle::event_of(ComponentState s) {
  switch (s) {
    case ComponentState::Running: return E::Run;
    case ComponentState::Paused: return E::Hold;
    case ComponentState::Done: return E::Complete;
    default: return std::nullopt;
  }
}

void Lifecycle::report(ComponentState s) {
  const auto event = event_of(s);
  if (!event) {
    throw std::logic_error("component life cycle: a service reported '" + std::string(state_name(s)) +
                           "', which only the component itself enters");
  }
  apply(*event);
}

}  // namespace dobcsim::runtime
