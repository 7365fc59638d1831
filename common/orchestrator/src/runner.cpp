#include "dobcsim/orchestrator/runner.h"

#include "dobcsim/config/readers.h"
#include "dobcsim/record/atomic_file.h"
#include "dobcsim/record/metrics.h"
#include "dobcsim/orchestrator/link_report.h"
#include "dobcsim/record/network_report.h"
#include "dobcsim/record/step_timing.h"
#include "dobcsim/orchestrator/recorder.h"
#include "dobcsim/orchestrator/supervision.h"

#include <nlohmann/json.hpp>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

namespace dobcsim::services {
namespace fs = std::filesystem;
using namespace runtime;
using Clock = std::chrono::steady_clock;

namespace {
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A run "progresses" only if at least this many steps are recorded within stall_timeout (one record batch): a
// lockstep that crawls (a few steps a second, e.g. a transport thread saturated) is a stall, not progress. In real
// time the plant makes stall_timeout / h steps in that time: half of that, if it is fewer.
constexpr std::uint64_t kMinProgressRows = 50;

struct Seen {
  Status status;
  Clock::time_point at;
};
}  // namespace

struct Runner::Impl {
  const config::Scenario& s;
  Endpoint& endpoint;
  Launcher& launcher;
  const RunnerOptions& options;
  std::map<std::string, PlannedComponent> running;  // launched (or joined) and expected alive
  std::vector<RunCommand::Member> members;          // whom the plant may obey
  std::map<std::string, Seen> seen;
  std::map<std::string, RunCommand::Binding> bound;  // admitted member → the participant it was admitted as
  std::vector<RunCommand::Binding> refused;          // participants that claimed a member's name
  /// Participants of members that have exited, with their bindings: a late status is ignored, but their last samples
  /// are still theirs (an observer stopped by the timeline sends its last record rows as it exits, and the runner may
  /// see the exit before those rows).
  std::map<std::string, RunCommand::Binding> retired;
  std::vector<TopicDrops> own_drops;                 // what the runner itself dropped
  std::map<std::string, std::string> exited;  // name → how
  std::set<std::string> expected_exit;        // stopped or killed by the timeline
  std::set<std::string> killed;               // of those, the ones killed (SIGKILL): any other exit is noted
  std::set<std::string> joining;              // started (or appeared) and not yet a member
  std::size_t next_event = 0;
  record::PartialFile csv;  // recording.csv.partial until the end of the run
  bool csv_lost = false;    // a row could not be written: the file is never renamed to recording.csv
  Recorder recorder;
  SupervisionMachine machine;  // the phases (supervision.h); the plant may publish samples < machine.hold_step()
  const Clock::time_point epoch = Clock::now();
  std::vector<std::string> missing;  // who is not ready, as the last facts found
  std::uint64_t acted_at = 0;        // the step of the last hold the runner acted at
  std::uint64_t command_seq = 0;
  RunCommand last_command;
  Clock::time_point started = Clock::now();
  double loop_seconds = 0.0;  // from the release to the last row recorded (0 if the run did not complete)
  Clock::time_point last_progress = Clock::now();
  Clock::time_point last_print = Clock::now();
  // The runner's own loop: when a tick comes more than a third of the heartbeat timeout after the one before (the
  // runner was stopped, or starved), `listening_since` restarts, and no component is blamed for a silence the runner
  // did not listen to (scripts/chaos --kinds stall-runner).
  Clock::time_point last_tick = Clock::now();
  Clock::time_point listening_since = Clock::now();
  Clock::time_point last_command_sent = Clock::now();
  std::uint64_t rows_at_last_progress = 0;
  std::string verdict;
  std::string fault_reason;  // the verdict without its note on the rows recorded (fault())
  bool interrupted = false;  // a stop signal ended the run (kExitInterrupted, unless something else failed first)
  bool failed = false;
  std::uint64_t fail_step = 0;  // the step the run failed at: the plant's last reported step, or the rows recorded
  std::vector<std::string> notes;  // things worth saying that are not failures (a controller failed over)
  struct PendingFault {
    InjectedFault fault;
    bool done = false;
  };
  std::vector<PendingFault> pending_faults;
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  int last_decile = -1;
  const bool timing = (options.timing || s.run.timing) && launcher.kind() != LaunchKind::External;
  std::set<std::string> launched;  // every component the launcher started (timing: each leaves its figures)

  Impl(const config::Scenario& scenario, Endpoint& ep, Launcher& l, const RunnerOptions& o)
      : s(scenario), endpoint(ep), launcher(l), options(o),
        csv(remove_earlier_outputs(o.out_dir) / "recording.csv"), recorder(scenario, &csv),
        machine(SupervisionLimits{scenario.time.steps, scenario.run.start_timeout, scenario.run.stall_timeout, 5.0}) {
    for (const auto& f : o.faults) pending_faults.push_back({f, false});
    for (const auto& c : initial_components(s)) running[c.name] = c;
    for (const auto& c : s.controllers) {
      if (c.launch == config::Launch::Start) members.push_back({c.name, c.strength, supervised(c.name)});
    }
  }

  // metrics.json, metrics.partial.json, network.csv, run.json, timing.json and timing/ of an earlier run in the same
  // folder must not pass for this run's (the recording's PartialFile removes the earlier recording.csv).
  static const fs::path& remove_earlier_outputs(const fs::path& dir) {
    for (const char* f : {"metrics.json", "metrics.partial.json", "network.csv", "run.json", "timing.json"}) {
      std::error_code ec;
      fs::remove(dir / f, ec);
      if (ec) throw record::FileWriteError(dir / f, "remove the earlier", ec.value());
    }
    std::error_code ec;
    fs::remove_all(record::timing_folder(dir), ec);  // an earlier run's components' files
    if (ec) throw record::FileWriteError(record::timing_folder(dir), "remove the earlier", ec.value());
    return dir;
  }

  // A controller the runner itself starts (not by hand, not elsewhere): it sees its exit and confirms the death.
  bool supervised(const std::string& name) const {
    for (const auto& c : s.controllers) {
      if (c.name == name) return c.launch != config::Launch::Manual && launcher.kind() != LaunchKind::External;
    }
    return false;
  }

  std::string who(const std::string& name) const {
    std::string role = "component";
    for (const auto& c : plan_components(s)) {
      if (c.name == name) role = std::string(role_name(c.role));
    }
    std::string pid = launcher.describe(name);
    if (name == kPlantName && s.plant.fmu) {  // what runs in it: the FMU a stall or a crash is in
      pid += (pid.empty() ? "" : ", ") + std::string("FMU ") + std::filesystem::path(s.plant.fmu->path).filename().string();
    }
    return (role == name ? role : role + " '" + name + "'") + (pid.empty() ? "" : " (" + pid + ")");
  }

