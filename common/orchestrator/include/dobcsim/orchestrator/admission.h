#pragma once
// The runner's admission of a run's members: which DDS participant speaks for which member. Pure: no clock, no
// messages; the runner (runner.cpp) hands it each status's sender and announces what changed.
//
// The first status of a member binds its name to the participant that sent it. For a component the runner launched
// as a process, only if the status comes from that process (its pid). Anyone else claiming a member's name, or a name
// the run has no member waiting for, is refused: the run command lists it, and it must leave. When a member exits,
// its participant is retired: a late status from it is ignored, but its last samples are still its own (an observer
// stopped by the timeline sends its last record rows as it exits, and the runner may see the exit before them).
//
//   status from participant P claiming name N        decision   reason
//   P was refused or retired before                   Ignored    –
//   N is bound to P                                   Member     –
//   N is bound to another participant                 Refused    NameTaken
//   the runner has no member N waiting                Refused    NotWaiting
//   the runner launched N as pid p, the status says q Refused    NotTheProcess (p)
//   otherwise                                         Admitted   – (N is bound to P; announce the members)
#include "dobcsim/runtime/messages.h"

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace dobcsim::services {

enum class AdmissionDecision { Member, Admitted, Refused, Ignored };
enum class RefusalReason { None, NameTaken, NotWaiting, NotTheProcess };

struct AdmissionResult {
  AdmissionDecision decision = AdmissionDecision::Ignored;
  RefusalReason reason = RefusalReason::None;
  int launched_pid = 0;  ///< NotTheProcess: the process the runner started
};

class Admission {
 public:
  /// A status claiming `name` in `role` from `participant` (which says it is process `pid`). `admissible`: the run
  /// has a member `name` waiting to be bound (Roster::admissible); `launched_pid`: the pid the runner started it as
  /// (≤ 0: not a process the runner started, or not started yet).
  AdmissionResult admit(const std::string& name, runtime::Role role, int pid, const std::string& participant, bool admissible,
                        int launched_pid);
  /// `name` has exited: its participant is retired (a later start of the same component binds anew).
  void retire(const std::string& name);

  /// The member (bound now, or retired) that `participant` speaks for writes `topic`.
  bool bound_writer(const std::string& participant, runtime::Topic topic) const;
  /// The member bound to `participant`, or "?".
  std::string member_of(const std::string& participant) const;
  /// Every bound member, by name (the run command's members).
  std::vector<runtime::RunCommand::Binding> bindings() const;
  const std::vector<runtime::RunCommand::Binding>& refused() const { return refused_; }

 private:
  bool is_refused(const std::string& participant) const;
  std::map<std::string, runtime::RunCommand::Binding> bound_;    // member name → the participant it was admitted as
  std::map<std::string, runtime::RunCommand::Binding> retired_;  // participant identity → the binding it had
  std::vector<runtime::RunCommand::Binding> refused_;            // participants that claimed a member's name
};

}  // namespace dobcsim::services
