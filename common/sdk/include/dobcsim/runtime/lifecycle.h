#pragma once
// A component's life cycle as a state machine (in the spirit of ROS 2's managed nodes): its states, the events that
// move it, and the one transition each (state, event) pair may take. Pure: no clock, no messages, no I/O; the
// component (component.h) applies an event where it happens and carries out what the new state means. An event the
// table does not list for the current state is refused: apply() throws LifecycleError and nothing changes.
//
//   state                        event      → state          when
//   Starting                     Configure  → Ready          begin(): endpoints made, the service's configure hook ran
//   Ready, Running, Paused, Done Run        → Running        it computed a sample (Done: a source that had sent all
//                                                            it has is run again: the disturbance service re-reports
//                                                            running at each run command, then done)
//   Ready, Running, Paused       Hold       → Paused         it holds before the runner's hold step (the plant)
//   Ready, Running, Paused, Done Complete   → Done           its last sample is done; it stays to re-send until Stop
//   Ready, Running, Paused, Done Drain      → Draining       a stop request while steps before the hold are to do
//   Draining                     Run, Hold, Complete → Draining  it goes on with those steps; taken only if the
//                                                            state it reports could take them (the rows above)
//   Ready … Done, Draining       Finish     → ShuttingDown   its loop ends, for an EndReason (below)
//   Ready … Done, Draining,      Close      → Finalized      end(): its last record rows and status are sent
//     ShuttingDown
//   every state but Failed       Fail       → Failed         an exception in its logic, a rejected sample, a send
//                                                            that failed (also one of end()'s last sends)
//
// Everything else is refused: nothing follows Failed; Starting takes only Configure and Fail; Finalized only Fail;
// ShuttingDown only Close and Fail; Done does not hold.
//
// What it reports (Status::state, the wire ComponentState): Starting, Ready, Running, Paused, Done as themselves;
// Draining and ShuttingDown the last of those; Finalized Done if it ended with EndOfRun, else the last of those;
// Failed Failed. Its exit code follows from the EndReason (util/exit_codes.h).
#include "dobcsim/runtime/messages.h"

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string_view>

namespace dobcsim::runtime {

enum class LifeState : std::uint8_t { Starting, Ready, Running, Paused, Done, Draining, ShuttingDown, Finalized, Failed };
std::string_view life_state_name(LifeState s);

enum class LifeEvent : std::uint8_t { Configure, Run, Hold, Complete, Drain, Finish, Close, Fail };
std::string_view life_event_name(LifeEvent e);

/// Why a component's loop ended.
enum class EndReason : std::uint8_t {
  EndOfRun,  ///< the runner's Stop after the run (or end() called on a live component by its scheduler): exit 0
  Stopped,   ///< a stop request: a timeline stop or kill, a signal (request_stop): kExitStopped
  Aborted,   ///< the runner's Abort: kExitStopped
  Refused,   ///< the runner refused it (it claimed a member's name): kExitBadInput
  Failed,    ///< it failed: kExitFailed
};
std::string_view end_reason_name(EndReason r);
/// The exit code a component that ended for `r` returns.
int exit_code_of(EndReason r);

/// The table: the state `event` takes `from` to, or nothing if it is refused. (Draining's Run, Hold and Complete are
/// listed; Lifecycle::apply() also checks them against the state it reports.)
std::optional<LifeState> lifecycle_next(LifeState from, LifeEvent event);

/// An event the table refuses in the current state (a bug in the component that applied it).
class LifecycleError : public std::logic_error {
 public:
  LifecycleError(LifeState from, LifeEvent event);
  LifeState from() const { return from_; }
  LifeEvent event() const { return event_; }

 private:
  LifeState from_;
  LifeEvent event_;
};

class Lifecycle {
 public:
  LifeState state() const { return state_; }
  /// The wire state (see above).
  ComponentState reported() const;
  /// Why it ended: set by Finish, Close (EndOfRun, unless Finish gave another) and Fail.
  std::optional<EndReason> end_reason() const { return reason_; }
  /// exit_code_of(end_reason()); kExitOk while it has not ended.
  int exit_code() const;
  /// Its loop is over: ShuttingDown, Finalized or Failed.
  bool finished() const;
  bool draining() const { return state_ == LifeState::Draining; }
  bool failed() const { return state_ == LifeState::Failed; }
  /// `event` would be taken now.
  bool allows(LifeEvent event) const;

  /// Takes `event`'s transition. `why`: Finish's reason (ignored by other events). Throws LifecycleError, changing
  /// nothing, if the table refuses it.
  void apply(LifeEvent event, EndReason why = EndReason::EndOfRun);
  /// A service's report of its wire state: Running → Run, Paused → Hold, Done → Complete; Starting, Ready and Failed
  /// are the component's own to report (Configure, Fail) and are refused, as is whatever the table refuses.
  void report(ComponentState s);

 private:
  static std::optional<LifeEvent> event_of(ComponentState s);
  LifeState state_ = LifeState::Starting;
  LifeState live_ = LifeState::Starting;  ///< the last of Starting … Done: what Draining and ShuttingDown report
  std::optional<EndReason> reason_;
};

}  // namespace dobcsim::runtime