  std::string step_note() const {
    const auto rows = recorder.rows_written();
    if (csv_lost) {
      return "; " + csv.current_path().filename().string() + " keeps " +
             (rows == 0 ? std::string("no step") : "steps 0–" + std::to_string(rows - 1) + " of " + std::to_string(s.time.steps)) +
             " (whole rows) and is not renamed to recording.csv";
    }
    return rows == 0 ? "; no step was recorded"
                     : "; the recording keeps steps 0–" + std::to_string(rows - 1) + " of " + std::to_string(s.time.steps);
  }

  // After a failure: the rows the components sent as they stopped (a failing component flushes its partial batch,
  // the others theirs on the abort) may still be queued or on their way. Join them (records only, until none has
  // come for 200 ms), so that the recording keeps every step all of them completed, and say so in the verdict.
  void join_last_rows() {
    const auto before = recorder.rows_written();
    while (auto ev = endpoint.inbox().pop_until(Clock::now() + std::chrono::milliseconds(200))) {
      const auto* d = std::get_if<Delivery>(&*ev);
      if (d != nullptr && std::holds_alternative<RecordBatch>(d->message)) on_event(*ev);  // errors: csv_lost, as in the run
    }
    if (recorder.rows_written() != before) verdict = fault_reason + step_note();
  }

  void fault(const std::string& why) {
    if (failed) return;
    failed = true;
    fault_reason = why;
    fail_step = recorder.rows_written();
    if (const auto it = seen.find(kPlantName); it != seen.end()) fail_step = std::max(fail_step, it->second.status.step);
    fail_step = std::min(fail_step, s.time.steps);
    verdict = why + step_note();
  }

  // A run's output could not be kept: the run fails even if it had already failed for another reason.
  void output_fault(const std::string& why) {
    if (failed) {
      verdict += "; and " + why + step_note();
      return;
    }
    fault(why);
  }

  void send(RunCommandKind kind, std::uint64_t until, const std::string& reason) {
    last_command.seq = ++command_seq;
    last_command.kind = kind;
    last_command.until_step = until;
    last_command.reason = reason;
    last_command.controllers = members;
    last_command.members.clear();
    for (const auto& [name, b] : bound) last_command.members.push_back(b);
    last_command.refused = refused;
    endpoint.publish(last_command);
    last_command_sent = Clock::now();
  }

  PlannedComponent planned(const std::string& name) const {
    for (const auto& c : plan_components(s)) {
      if (c.name == name) return c;
    }
    throw std::invalid_argument("the scenario has no component named '" + name + "'");
  }

  bool is_controller(const std::string& name) const {
    for (const auto& c : s.controllers) {
      if (c.name == name) return true;
    }
    return false;
  }
  std::size_t live_members() const {
    std::size_t n = 0;
    for (const auto& m : members) n += exited.count(m.name) == 0 ? 1 : 0;
    return n;
  }

  void on_child_exit(const LocalEvent& l) {
    exited[l.name] = l.text;
    running.erase(l.name);
    if (const auto b = bound.find(l.name); b != bound.end()) {  // a later start of the same component binds anew
      retired[b->second.identity] = b->second;
      bound.erase(b);
    }
    if (machine.phase() == Phase::Finishing && l.code == 0) return;
    if (expected_exit.count(l.name) != 0) {  // the timeline stopped or killed it: said if it ended otherwise
      const bool as_asked = killed.count(l.name) != 0 ? l.code == 128 + SIGKILL : (l.code == kExitOk || l.code == kExitStopped);
      if (!as_asked) {
        notes.push_back(who(l.name) + " was " + (killed.count(l.name) != 0 ? "killed" : "stopped") + " by the timeline and " + l.text);
        std::fprintf(stderr, "\n[%s] %s\n", s.name.c_str(), notes.back().c_str());
      }
      return;
    }
    const auto it = seen.find(l.name);
    const std::string why = it != seen.end() && it->second.status.state == ComponentState::Failed ? ": " + it->second.status.message
                                                                                                 : std::string();
    if (is_controller(l.name) && live_members() > 0 && why.empty()) {
      notes.push_back(who(l.name) + " " + l.text + " during the run; the plant failed over to the next live controller");
      std::fprintf(stderr, "\n[%s] %s\n", s.name.c_str(), notes.back().c_str());
      // Its death is confirmed: drop it from the plant's list (the plant does not fail over on a lease alone).
      std::erase_if(members, [&](const auto& m) { return m.name == l.name; });
      if (command_seq > 0) send(last_command.kind, last_command.until_step, "controller " + l.name + " ended");
      return;
    }
    if (is_observer(l.name) && why.empty() && standby_covers(l.name)) {
      notes.push_back(who(l.name) + " " + l.text + " during the run; its controllers fell over to their standby observers");
      std::fprintf(stderr, "\n[%s] %s\n", s.name.c_str(), notes.back().c_str());
      try {
        recorder.observer_ended(l.name);  // its cells are empty from the first row it had not reported
      } catch (const record::FileWriteError& e) {
        csv_lost = true;
        fault(std::string("could not keep the recording: ") + e.what());
      }
      if (command_seq > 0) send(last_command.kind, last_command.until_step, "observer " + l.name + " ended");
      return;
    }
    fault(who(l.name) + " " + l.text + why + (is_controller(l.name) ? " and no other controller is alive" : ""));
  }

  bool is_observer(const std::string& name) const {
    return std::any_of(s.observers.begin(), s.observers.end(), [&](const auto& o) { return o.name == name; });
  }
  // Every controller still running that reads `observer` lists a standby observer that is still running.
  bool standby_covers(const std::string& observer) const {
    for (const auto& c : s.controllers) {
      if (running.count(c.name) == 0) continue;
      const auto list = c.observers();
      if (std::find(list.begin(), list.end(), observer) == list.end()) continue;
      const bool covered = std::any_of(list.begin(), list.end(), [&](const auto& o) { return o != observer && running.count(o) != 0; });
      if (!covered) return false;
    }
    return true;
  }

  TopicDrops& own(Topic topic) {
    for (auto& d : own_drops) {
      if (d.topic == topic) return d;
    }
    own_drops.push_back({topic, 0, 0});
    return own_drops.back();
  }

  bool is_refused(const std::string& participant) const {
    return std::any_of(refused.begin(), refused.end(), [&](const auto& r) { return r.identity == participant; });
  }

