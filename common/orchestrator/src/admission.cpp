#include "dobcsim/orchestrator/admission.h"

#include "dobcsim/runtime/wiring.h"

#include <algorithm>

namespace dobcsim::services {

AdmissionResult Admission::admit(const std::string& name, runtime::Role role, int pid, const std::string& participant,
                                 bool admissible, int launched_pid) {
  AdmissionResult r;
  if (is_refused(participant) || retired_.count(participant) != 0) return r;  // Ignored
  const auto it = bound_.find(name);
  if (it != bound_.end() && it->second.identity == participant) {
    r.decision = AdmissionDecision::Member;
    return r;
  }
  if (it != bound_.end()) {
    r.reason = RefusalReason::NameTaken;
  } else if (!admissible) {
    r.reason = RefusalReason::NotWaiting;
  } else if (launched_pid > 0 && launched_pid != pid) {
    r.reason = RefusalReason::NotTheProcess;
    r.launched_pid = launched_pid;
  } else {
    bound_[name] = {name, role, participant};
    r.decision = AdmissionDecision::Admitted;
    return r;
  }
  refused_.push_back({name, role, participant});
  r.decision = AdmissionDecision::Refused;
  return r;
}

void Admission::retire(const std::string& name) {
  if (const auto b = bound_.find(name); b != bound_.end()) {
    retired_[b->second.identity] = b->second;
    bound_.erase(b);
  }
}

bool Admission::is_refused(const std::string& participant) const {
  return std::any_of(refused_.begin(), refused_.end(), [&](const auto& r) { return r.identity == participant; });
}

bool Admission::bound_writer(const std::string& participant, runtime::Topic topic) const {
  const auto writes = [&](const runtime::RunCommand::Binding& b) {
    const auto w = runtime::endpoint_spec(b.role, b.name).writes;
    return std::find(w.begin(), w.end(), topic) != w.end();
  };
  for (const auto& [name, b] : bound_) {
    if (b.identity == participant) return writes(b);
  }
  const auto r = retired_.find(participant);
  return r != retired_.end() && writes(r->second);
}

std::string Admission::member_of(const std::string& participant) const {
  for (const auto& [name, b] : bound_) {
    if (b.identity == participant) return name;
  }
  return "?";
}

std::vector<runtime::RunCommand::Binding> Admission::bindings() const {
  std::vector<runtime::RunCommand::Binding> v;
  v.reserve(bound_.size());
  for (const auto& [name, b] : bound_) v.push_back(b);
  return v;
}

}  // namespace dobcsim::services
