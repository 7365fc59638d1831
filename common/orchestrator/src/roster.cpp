#include "dobcsim/orchestrator/roster.h"

#include "dobcsim/util/exit_codes.h"

#include <signal.h>

#include <algorithm>

namespace dobcsim::services {

std::string_view exit_kind_name(ExitKind kind) {
  switch (kind) {
    case ExitKind::AtFinish: return "at finish";
    case ExitKind::AsAsked: return "as asked";
    case ExitKind::NotAsAsked: return "not as asked";
    case ExitKind::ControllerFailedOver: return "controller failed over";
    case ExitKind::ObserverFailedOver: return "observer failed over";
    case ExitKind::Fatal: return "fatal";
  }
  return "?";
}

Roster::Roster(const config::Scenario& scenario, LaunchKind kind) : s_(scenario), kind_(kind) {
  for (const auto& c : initial_components(s_)) running_[c.name] = c;
  for (const auto& c : s_.controllers) {
    if (c.launch == config::Launch::Start) add_member(c.name);
  }
}

void Roster::add_member(const std::string& controller) {
  for (const auto& c : s_.controllers) {
    if (c.name == controller) members_.push_back({c.name, c.strength, supervised(c.name)});
  }
}

std::size_t Roster::live_members() const {
  return static_cast<std::size_t>(std::count_if(members_.begin(), members_.end(), [&](const auto& m) { return !has_exited(m.name); }));
}

void Roster::start(const PlannedComponent& component) {
  running_[component.name] = component;
  joining_.insert(component.name);
  killed_.erase(component.name);  // a new process: how it ends is judged by its own stop or kill
  launched_.insert(component.name);
}

void Roster::end(const std::string& name, bool kill) {
  expected_exit_.insert(name);
  if (kill) killed_.insert(name);
  std::erase_if(members_, [&](const auto& m) { return m.name == name; });
  running_.erase(name);
  joining_.erase(name);  // started at this same instant: it never joins
}

bool Roster::appear(const std::string& name) {
  if (runs(name) || has_exited(name)) return false;
  const bool manual = std::any_of(s_.controllers.begin(), s_.controllers.end(),
                                  [&](const auto& c) { return c.name == name && c.launch == config::Launch::Manual; });
  if (!manual) return false;
  running_[name] = find_component(s_, runtime::Role::Controller, name);
  joining_.insert(name);
  return true;
}

void Roster::admit_joiners() {
  for (const auto& name : joining_) add_member(name);
  joining_.clear();
}

ExitOutcome Roster::exit(const std::string& name, int code, bool finishing, bool reported_failure) {
  exited_.insert(name);
  running_.erase(name);
  ExitOutcome out;
  if (finishing && code == 0) {
    out.kind = ExitKind::AtFinish;
    return out;
  }
  if (expected_exit_.count(name) != 0) {
    out.killed_by_timeline = killed_.count(name) != 0;
    const bool as_asked = out.killed_by_timeline ? code == 128 + SIGKILL : (code == kExitOk || code == kExitStopped);
    out.kind = as_asked ? ExitKind::AsAsked : ExitKind::NotAsAsked;
    return out;
  }
  if (is_controller(name) && live_members() > 0 && !reported_failure) {
    std::erase_if(members_, [&](const auto& m) { return m.name == name; });  // its death is confirmed
    out.kind = ExitKind::ControllerFailedOver;
    return out;
  }
  if (is_observer(name) && !reported_failure && standby_covers(name)) {
    out.kind = ExitKind::ObserverFailedOver;
    return out;
  }
  out.kind = ExitKind::Fatal;
  out.no_controller_left = is_controller(name);
  return out;
}

bool Roster::exits_done() const {
  if (kind_ == LaunchKind::External) return true;
  return std::all_of(expected_exit_.begin(), expected_exit_.end(), [&](const auto& n) { return has_exited(n); });
}

bool Roster::admissible(const std::string& name) const {
  if (runs(name)) return true;
  return std::any_of(s_.controllers.begin(), s_.controllers.end(), [&](const auto& c) {
    return c.name == name && c.launch == config::Launch::Manual && !has_exited(name);
  });
}

bool Roster::supervised(const std::string& name) const {
  for (const auto& c : s_.controllers) {
    if (c.name == name) return c.launch != config::Launch::Manual && kind_ != LaunchKind::External;
  }
  return false;
}

bool Roster::is_controller(const std::string& name) const {
  return std::any_of(s_.controllers.begin(), s_.controllers.end(), [&](const auto& c) { return c.name == name; });
}

bool Roster::is_observer(const std::string& name) const {
  return std::any_of(s_.observers.begin(), s_.observers.end(), [&](const auto& o) { return o.name == name; });
}

// Every controller still running that reads `observer` lists a standby observer that is still running.
bool Roster::standby_covers(const std::string& observer) const {
  for (const auto& c : s_.controllers) {
    if (!runs(c.name)) continue;
    const auto list = c.observers();
    if (std::find(list.begin(), list.end(), observer) == list.end()) continue;
    if (std::none_of(list.begin(), list.end(), [&](const auto& o) { return o != observer && runs(o); })) return false;
  }
  return true;
}

std::vector<std::string> Roster::ended_observers_of(const std::string& controller) const {
  const auto list = s_.controller(controller).observers();
  if (list.empty() || std::any_of(list.begin(), list.end(), [&](const auto& o) { return runs(o); })) return {};
  return list;
}

}  // namespace dobcsim::services