  // A member the runner may admit under `name`: one it runs (launched, or a manual controller), not yet exited.
  bool admissible(const std::string& name) const {
    if (running.count(name) != 0) return true;
    for (const auto& c : s.controllers) {
      if (c.name == name && c.launch == config::Launch::Manual && exited.count(name) == 0) return true;
    }
    return false;
  }

  // Admission: the first status of a member binds its name to the participant that sent it — for a component
  // the runner launched as a process, only if the status comes from that process. Anyone else claiming a
  // member's name (or a name the run does not have) is refused: the run command tells it to leave.
  bool admit(const Status& st, const std::string& participant) {
    if (is_refused(participant) || retired.count(participant) != 0) return false;
    const auto it = bound.find(st.name);
    if (it != bound.end() && it->second.identity == participant) return true;
    std::string why;
    if (it != bound.end()) {
      why = "the run already has " + who(st.name);
    } else if (!admissible(st.name)) {
      why = "the run has no such member waiting to join";
    } else if (const int pid = launcher.pid_of(st.name); pid > 0 && pid != st.pid) {
      why = "it is not the process the runner started (pid " + std::to_string(pid) + ")";
    } else {
      bound[st.name] = {st.name, st.role, participant};
      announce_members("admission of " + st.name);  // it opens its data endpoints when it reads that it is a member
      return true;
    }
    refused.push_back({st.name, st.role, participant});
    notes.push_back("refused a " + std::string(role_name(st.role)) + " named '" + st.name + "' (pid " + std::to_string(st.pid) +
                    "): " + why);
    std::fprintf(stderr, "\n[%s] %s\n", s.name.c_str(), notes.back().c_str());
    announce_members("refusal");  // tell it now
    return false;
  }

  // The members changed: before the start an Admit command, after it the current command again (a new seq; every
  // command carries the whole state).
  void announce_members(const std::string& why) {
    if (machine.phase() == Phase::Starting) {
      send(RunCommandKind::Admit, 0, why);
    } else if (command_seq > 0) {
      send(last_command.kind, last_command.until_step, last_command.reason);
    }
  }

  void on_status(const Status& st, const std::string& participant) {
    if (!admit(st, participant)) return;
    const bool first = seen.count(st.name) == 0;
    seen[st.name] = {st, Clock::now()};
    if (st.state == ComponentState::Failed) fault(who(st.name) + " failed: " + st.message);
    // A controller started by hand (launch: manual) joins at the next step boundary.
    if (first && st.role == Role::Controller && running.count(st.name) == 0 && exited.count(st.name) == 0) {
      bool manual = false;
      for (const auto& c : s.controllers) manual = manual || (c.name == st.name && c.launch == config::Launch::Manual);
      if (!manual) return;
      running[st.name] = find_component(s, Role::Controller, st.name);
      joining.insert(st.name);
      std::fprintf(stderr, "\n[%s] controller '%s' appeared (pid %d): it joins at the next step boundary\n", s.name.c_str(),
                   st.name.c_str(), st.pid);
      if (machine.hold(seconds(Clock::now()))) send(RunCommandKind::RunUntil, machine.hold_step(), "join of " + st.name);
    }
  }

  void on_event(const Event& ev) {
    if (const auto* d = std::get_if<Delivery>(&ev)) {
      if (const auto* st = std::get_if<Status>(&d->message)) {
        on_status(*st, d->participant);
        return;
      }
      if (!bound_writer(d->participant, topic_of(d->message))) {
        ++own(topic_of(d->message)).unbound;
        return;
      }
      try {
        recorder.on_message(d->message);
      } catch (const record::FileWriteError& e) {
        csv_lost = true;
        fault(std::string("could not keep the recording: ") + e.what());
      } catch (const std::exception& e) {
        fault(std::string("recording failed: ") + e.what());
      }
    } else if (const auto* r = std::get_if<Rejected>(&ev)) {
      if (!bound_writer(r->participant, r->topic)) {
        ++own(r->topic).malformed;  // not a member's output: counted, never fatal
        return;
      }
      fault("the runner rejected a sample on " + std::string(topic_name(r->topic)) + " from " + who(member_of(r->participant)) +
            ": " + r->reason);
    } else if (const auto* l = std::get_if<LocalEvent>(&ev)) {
      if (l->kind == LocalEvent::Kind::StopRequested) {
        interrupted = true;
        fault("interrupted (" + l->text + ")");
      } else if (l->kind == LocalEvent::Kind::TransportError) {
        fault("the runner's transport callback for " + l->name + " failed (" + std::to_string(l->code) + " so far): " + l->text);
      } else {
        on_child_exit(*l);
      }
    }
  }

  std::string member_of(const std::string& participant) const {
    for (const auto& [name, b] : bound) {
      if (b.identity == participant) return name;
    }
    return "?";
  }
  bool bound_writer(const std::string& participant, Topic topic) const {
    const auto writes = [&](const RunCommand::Binding& b) {
      const auto w = endpoint_spec(b.role, b.name).writes;
      return std::find(w.begin(), w.end(), topic) != w.end();
    };
    for (const auto& [name, b] : bound) {
      if (b.identity == participant) return writes(b);
    }
    const auto r = retired.find(participant);
    return r != retired.end() && writes(r->second);
  }

  std::vector<EndpointSpec> specs() const {
    std::vector<EndpointSpec> v;
    for (const auto& [name, c] : running) v.push_back(c.endpoint());
    v.push_back(endpoint.spec());
    return v;
  }

  /// Components that are not ready, or whose endpoints have not matched all the peers they must.
  std::vector<std::string> not_ready() const {
    std::vector<std::string> out;
    const auto all = specs();
    // Whom each endpoint short of peers has not matched: a peer that reported nothing, or is short itself.
    const auto runner_matches = endpoint.matches();
    const auto have = [&](const std::string& name) -> const std::vector<EndpointMatch>* {
      if (name == endpoint.spec().name) return &runner_matches;
      const auto it = seen.find(name);
      return it == seen.end() ? nullptr : &it->second.status.matches;
    };
    const auto label = [&](const std::string& name) {
      if (name == endpoint.spec().name) return std::string("the runner");
      const auto w = who(name);  // without the pid: "plant", "observer 'dob'"
      return w.substr(0, w.find(" ("));
    };
    for (const auto& [name, c] : running) {
      const auto it = seen.find(name);
      if (it == seen.end()) {
        out.push_back(who(name) + ": no status received");
        continue;
      }
      for (const auto& m : unmatched_peers(c.endpoint(), all, have, label)) out.push_back(who(name) + ": " + m);
    }
    for (const auto& m : unmatched_peers(endpoint.spec(), all, have, label)) out.push_back("runner: " + m);
    return out;
  }

