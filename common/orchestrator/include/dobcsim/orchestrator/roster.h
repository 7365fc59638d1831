#pragma once
// The runner's roster: who runs, who has exited and how, who joins, and whom the plant may obey. Pure: no clock, no
// messages, no processes; the runner (runner.cpp) tells it what happened and acts on what it answers.
//
//   event                                   running  joining  members  exited  expected exit
//   construction                            initial  –        the controllers launched at the start (launch: start)
//   timeline start of C (start())           + C      + C      –        –       (a kill of C before is forgotten)
//   timeline stop / kill of C (end())       − C      − C      − C      –       + C (killed: judged by SIGKILL)
//   a manual controller appears (appear())  + C      + C      –        –       –
//   the joiners are admitted (admit_joiners())  –    cleared  + the controllers that were joining
//   C exits (exit())                        − C      –        − C if the plant failed over to another controller
//
// What an exit means (exit(): ExitKind), checked in this order:
//   AtFinish              the run is finishing and C exited with 0
//   AsAsked / NotAsAsked  the timeline stopped or killed C: as asked is exit 0 or kExitStopped for a stop, death by
//                         SIGKILL for a kill; anything else is said (a note), never a fault
//   ControllerFailedOver  C is a controller, reported no failure, and another member is alive: the plant fails over
//   ObserverFailedOver    C is an observer, reported no failure, and every running controller that reads it lists a
//                         standby observer that still runs
//   Fatal                 anything else: the run fails (no_controller_left: C was a controller and none is alive)
#include "dobcsim/config/scenario.h"
#include "dobcsim/orchestrator/launcher.h"
#include "dobcsim/runtime/messages.h"
#include "dobcsim/services/service_factory.h"

#include <cstddef>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace dobcsim::services {

enum class ExitKind { AtFinish, AsAsked, NotAsAsked, ControllerFailedOver, ObserverFailedOver, Fatal };
std::string_view exit_kind_name(ExitKind kind);

struct ExitOutcome {
  ExitKind kind = ExitKind::Fatal;
  bool killed_by_timeline = false;  ///< AsAsked / NotAsAsked: it was a kill (else a stop)
  bool no_controller_left = false;  ///< Fatal: a controller, and no other controller is alive
};

class Roster {
 public:
  /// The components started at the beginning (initial_components), and the controllers launched with them as the
  /// plant's members. `kind`: a controller is supervised (its exit is seen, so the plant drops it on its death
  /// rather than on a lease) unless it is started by hand or the launcher is External.
  Roster(const config::Scenario& scenario, LaunchKind kind);

  const std::map<std::string, PlannedComponent>& running() const { return running_; }
  bool runs(const std::string& name) const { return running_.count(name) != 0; }
  bool has_exited(const std::string& name) const { return exited_.count(name) != 0; }
  /// Every component the runner launched (the initial ones once launch_all() said so, and each start()).
  const std::set<std::string>& launched() const { return launched_; }
  void mark_launched(const std::string& name) { launched_.insert(name); }
  /// Whom the plant may obey (the run command's controllers), in the order they became members.
  const std::vector<runtime::RunCommand::Member>& members() const { return members_; }
  std::size_t live_members() const;

  void start(const PlannedComponent& component);
  void end(const std::string& name, bool kill);
  /// A controller's first status while it is not running: true (it joins at the next boundary) if it is a manual
  /// controller that has not exited.
  bool appear(const std::string& name);
  void admit_joiners();
  ExitOutcome exit(const std::string& name, int code, bool finishing, bool reported_failure);

  /// Every component the timeline stopped or killed has exited (with an External launcher no exit is seen: true).
  bool exits_done() const;
  bool all_exited() const { return running_.empty(); }
  /// A member the runner may admit under `name`: one it runs, or a manual controller that has not exited.
  bool admissible(const std::string& name) const;
  bool supervised(const std::string& name) const;
  bool is_controller(const std::string& name) const;
  bool is_observer(const std::string& name) const;
  /// The observers `controller` reads, when it reads some and none of them runs any more (else empty).
  std::vector<std::string> ended_observers_of(const std::string& controller) const;

 private:
  bool standby_covers(const std::string& observer) const;
  void add_member(const std::string& controller);

  const config::Scenario& s_;
  LaunchKind kind_;
  std::map<std::string, PlannedComponent> running_;  // launched (or joined) and expected alive
  std::vector<runtime::RunCommand::Member> members_;
  std::set<std::string> exited_;
  std::set<std::string> expected_exit_;  // stopped or killed by the timeline
  std::set<std::string> killed_;         // of those, the ones killed (SIGKILL)
  std::set<std::string> joining_;        // started (or appeared) and not yet a member
  std::set<std::string> launched_;
};

}  // namespace dobcsim::services