  // A start or join that timed out through a discovery server names it; nobody discovered at all points at it.
  std::string discovery_note() const {
    if (options.discovery_server.empty()) return {};
    bool none = seen.empty();
    for (const auto& m : endpoint.matches()) none = none && m.matched == 0;
    return "; discovery is through the server " + options.discovery_server + " (--discovery-server)" +
           (none ? ", and no participant of the run was discovered through it (is a Fast DDS discovery server, "
                   "fast-discovery-server -i 0, running at " + options.discovery_server + " and reachable from every host?)"
                 : std::string());
  }

  static std::string join(const std::vector<std::string>& v) {
    std::string out;
    for (const auto& x : v) out += (out.empty() ? "" : "; ") + x;
    return out;
  }

  std::uint64_t min_progress_rows() const {
    if (s.run.mode != config::RunMode::Realtime) return kMinProgressRows;
    const double paced = 0.5 * s.run.stall_timeout / s.time.step;
    return std::max<std::uint64_t>(1, std::min<std::uint64_t>(kMinProgressRows, static_cast<std::uint64_t>(paced)));
  }

  std::uint64_t next_hold() const { return next_event < s.timeline.size() ? s.timeline[next_event].step : s.time.steps + 1; }

  void print_progress(bool final) {
    if (!options.progress) return;
    const auto rows = recorder.rows_written();
    const auto N = s.time.steps;
    const double el = seconds_since(started);
    const double rate = el > 0 ? static_cast<double>(rows) / el : 0.0;
    const double pct = 100.0 * static_cast<double>(rows) / static_cast<double>(N);
    const int decile = static_cast<int>(pct / 10.0);
    if (!tty && !final && decile == last_decile) return;
    last_decile = decile;
    const double eta = rate > 0 ? static_cast<double>(N - rows) / rate : 0.0;
    std::string extra;
    if (s.run.mode == config::RunMode::Realtime) {
      if (const auto it = seen.find(kPlantName); it != seen.end()) {
        const auto& st = it->second.status.stats;
        char buf[160];
        std::snprintf(buf, sizeof buf, " · latency p50 %.3f p99 %.3f max %.3f ms · %llu misses", st.latency_p50_ms,
                      st.latency_p99_ms, st.latency_max_ms, static_cast<unsigned long long>(st.deadline_misses));
        extra = buf;
      }
    }
    std::fprintf(stderr, "%s[%s] step %llu/%llu (%5.1f%%) t = %.3f s · %.0f steps/s · %s %.1f s%s%s", tty ? "\r" : "",
                 s.name.c_str(), static_cast<unsigned long long>(rows), static_cast<unsigned long long>(N), pct,
                 s.time.time_of(rows), rate, final ? "took" : "ETA", final ? el : eta, extra.c_str(), tty && !final ? "" : "\n");
    std::fflush(stderr);
  }

  // The plant holds before sample hold_step: act on the timeline events at that step (or on joins).
  void act_at_hold(std::uint64_t hold_step) {
    std::vector<std::string> started_now;  // controllers the timeline starts here
    while (next_event < s.timeline.size() && s.timeline[next_event].step == hold_step) {
      const auto& e = s.timeline[next_event++];
      using K = config::TimelineEvent::Kind;
      if (e.kind == K::Disturbance) continue;  // the generator has it already
      std::fprintf(stderr, "\n[%s] t = %g s (step %llu): %s %s\n", s.name.c_str(), e.at, static_cast<unsigned long long>(e.step),
                   e.kind == K::Start ? "start" : e.kind == K::Stop ? "stop" : "kill", e.target.c_str());
      if (e.kind == K::Start) {
        const auto c = planned(e.target);
        running[c.name] = c;
        joining.insert(c.name);
        killed.erase(c.name);  // a new process: how it ends is judged by its own stop or kill
        launched.insert(c.name);
        launcher.start(c);
        if (is_controller(c.name)) started_now.push_back(c.name);
      } else {
        expected_exit.insert(e.target);
        if (e.kind == K::Kill) killed.insert(e.target);
        launcher.signal(e.target, e.kind == K::Kill ? SIGKILL : SIGTERM);
        std::erase_if(members, [&](const auto& m) { return m.name == e.target; });
        running.erase(e.target);
        joining.erase(e.target);  // started at this same instant: it never joins
      }
    }
    // A controller that reads an observer cannot run once every observer it lists has ended (killed, or stopped,
    // before this step): said now, not after a stall waiting for its first command.
    for (const auto& name : started_now) {
      const auto list = s.controller(name).observers();
      if (list.empty() || std::any_of(list.begin(), list.end(), [&](const auto& o) { return running.count(o) != 0; })) continue;
      std::string names;
      for (const auto& o : list) names += (names.empty() ? "'" : ", '") + o + "'";
      fault("the timeline starts controller '" + name + "' at step " + std::to_string(hold_step) + " (t = " +
            config::format_double(s.time.time_of(hold_step)) + " s), but no observer it reads runs any more (" + names +
            (list.size() > 1 ? " have" : " has") + " ended)");
      return;
    }
  }

  double seconds(Clock::time_point t) const { return std::chrono::duration<double>(t - epoch).count(); }

  // What the supervision's phase reads (supervision.h); who is not ready is kept for the messages.
  SupervisionFacts facts(Clock::time_point now) {
    SupervisionFacts f;
    f.now = seconds(now);
    f.since_start = std::chrono::duration<double>(now - started).count();
    f.since_progress = std::chrono::duration<double>(now - last_progress).count();
    const auto phase = machine.phase();
    if (phase == Phase::Starting || phase == Phase::Joining) {
      missing = not_ready();
      f.ready = missing.empty();
    }
    for (const auto& name : expected_exit) f.exits_done = f.exits_done && (exited.count(name) != 0 || launcher.kind() == LaunchKind::External);
    if (const auto plant = seen.find(kPlantName); plant != seen.end()) {
      f.plant_holds = plant->second.status.state == ComponentState::Paused;
      f.plant_step = plant->second.status.step;
    }
    f.complete = recorder.complete();
    f.all_exited = all_exited();
    return f;
  }

  void tick() {
    const auto now = Clock::now();
    if (now - last_tick > options.heartbeat_timeout / 3) listening_since = now;
    last_tick = now;
    const auto phase = machine.phase();
    if (phase == Phase::Starting) {
      if (command_seq > 0 && now - last_command_sent > std::chrono::milliseconds(250)) {  // an admission may be lost
        endpoint.publish(last_command);
        last_command_sent = now;
      }
    } else if (phase != Phase::Finishing && phase != Phase::Done) {
      // Progress = kMinProgressRows more rows (or every row left before the next hold / the end).
      const auto rows = recorder.rows_written();
      const std::uint64_t target = std::min<std::uint64_t>(machine.hold_step(), s.time.steps);
      const std::uint64_t left = target > rows_at_last_progress ? target - rows_at_last_progress : 1;
      if (rows >= rows_at_last_progress + std::min(min_progress_rows(), left)) {
        rows_at_last_progress = rows;
        last_progress = now;
      }
      if (now - last_print > std::chrono::milliseconds(500)) {
        print_progress(false);
        last_print = now;
      }
      if (now - last_command_sent > std::chrono::seconds(1)) {  // repeat: harmless, and it reaches late joiners
        endpoint.publish(last_command);
        last_command_sent = now;
      }
      for (auto& f : pending_faults) {
        if (!f.done && recorder.rows_written() >= f.fault.at_step) {
          launcher.signal(f.fault.name, f.fault.signal);
          f.done = true;
        }
      }
      for (const auto& [name, st] : seen) {
        if (exited.count(name) == 0 && running.count(name) != 0 && now - std::max(st.at, listening_since) > options.heartbeat_timeout) {
          fault(who(name) + " stopped answering: no heartbeat for " +
                config::format_double(std::chrono::duration<double>(now - st.at).count()) + " s (last at step " +
                std::to_string(st.status.step) + ")");
          return;
        }
      }
    }
    supervise(now);
  }

  // Takes the transition the facts call for and carries out its action.
  void supervise(Clock::time_point now) {  // by value: acting takes time
    using A = SupervisionAction;
    const auto t = machine.next(facts(now), next_hold());
    switch (t.action) {
      case A::Stay:
      case A::Done: return;
      case A::Release:
        send(RunCommandKind::RunUntil, t.hold_step, "start");
        started = now;
        last_progress = now;
        return;
      case A::FailStart:
        fault("the components did not start within " + config::format_double(s.run.start_timeout) + " s: " + join(missing) +
              discovery_note());
        return;
      case A::FailHold:
        fault("the plant did not hold at a step boundary within " + config::format_double(s.run.stall_timeout) + " s");
        return;
      case A::ActAtHold:
        acted_at = t.hold_step;
        act_at_hold(t.hold_step);
        now = Clock::now();
        machine.begin_joining(seconds(now));
        supervise(now);  // joining: released at once if nothing has to start or exit
        return;
      case A::Resume:
        for (const auto& name : joining) {
          for (const auto& c : s.controllers) {
            if (c.name == name) members.push_back({c.name, c.strength, supervised(c.name)});
          }
        }
        joining.clear();
        if (live_members() == 0) {
          fault("the timeline left the plant without a controller at step " + std::to_string(acted_at));
          return;
        }
        send(RunCommandKind::RunUntil, t.hold_step, "resume");
        last_progress = now;
        return;
      case A::FailJoin:
        fault("a component did not join within " + config::format_double(s.run.start_timeout) + " s: " + join(missing) +
              discovery_note());
        return;
      case A::FailStall: {
        std::string states;
        for (const auto& [name, st] : seen) {
          if (exited.count(name)) continue;
          states += "; " + name + " at step " + std::to_string(st.status.step) + " (" + std::string(state_name(st.status.state)) +
                    (st.status.message.empty() ? "" : ", waiting for " + st.status.message) + ")";
        }
        fault("no progress for " + config::format_double(s.run.stall_timeout) + " s (fewer than " +
              std::to_string(min_progress_rows()) + " steps recorded, at step " + std::to_string(recorder.rows_written()) +
              "); the recorder waits for " + recorder.waiting_for() + states);
        return;
      }
      case A::Finish:
        loop_seconds = seconds_since(started);
        print_progress(true);
        send(RunCommandKind::Stop, 0, "complete");
        last_progress = now;
        return;
      case A::StopAll:
        launcher.stop_all(std::chrono::milliseconds(2000));
        return;
    }
  }

  bool all_exited() const { return running.empty(); }

  // Controllers with launch: manual wait for someone to start them: say how (with this run's id and domain).
  void print_join_commands() const {
    for (const auto& c : s.controllers) {
      if (c.launch != config::Launch::Manual) continue;
      std::fprintf(stderr, "[%s] controller '%s' joins when started by hand: dobcsim-controller --scenario %s --name %s "
                   "--domain %d --run-id %s%s\n", s.name.c_str(), c.name.c_str(), (options.out_dir / "scenario.yaml").c_str(),
                   c.name.c_str(), options.domain, options.run_id.c_str(),
                   options.pki_dir.empty() ? "" : (" --pki " + options.pki_dir.string()).c_str());
    }
  }

  RunResult run() {
    print_join_commands();
    if (timing) {
      fs::create_directories(record::timing_folder(options.out_dir));
      launcher.time_components(record::timing_folder(options.out_dir));
    } else if (options.timing || s.run.timing) {
      std::fprintf(stderr, "[%s] note: timing does not apply to components started elsewhere (--external): no timing.json\n",
                   s.name.c_str());
    }
    for (const auto& [name, c] : running) {
      launched.insert(name);
      launcher.start(c);
    }
    started = Clock::now();
    while (!failed && machine.phase() != Phase::Done) {
      // In-process components run here (InlineLauncher); while they have work the runner only takes what is queued.
      const bool busy = launcher.pump();
      const auto until = std::min(Clock::now() + std::chrono::milliseconds(50), launcher.next_deadline());
      if (auto ev = busy ? endpoint.inbox().try_pop() : endpoint.inbox().pop_until(until)) {
        on_event(*ev);
        for (int i = 0; i < 256 && !failed; ++i) {  // drain what is queued before the supervision checks
          auto more = endpoint.inbox().try_pop();
          if (!more) break;
          on_event(*more);
        }
      }
      if (failed) break;
      tick();
    }
    if (options.progress && tty && machine.phase() != Phase::Done) std::fputc('\n', stderr);
    if (failed) {
      try {
        send(RunCommandKind::Abort, 0, verdict);
      } catch (...) {
      }
      launcher.stop_all(std::chrono::milliseconds(2000));
      join_last_rows();
    }
    RunResult result;
    // Keep the data, each file checked: the recording (whole rows, also of a failed run) becomes recording.csv only
    // if every row reached the disk; metrics.json only for a complete run, metrics.partial.json (over the rows
    // recorded, "complete": false) for a failed one; then run.json with the verdict and the quality.
    if (!csv_lost) {
      try {
        csv.commit();
        result.files.push_back(csv.final_path());
      } catch (const record::FileWriteError& e) {
        csv_lost = true;
        output_fault(std::string("could not keep the recording: ") + e.what());
      }
    }
    const bool realtime = s.run.mode == config::RunMode::Realtime;
    if (realtime && !s.network.empty()) {
      for (const auto& l : realtime_links()) std::fprintf(stderr, "[%s] link %s\n", s.name.c_str(), describe(l).c_str());
    }
    if (!failed) {
      auto m = recorder.metrics().metrics();  // accumulated as the rows were written (recorder.h)
      try {
        // In real time the links' figures are what their receivers measured (run.json "network"), not a replay.
        if (!s.network.empty() && !realtime) {
          m.links = record::link_figures(s);
          record::write_file_atomic_streamed(options.out_dir / "network.csv", [&](const auto& append) { record::network_csv(s, append); });
          result.files.push_back(options.out_dir / "network.csv");
        }
        record::write_file_atomic(options.out_dir / "metrics.json", record::metrics_json(m, s.name));
        result.files.push_back(options.out_dir / "metrics.json");
      } catch (const record::FileWriteError& e) {
        output_fault(std::string("could not write the metrics: ") + e.what());
      }
    } else {
      write_partial_metrics(result);
    }
    result.rows = recorder.rows_written();
    result.wall_seconds = seconds_since(started);
    result.loop_seconds = loop_seconds;
    if (const auto it = seen.find(kPlantName); it != seen.end()) result.stats = it->second.status.stats;
    const auto quality = judge_quality(result.stats);
    const bool degraded = !failed && quality.degraded;
    const bool accepted = degraded && (options.accept_degraded || s.run.quality.accept);
    result.exit_code = failed ? (interrupted ? kExitInterrupted : kExitFailed) : degraded && !accepted ? kExitDegraded : kExitOk;
    result.headline = failed ? "FAILED" : degraded ? (accepted ? "DEGRADED (accepted)" : "DEGRADED") : "OK";
    const std::string completed = "completed " + std::to_string(result.rows) + " steps in " +
                                  config::format_double(std::round(result.wall_seconds * 1000) / 1000) + " s";
    result.verdict = failed ? verdict : degraded ? quality.figures + "; " + completed : completed;
    result.status = failed ? "failed" : degraded && !accepted ? "degraded" : "ok";
    if (timing) write_timing(result);
    try {
      write_run_json(result, quality, accepted);
      result.files.push_back(options.out_dir / "run.json");
    } catch (const record::FileWriteError& e) {
      result.verdict = (failed ? result.verdict + "; and " : std::string()) + "could not write the verdict: " + e.what();
      result.exit_code = kExitFailed;
      result.headline = "FAILED";
    }
    return result;
  }

  // timing.json from the components' timing/<name>.json (every component has ended: the launcher waited), in the
  // scenario's order; then the folder goes. Never a fault: timing is about the run, not of it.
  void write_timing(RunResult& result) {
    const fs::path folder = record::timing_folder(options.out_dir);
    std::vector<record::TimingSummary> figures;
    std::vector<std::string> absent;  // launched, no figures
    bool all_read = true;
    for (const auto& c : plan_components(s)) {
      if (launched.count(c.name) == 0) continue;
      const fs::path file = record::timing_file(folder, c.name);
      std::error_code ec;
      if (!fs::exists(file, ec)) {
        absent.push_back(c.name);
        continue;
      }
      try {
        std::ifstream in(file, std::ios::binary);
        std::stringstream text;
        text << in.rdbuf();
        figures.push_back(record::parse_timing_component(text.str()));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "[%s] timing: %s: %s\n", s.name.c_str(), file.c_str(), e.what());
        absent.push_back(c.name);
        all_read = false;
      }
    }
    try {
      record::write_file_atomic(options.out_dir / "timing.json", record::timing_json(figures, absent));
      result.files.push_back(options.out_dir / "timing.json");
    } catch (const record::FileWriteError& e) {
      std::fprintf(stderr, "[%s] could not write the timing: %s\n", s.name.c_str(), e.what());
      return;
    }
    if (all_read) {
      std::error_code ec;
      fs::remove_all(folder, ec);
    }
    std::string line;  // said even without the progress line: it was asked for
    char buf[200];
    for (const auto& f : figures) {
      std::snprintf(buf, sizeof buf, "%s%s %.3g µs (p99 %.3g µs)", line.empty() ? "" : "; ", f.name.c_str(), f.mean * 1e6, f.p99 * 1e6);
      line += buf;
    }
    for (const auto& m : absent) line += (line.empty() ? "" : "; ") + m + " (no figures)";
    std::fprintf(stderr, "[%s] compute per step (timing.json): %s\n", s.name.c_str(), line.c_str());
  }

  // A failed run: the metrics over the rows it recorded, in metrics.partial.json (never metrics.json, which only a
  // complete run has): the same keys, and "complete": false, the step and time it failed at, what was recorded, and
  // null for the window's figures when no recorded row falls in the window. network.csv as for a complete run.
  void write_partial_metrics(RunResult& result) {
    // The rows the recording file holds: a row joined but not written (the write failed) is not the run's.
    // (The recorder's metrics take a row once its write succeeded: they are over exactly these rows.)
    const auto& acc = recorder.metrics();
    const std::uint64_t rows = std::min<std::uint64_t>(recorder.rows_written(), acc.samples());
    nlohmann::ordered_json j;
    try {
      if (rows > 0) {
        const auto m = acc.metrics();
        j = nlohmann::ordered_json::parse(record::metrics_json(m, s.name));
      } else {
        j = {{"scenario", s.name}, {"samples", 0}, {"window", {s.metrics.window_start, s.time.duration}},
             {"states", nlohmann::ordered_json::array()}, {"inputs", nlohmann::ordered_json::array()},
             {"estimates", nlohmann::ordered_json::object()}, {"switches", nlohmann::ordered_json::array()}};
      }
    } catch (const std::exception& e) {
      notes.push_back(std::string("no partial metrics: ") + e.what());
      return;
    }
    const double t_last = rows > 0 ? acc.last_t() : 0.0;  // [s]
    const bool window_recorded = rows > 0 && t_last >= s.metrics.window_start - 1e-12;
    if (!window_recorded) {  // no recorded row in [window_start, T]: the window's figures do not exist (not 0)
      for (const char* list : {"states", "inputs"}) {
        for (auto& f : j[list]) f["peak_abs"] = f["rms"] = nullptr;
      }
    }
    j["complete"] = false;
    j["failed_at"] = {{"step", fail_step}, {"t", s.time.time_of(fail_step)}};
    j["recorded"] = {{"rows", rows}, {"t", rows > 0 ? nlohmann::ordered_json{acc.first_t(), t_last} : nlohmann::ordered_json(nullptr)}};
    j["window_recorded"] = window_recorded ? nlohmann::ordered_json{s.metrics.window_start, t_last} : nlohmann::ordered_json(nullptr);
    j["verdict"] = verdict;
    try {
      if (!s.network.empty()) {
        record::write_file_atomic_streamed(options.out_dir / "network.csv", [&](const auto& append) { record::network_csv(s, append); });
        result.files.push_back(options.out_dir / "network.csv");
      }
      record::write_file_atomic(options.out_dir / "metrics.partial.json", j.dump(2) + "\n");
      result.files.push_back(options.out_dir / "metrics.partial.json");
      result.partial_metrics = true;
    } catch (const record::FileWriteError& e) {
      output_fault(std::string("could not write the partial metrics: ") + e.what());
    }
  }

  struct Quality {
    bool degraded = false;
    std::string figures;  // the reasons, for the verdict line
    nlohmann::ordered_json json;
  };

  // The run's quality (run.json "quality"): a real-time run against run.quality's thresholds — deadline misses over
  // the steps, the longest run of consecutive held inputs after start-up (the rows before the first command that came
  // in time; a held row's controller column ends in " (held)"), and the plant's latency p99. Lockstep: always ok.
  Quality judge_quality(const LoopStats& st) const {
    Quality q;
    const auto& th = s.run.quality;
    const double max_p99_ms = th.max_latency_p99.value_or(s.time.step / 2) * 1000.0;
    auto& j = q.json;
    if (s.run.mode != config::RunMode::Realtime) {
      j["verdict"] = "ok";
      j["reasons"] = nlohmann::ordered_json::array();
      j["why"] = "lockstep: the plant waits for every command, so no deadline can be missed and no input is held; the "
                 "results are the loop's exactly (modelled network delay and loss are part of the scenario)";
      return q;
    }
    const auto& h = recorder.held_inputs();  // tallied row by row as the rows were joined (recorder.h)
    const std::uint64_t held_rows = h.held, startup = h.startup, longest = h.longest, longest_at = h.longest_at;
    const bool started_up = h.started_up;
    const std::uint64_t steps = std::max<std::uint64_t>(1, recorder.rows_written());
    const double miss_fraction = static_cast<double>(st.deadline_misses) / static_cast<double>(steps);
    std::vector<std::string> reasons;
    char buf[320];
    if (miss_fraction > th.max_miss_fraction) {
      std::snprintf(buf, sizeof buf, "deadline misses %.3g %% of steps (%llu of %llu; at most %.3g %%, run.quality.max_miss_fraction)",
                    100.0 * miss_fraction, static_cast<unsigned long long>(st.deadline_misses), static_cast<unsigned long long>(steps),
                    100.0 * th.max_miss_fraction);
      reasons.push_back(buf);
    }
    if (!started_up && h.rows > 0) {
      reasons.push_back("no command came in time: every one of the " + std::to_string(h.rows) + " steps recorded held its input");
    } else if (static_cast<std::int64_t>(longest) > th.max_held_steps) {
      std::snprintf(buf, sizeof buf, "an input held for %llu consecutive steps from step %llu (t = %.6g s; at most %lld, run.quality.max_held_steps)",
                    static_cast<unsigned long long>(longest), static_cast<unsigned long long>(longest_at), s.time.time_of(longest_at),
                    static_cast<long long>(th.max_held_steps));
      reasons.push_back(buf);
    }
    if (st.samples > 0 && st.latency_p99_ms > max_p99_ms) {
      std::snprintf(buf, sizeof buf, "latency p99 %.3g ms (max %.3g ms; at most %.3g ms, run.quality.max_latency_p99)", st.latency_p99_ms,
                    st.latency_max_ms, max_p99_ms);
      reasons.push_back(buf);
    }
    q.degraded = !reasons.empty();
    for (const auto& r : reasons) q.figures += (q.figures.empty() ? "" : "; ") + r;
    j["verdict"] = q.degraded ? "degraded" : "ok";
    j["reasons"] = reasons;
    j["thresholds"] = {{"max_miss_fraction", th.max_miss_fraction},
                       {"max_held_steps", th.max_held_steps},
                       {"max_latency_p99_ms", max_p99_ms}};
    j["measured"] = {{"steps", steps},
                     {"deadline_misses", st.deadline_misses},
                     {"miss_fraction", miss_fraction},
                     {"held_steps", held_rows},
                     {"startup_steps", startup},
                     {"max_held_run", longest},
                     {"max_held_run_at", {{"step", longest_at}, {"t", s.time.time_of(longest_at)}}},
                     {"latency_samples", st.samples},
                     {"latency_p50_ms", st.latency_p50_ms},
                     {"latency_p99_ms", st.latency_p99_ms},
                     {"latency_max_ms", st.latency_max_ms}};
    return q;
  }

  // run.json "signals": every column of recording.csv → {name, unit}, from the scenario's `signals` (declared names,
  // and for ucmd, d̂ and ŵ the names of u, d and w with "commanded" or "estimate (OBSERVER)"); undeclared: the
  // column's own name and no unit.
  nlohmann::ordered_json signals_json() const {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    const auto add = [&](const std::string& column, const std::string& name, const std::string& unit) {
      j[column] = {{"name", name}, {"unit", unit}};
    };
    const auto vector = [&](const std::string& prefix, const std::vector<config::SignalName>& declared, Eigen::Index size,
                            const std::string& suffix) {
      for (Eigen::Index i = 0; i < size; ++i) {
        const std::string column = prefix + std::to_string(i + 1);
        const auto k = static_cast<std::size_t>(i);
        if (k < declared.size()) {
          add(column, declared[k].name + suffix, declared[k].unit);
        } else {
          add(column, column, "");
        }
      }
    };
    const auto& m = s.plant.model;
    const auto& sig = s.signals;
    add("step", "step", "");
    add("t", "t", "s");
    vector("x", sig.x, m.states(), "");
    vector("y", sig.y, m.outputs(), "");
    vector("u", sig.u, m.inputs(), "");
    vector("ucmd", sig.u, m.inputs(), " commanded");
    add("controller", "controller", "");
    vector("d", sig.d, s.disturbance.V.rows(), "");
    vector("w", sig.w, s.disturbance.W.rows(), "");
    for (const auto& o : s.observers) {
      vector(o.name + ".dhat", sig.d, s.disturbance.V.rows(), " estimate (" + o.name + ")");
      vector(o.name + ".what", sig.w, s.disturbance.W.rows(), " estimate (" + o.name + ")");
    }
    return j;
  }

  // Real time: the modelled links, configured beside measured (the receivers' last reports).
  std::vector<MeasuredLink> realtime_links() const {
    std::vector<LinkReport> reports;
    for (const auto& [name, st] : seen) reports.insert(reports.end(), st.status.links.begin(), st.status.links.end());
    return measured_links(s, reports);
  }

  nlohmann::ordered_json realtime_network_json() const {
    nlohmann::ordered_json links = nlohmann::ordered_json::array();
    for (const auto& l : realtime_links()) {
      nlohmann::ordered_json j;
      j["link"] = l.link;
      j["kind"] = std::string(net::to_string(l.kind));
      j["configured"] = {{"delay_mean_ms", 1e3 * l.configured_delay_mean},
                         {"delay_max_ms", 1e3 * l.configured_delay_max},
                         {"loss_rate", l.configured_loss_rate}};
      if (l.measured) {
        const auto& r = *l.measured;
        j["measured"] = {{"sent", r.sent},
                         {"delivered", r.delivered},
                         {"lost", r.lost},
                         {"late", r.late},
                         {"unarrived", r.unarrived},
                         {"loss_rate", l.measured_loss_rate()},
                         {"delay_ms", {{"mean", r.delay_mean_ms}, {"p50", r.delay_p50_ms}, {"p99", r.delay_p99_ms}, {"max", r.delay_max_ms}}},
                         {"transport_mean_ms", r.transport_mean_ms}};
      } else {
        j["measured"] = nullptr;
        j["why"] = l.kind == net::LinkKind::DisturbanceToPlant
                       ? "applied by the plant's model to segments that come ahead of time, exactly as in lockstep"
                       : "its receiver sent no report";
      }
      links.push_back(std::move(j));
    }
    return {{"seed", s.network.seed},
            {"clock", "steady (monotonic): each sample held from its reception r_k to r_k + tau_k; delays from the sender's write"},
            {"links", links}};
  }

  void write_run_json(const RunResult& result, const Quality& quality, bool accepted) const {
    nlohmann::ordered_json j;
    j["scenario"] = s.name;
    j["description"] = s.description;
    j["run_id"] = options.run_id;
    j["domain"] = options.domain;
    j["status"] = result.status;  // ok | failed | degraded (a degraded run accepted is ok, its quality degraded)
    j["verdict"] = result.verdict;
    j["notes"] = notes;
    // Which metrics file this run has: metrics.json (complete), metrics.partial.json (failed: over the rows recorded)
    j["metrics"] = !failed ? nlohmann::ordered_json("metrics.json")
                           : result.partial_metrics ? nlohmann::ordered_json("metrics.partial.json") : nlohmann::ordered_json(nullptr);
    if (failed) j["failed_at"] = {{"step", fail_step}, {"t", s.time.time_of(fail_step)}};
    auto q = quality.json;
    if (quality.degraded && !failed) q["accepted"] = accepted;
    j["quality"] = q;
    j["mode"] = s.run.mode == config::RunMode::Lockstep ? "lockstep" : "realtime";
    j["security"] = options.pki_dir.empty() ? nlohmann::ordered_json{{"enabled", false}}
                                            : nlohmann::ordered_json{{"enabled", true}, {"pki", options.pki_dir.string()}};
    j["rows"] = result.rows;
    j["steps"] = s.time.steps;
    j["wall_seconds"] = result.wall_seconds;
    j["steps_per_second"] = result.wall_seconds > 0 ? static_cast<double>(result.rows) / result.wall_seconds : 0.0;
    // The loop alone: from the release to the last row recorded, without the components' exit and the files.
    j["loop_seconds"] = result.loop_seconds;
    j["loop_steps_per_second"] = result.loop_seconds > 0 ? static_cast<double>(result.rows) / result.loop_seconds : 0.0;
    // Samples dropped by every member (its last report) and the runner: per topic, from participants that are not
    // admitted members, and malformed ones from non-members. Never inputs to a result.
    std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> dropped;
    auto add = [&](const std::vector<TopicDrops>& v) {
      for (const auto& d : v) {
        auto& slot = dropped[std::string(topic_name(d.topic))];
        slot.first += d.unbound;
        slot.second += d.malformed;
      }
    };
    for (const auto& [name, st] : seen) add(st.status.drops);
    add(own_drops);
    nlohmann::ordered_json unbound = nlohmann::ordered_json::object(), malformed = nlohmann::ordered_json::object();
    for (const auto& [topic, n] : dropped) {
      if (n.first > 0) unbound[topic] = n.first;
      if (n.second > 0) malformed[topic] = n.second;
    }
    nlohmann::ordered_json refusals = nlohmann::ordered_json::array();
    for (const auto& r : refused) refusals.push_back({{"name", r.name}, {"role", std::string(role_name(r.role))}, {"participant", r.identity}});
    j["dropped"] = {{"unbound", unbound}, {"malformed", malformed}};
    j["refused"] = refusals;
    const auto& st = result.stats;
    j["plant_loop"] = {{"samples", st.samples},
                       {"latency_ms", {{"p50", st.latency_p50_ms}, {"p99", st.latency_p99_ms}, {"max", st.latency_max_ms}}},
                       {"deadline_misses", st.deadline_misses},
                       {"owner_switches", st.owner_switches},
                       {"last_takeover_ms", st.last_takeover_ms}};
    if (s.run.mode == config::RunMode::Realtime && !s.network.empty()) j["network"] = realtime_network_json();
    j["signals"] = signals_json();
    record::write_file_atomic(options.out_dir / "run.json", j.dump(2) + "\n");
  }
};

Runner::Runner(const config::Scenario& scenario, Endpoint& endpoint, Launcher& launcher, RunnerOptions options)
    : scenario_(scenario), endpoint_(endpoint), launcher_(launcher), options_(std::move(options)) {}

RunResult Runner::run() {
  Impl impl(scenario_, endpoint_, launcher_, options_);
  return impl.run();
}

}  // namespace dobcsim::services
