// The runner's shell: the event loop, the run commands and the launcher's calls, around its pure parts —
// Roster (roster.h: who runs, exits, joins), Admission (admission.h: which participant is which member),
// SupervisionMachine (supervision.h: the phases), HeartbeatWatch and ProgressWatch (watch.h), and the reports
// (run_report.h: quality, run.json, metrics.partial.json). What it decides is theirs; what it does here is I/O.
#include "dobcsim/orchestrator/runner.h"

#include "dobcsim/config/readers.h"
#include "dobcsim/orchestrator/admission.h"
#include "dobcsim/orchestrator/link_report.h"
#include "dobcsim/orchestrator/recorder.h"
#include "dobcsim/orchestrator/roster.h"
#include "dobcsim/orchestrator/run_files.h"
#include "dobcsim/orchestrator/run_report.h"
#include "dobcsim/orchestrator/supervision.h"
#include "dobcsim/orchestrator/watch.h"
#include "dobcsim/record/atomic_file.h"
#include "dobcsim/record/metrics.h"
#include "dobcsim/record/network_report.h"
#include "dobcsim/record/step_timing.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>

namespace dobcsim::services {
namespace fs = std::filesystem;
using namespace runtime;
using Clock = std::chrono::steady_clock;

namespace {
std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : "; ") + x;
  return out;
}

// The progress line on stderr: rewritten in place on a terminal, one line per tenth of the run otherwise.
class ProgressLine {
 public:
  ProgressLine(const config::Scenario& s, bool enabled) : s_(s), enabled_(enabled) {}
  void print(std::uint64_t rows, double elapsed, const LoopStats* plant, bool final) {
    if (!enabled_) return;
    const auto N = s_.time.steps;
    const double rate = elapsed > 0 ? static_cast<double>(rows) / elapsed : 0.0;
    const double pct = 100.0 * static_cast<double>(rows) / static_cast<double>(N);
    const int decile = static_cast<int>(pct / 10.0);
    if (!tty_ && !final && decile == last_decile_) return;
    last_decile_ = decile;
    const double eta = rate > 0 ? static_cast<double>(N - rows) / rate : 0.0;
    std::string extra;
    if (s_.run.mode == config::RunMode::Realtime && plant != nullptr) {
      char buf[160];
      std::snprintf(buf, sizeof buf, " · latency p50 %.3f p99 %.3f max %.3f ms · %llu misses", plant->latency_p50_ms,
                    plant->latency_p99_ms, plant->latency_max_ms, static_cast<unsigned long long>(plant->deadline_misses));
      extra = buf;
    }
    std::fprintf(stderr, "%s[%s] step %llu/%llu (%5.1f%%) t = %.3f s · %.0f steps/s · %s %.1f s%s%s", tty_ ? "\r" : "",
                 s_.name.c_str(), static_cast<unsigned long long>(rows), static_cast<unsigned long long>(N), pct,
                 s_.time.time_of(rows), rate, final ? "took" : "ETA", final ? elapsed : eta, extra.c_str(), tty_ && !final ? "" : "\n");
    std::fflush(stderr);
  }
  /// A run that ends before its last line leaves the cursor on a new line.
  void end_line() const {
    if (enabled_ && tty_) std::fputc('\n', stderr);
  }

 private:
  const config::Scenario& s_;
  bool enabled_;
  const bool tty_ = ::isatty(STDERR_FILENO) == 1;
  int last_decile_ = -1;
};
}  // namespace

namespace {
// The run's state and what every part does with it: the verdict, the run commands. (Each part of the shell is a
// layer over it: the events, the supervision, the run and its outputs.)
struct RunState {
  const config::Scenario& s;
  Endpoint& endpoint;
  Launcher& launcher;
  const RunnerOptions& options;
  const Clock::time_point epoch = Clock::now();
  Roster roster;
  Admission admission;
  std::map<std::string, Status> seen;  // each member's last status
  HeartbeatWatch heartbeats;
  ProgressWatch progress;
  std::vector<TopicDrops> own_drops;  // what the runner itself dropped
  std::size_t next_event = 0;         // the first timeline event not acted on
  std::optional<record::PartialFile> csv;  // recording.csv.partial until the end of the run; none without options.record
  bool csv_lost = false;              // a row could not be written: the file is never renamed to recording.csv
  Recorder recorder;
  SupervisionMachine machine;         // the plant may publish samples < machine.hold_step()
  std::vector<std::string> missing;   // who is not ready, as the last facts found
  std::uint64_t acted_at = 0;         // the step of the last hold the runner acted at
  std::uint64_t command_seq = 0;
  RunCommand last_command;
  Clock::time_point last_command_sent = Clock::now();
  Clock::time_point started = Clock::now();
  Clock::time_point last_print = Clock::now();
  double loop_seconds = 0.0;  // from the release to the last row recorded (0 if the run did not complete)
  // The failure, if any: the first fault wins; an output that cannot be kept is added to it.
  bool failed = false;
  bool interrupted = false;   // a stop signal ended the run (kExitInterrupted, unless something else failed first)
  std::string verdict;
  std::string fault_reason;   // the verdict without its note on the rows recorded
  std::uint64_t fail_step = 0;  // the plant's last reported step, or the rows recorded
  std::vector<std::string> notes;  // things worth saying that are not failures (a controller failed over)
  struct PendingFault {
    InjectedFault fault;
    bool done = false;
  };
  std::vector<PendingFault> pending_faults;
  ProgressLine progress_line;
  const bool timing = (options.timing || s.run.timing) && launcher.kind() != LaunchKind::External;

  RunState(const config::Scenario& scenario, Endpoint& ep, Launcher& l, const RunnerOptions& o)
      : s(scenario), endpoint(ep), launcher(l), options(o), roster(scenario, l.kind()),
        heartbeats(std::chrono::duration<double>(o.heartbeat_timeout).count()), progress(min_progress_rows(scenario)),
        csv(recording_file(o)), recorder(scenario, csv ? &*csv : nullptr),
        machine(SupervisionLimits{scenario.time.steps, scenario.run.start_timeout, scenario.run.stall_timeout, 5.0}),
        progress_line(scenario, o.progress) {
    for (const auto& f : o.faults) pending_faults.push_back({f, false});
  }

  // The earlier run's outputs in the folder removed, then recording.csv.partial opened (unless o.record is false).
  static std::optional<record::PartialFile> recording_file(const RunnerOptions& o) {
    const auto dir = remove_earlier_outputs(o.out_dir);
    if (!o.record) return std::nullopt;
    return std::optional<record::PartialFile>(std::in_place, dir / "recording.csv");
  }

  double seconds(Clock::time_point t) const { return std::chrono::duration<double>(t - epoch).count(); }
  double now_s() const { return seconds(Clock::now()); }
  void say(const std::string& note) {
    notes.push_back(note);
    std::fprintf(stderr, "\n[%s] %s\n", s.name.c_str(), note.c_str());
  }

  std::string who(const std::string& name) const {
    std::string role = "component";
    for (const auto& c : plan_components(s)) {
      if (c.name == name) role = std::string(role_name(c.role));
    }
    std::string pid = launcher.describe(name);
    if (name == kPlantName && s.plant.fmu) {  // what runs in it: the FMU a stall or a crash is in
      pid += (pid.empty() ? "" : ", ") + std::string("FMU ") + fs::path(s.plant.fmu->path).filename().string();
    }
    return (role == name ? role : role + " '" + name + "'") + (pid.empty() ? "" : " (" + pid + ")");
  }

  std::string step_note() const {
    const auto rows = recorder.rows_written();
    if (csv_lost) {
      return "; " + csv->current_path().filename().string() + " keeps " +
             (rows == 0 ? std::string("no step") : "steps 0–" + std::to_string(rows - 1) + " of " + std::to_string(s.time.steps)) +
             " (whole rows) and is not renamed to recording.csv";
    }
    if (!csv) {  // --no-recording: the rows were joined into the metrics, no file keeps them
      return rows == 0 ? "; no step was joined (no recording: --no-recording)"
                       : "; steps 0–" + std::to_string(rows - 1) + " of " + std::to_string(s.time.steps) +
                             " were joined (no recording: --no-recording)";
    }
    return rows == 0 ? "; no step was recorded"
                     : "; the recording keeps steps 0–" + std::to_string(rows - 1) + " of " + std::to_string(s.time.steps);
  }

  void fault(const std::string& why) {
    if (failed) return;
    failed = true;
    fault_reason = why;
    fail_step = recorder.rows_written();
    if (const auto it = seen.find(kPlantName); it != seen.end()) fail_step = std::max(fail_step, it->second.step);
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

  void record_lost(const record::FileWriteError& e) {
    csv_lost = true;
    fault(std::string("could not keep the recording: ") + e.what());
  }

  // Every command carries the whole state: the controllers the plant may obey, the admitted members, the refused.
  void send(RunCommandKind kind, std::uint64_t until, const std::string& reason) {
    last_command.seq = ++command_seq;
    last_command.kind = kind;
    last_command.until_step = until;
    last_command.reason = reason;
    last_command.controllers = roster.members();
    last_command.members = admission.bindings();
    last_command.refused = admission.refused();
    endpoint.publish(last_command);
    last_command_sent = Clock::now();
  }
  void resend_current(const std::string& reason) {
    if (command_seq > 0) send(last_command.kind, last_command.until_step, reason);
  }
  // The members changed: before the start an Admit command, after it the current command again (a new seq).
  void announce_members(const std::string& why) {
    if (machine.phase() == Phase::Starting) {
      send(RunCommandKind::Admit, 0, why);
    } else {
      resend_current(last_command.reason);
    }
  }

  const LoopStats* plant_stats() const {
    const auto it = seen.find(kPlantName);
    return it == seen.end() ? nullptr : &it->second.stats;
  }
};

// What comes in: statuses (admission, heartbeats, manual joins), record batches, rejected samples, exits, signals.
struct EventIntake : RunState {
  using RunState::RunState;

  void on_child_exit(const LocalEvent& l) {
    admission.retire(l.name);  // a later start of the same component binds anew
    const auto it = seen.find(l.name);
    const bool reported_failure = it != seen.end() && it->second.state == ComponentState::Failed;
    const auto out = roster.exit(l.name, l.code, machine.phase() == Phase::Finishing, reported_failure);
    switch (out.kind) {
      case ExitKind::AtFinish:
      case ExitKind::AsAsked: return;
      case ExitKind::NotAsAsked:
        say(who(l.name) + " was " + (out.killed_by_timeline ? "killed" : "stopped") + " by the timeline and " + l.text);
        return;
      case ExitKind::ControllerFailedOver:
        say(who(l.name) + " " + l.text + " during the run; the plant failed over to the next live controller");
        resend_current("controller " + l.name + " ended");  // its death is confirmed: the plant drops it
        return;
      case ExitKind::ObserverFailedOver:
        say(who(l.name) + " " + l.text + " during the run; its controllers fell over to their standby observers");
        try {
          recorder.observer_ended(l.name);  // its cells are empty from the first row it had not reported
        } catch (const record::FileWriteError& e) {
          record_lost(e);
        }
        resend_current("observer " + l.name + " ended");
        return;
      case ExitKind::Fatal:
        fault(who(l.name) + " " + l.text + (reported_failure ? ": " + it->second.message : std::string()) +
              (out.no_controller_left ? " and no other controller is alive" : ""));
        return;
    }
  }

  bool admit(const Status& st, const std::string& participant) {
    const auto r = admission.admit(st.name, st.role, st.pid, participant, roster.admissible(st.name), launcher.pid_of(st.name));
    switch (r.decision) {
      case AdmissionDecision::Member: return true;
      case AdmissionDecision::Ignored: return false;
      case AdmissionDecision::Admitted:
        announce_members("admission of " + st.name);  // it opens its data endpoints when it reads that it is a member
        return true;
      case AdmissionDecision::Refused: break;
    }
    const std::string why = r.reason == RefusalReason::NameTaken    ? "the run already has " + who(st.name)
                            : r.reason == RefusalReason::NotWaiting ? std::string("the run has no such member waiting to join")
                                                                    : "it is not the process the runner started (pid " +
                                                                          std::to_string(r.launched_pid) + ")";
    say("refused a " + std::string(role_name(st.role)) + " named '" + st.name + "' (pid " + std::to_string(st.pid) + "): " + why);
    announce_members("refusal");  // tell it now
    return false;
  }

  void on_status(const Status& st, const std::string& participant) {
    if (!admit(st, participant)) return;
    const bool first = seen.count(st.name) == 0;
    seen[st.name] = st;
    heartbeats.heard(st.name, now_s());
    if (st.state == ComponentState::Failed) fault(who(st.name) + " failed: " + st.message);
    // A controller started by hand (launch: manual) joins at the next step boundary.
    if (first && st.role == Role::Controller && roster.appear(st.name)) {
      std::fprintf(stderr, "\n[%s] controller '%s' appeared (pid %d): it joins at the next step boundary\n", s.name.c_str(),
                   st.name.c_str(), st.pid);
      if (machine.hold(now_s())) send(RunCommandKind::RunUntil, machine.hold_step(), "join of " + st.name);
    }
  }

  TopicDrops& own(Topic topic) {
    for (auto& d : own_drops) {
      if (d.topic == topic) return d;
    }
    own_drops.push_back({topic, 0, 0});
    return own_drops.back();
  }

  void on_event(const Event& ev) {
    if (const auto* d = std::get_if<Delivery>(&ev)) {
      if (const auto* st = std::get_if<Status>(&d->message)) {
        on_status(*st, d->participant);
        return;
      }
      if (!admission.bound_writer(d->participant, topic_of(d->message))) {
        ++own(topic_of(d->message)).unbound;
        return;
      }
      try {
        recorder.on_message(d->message);
      } catch (const record::FileWriteError& e) {
        record_lost(e);
      } catch (const std::exception& e) {
        fault(std::string("recording failed: ") + e.what());
      }
    } else if (const auto* r = std::get_if<Rejected>(&ev)) {
      if (!admission.bound_writer(r->participant, r->topic)) {
        ++own(r->topic).malformed;  // not a member's output: counted, never fatal
        return;
      }
      fault("the runner rejected a sample on " + std::string(topic_name(r->topic)) + " from " +
            who(admission.member_of(r->participant)) + ": " + r->reason);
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

};

// The supervision: readiness, progress, heartbeats, the timeline's holds, and the machine's transitions (supervision.h).
struct Supervision : EventIntake {
  using EventIntake::EventIntake;

  /// Components that are not ready, or whose endpoints have not matched all the peers they must.
  std::vector<std::string> not_ready() const {
    std::vector<std::string> out;
    std::vector<EndpointSpec> all;
    for (const auto& [name, c] : roster.running()) all.push_back(c.endpoint());
    all.push_back(endpoint.spec());
    // Whom each endpoint short of peers has not matched: a peer that reported nothing, or is short itself.
    const auto runner_matches = endpoint.matches();
    const auto have = [&](const std::string& name) -> const std::vector<EndpointMatch>* {
      if (name == endpoint.spec().name) return &runner_matches;
      const auto it = seen.find(name);
      return it == seen.end() ? nullptr : &it->second.matches;
    };
    const auto label = [&](const std::string& name) {
      if (name == endpoint.spec().name) return std::string("the runner");
      const auto w = who(name);  // without the pid: "plant", "observer 'dob'"
      return w.substr(0, w.find(" ("));
    };
    for (const auto& [name, c] : roster.running()) {
      if (seen.count(name) == 0) {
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

  std::uint64_t next_hold() const { return next_event < s.timeline.size() ? s.timeline[next_event].step : s.time.steps + 1; }
  void print_progress(bool final) { progress_line.print(recorder.rows_written(), now_s() - seconds(started), plant_stats(), final); }

  // The plant holds before sample hold_step: act on the timeline events at that step.
  void act_at_hold(std::uint64_t hold_step) {
    std::vector<std::string> started_now;  // controllers the timeline starts here
    while (next_event < s.timeline.size() && s.timeline[next_event].step == hold_step) {
      const auto& e = s.timeline[next_event++];
      using K = config::TimelineEvent::Kind;
      if (e.kind == K::Disturbance) continue;  // the generator has it already
      std::fprintf(stderr, "\n[%s] t = %g s (step %llu): %s %s\n", s.name.c_str(), e.at, static_cast<unsigned long long>(e.step),
                   e.kind == K::Start ? "start" : e.kind == K::Stop ? "stop" : "kill", e.target.c_str());
      if (e.kind == K::Start) {
        const auto c = find_planned(e.target);
        roster.start(c);
        launcher.start(c);
        if (roster.is_controller(c.name)) started_now.push_back(c.name);
      } else {
        roster.end(e.target, e.kind == K::Kill);
        launcher.signal(e.target, e.kind == K::Kill ? SIGKILL : SIGTERM);
      }
    }
    // A controller that reads an observer cannot run once every observer it lists has ended (killed, or stopped,
    // before this step): said now, not after a stall waiting for its first command.
    for (const auto& name : started_now) {
      const auto ended = roster.ended_observers_of(name);
      if (ended.empty()) continue;
      std::string names;
      for (const auto& o : ended) names += (names.empty() ? "'" : ", '") + o + "'";
      fault("the timeline starts controller '" + name + "' at step " + std::to_string(hold_step) + " (t = " +
            config::format_double(s.time.time_of(hold_step)) + " s), but no observer it reads runs any more (" + names +
            (ended.size() > 1 ? " have" : " has") + " ended)");
      return;
    }
  }

  PlannedComponent find_planned(const std::string& name) const {
    for (const auto& c : plan_components(s)) {
      if (c.name == name) return c;
    }
    throw std::invalid_argument("the scenario has no component named '" + name + "'");
  }

  // What the supervision's phase reads (supervision.h); who is not ready is kept for the messages.
  SupervisionFacts facts(Clock::time_point now) {
    SupervisionFacts f;
    f.now = seconds(now);
    f.since_start = std::chrono::duration<double>(now - started).count();
    f.since_progress = progress.since(f.now);
    const auto phase = machine.phase();
    if (phase == Phase::Starting || phase == Phase::Joining) {
      missing = not_ready();
      f.ready = missing.empty();
    }
    f.exits_done = roster.exits_done();
    if (const auto plant = seen.find(kPlantName); plant != seen.end()) {
      f.plant_holds = plant->second.state == ComponentState::Paused;
      f.plant_step = plant->second.step;
    }
    f.complete = recorder.complete();
    f.all_exited = roster.all_exited();
    return f;
  }

  void repeat_command(Clock::time_point now, std::chrono::milliseconds after) {
    if (command_seq > 0 && now - last_command_sent > after) {
      endpoint.publish(last_command);
      last_command_sent = now;
    }
  }

  void tick() {
    const auto now = Clock::now();
    heartbeats.tick(seconds(now));
    const auto phase = machine.phase();
    if (phase == Phase::Starting) {
      repeat_command(now, std::chrono::milliseconds(250));  // an admission may be lost
    } else if (phase != Phase::Finishing && phase != Phase::Done) {
      progress.observe(recorder.rows_written(), std::min<std::uint64_t>(machine.hold_step(), s.time.steps), seconds(now));
      if (now - last_print > std::chrono::milliseconds(500)) {
        print_progress(false);
        last_print = now;
      }
      repeat_command(now, std::chrono::seconds(1));  // harmless, and it reaches late joiners
      for (auto& f : pending_faults) {
        if (!f.done && recorder.rows_written() >= f.fault.at_step) {
          launcher.signal(f.fault.name, f.fault.signal);
          f.done = true;
        }
      }
      const auto watched = [&](const std::string& name) { return !roster.has_exited(name) && roster.runs(name); };
      if (const auto silent = heartbeats.silent(seconds(now), watched)) {
        fault(who(silent->name) + " stopped answering: no heartbeat for " + config::format_double(silent->seconds) +
              " s (last at step " + std::to_string(seen.at(silent->name).step) + ")");
        return;
      }
    }
    supervise(now);
  }

  std::string stall_message() const {
    std::string states;
    for (const auto& [name, st] : seen) {
      if (roster.has_exited(name)) continue;
      states += "; " + name + " at step " + std::to_string(st.step) + " (" + std::string(state_name(st.state)) +
                (st.message.empty() ? "" : ", waiting for " + st.message) + ")";
    }
    return "no progress for " + config::format_double(s.run.stall_timeout) + " s (fewer than " +
           std::to_string(progress.min_rows()) + " steps recorded, at step " + std::to_string(recorder.rows_written()) +
           "); the recorder waits for " + recorder.waiting_for() + states;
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
        progress.restart(seconds(now));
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
        roster.admit_joiners();
        if (roster.live_members() == 0) {
          fault("the timeline left the plant without a controller at step " + std::to_string(acted_at));
          return;
        }
        send(RunCommandKind::RunUntil, t.hold_step, "resume");
        progress.restart(seconds(now));
        return;
      case A::FailJoin:
        fault("a component did not join within " + config::format_double(s.run.start_timeout) + " s: " + join(missing) +
              discovery_note());
        return;
      case A::FailStall: fault(stall_message()); return;
      case A::Finish:
        loop_seconds = seconds(now) - seconds(started);
        print_progress(true);
        send(RunCommandKind::Stop, 0, "complete");
        progress.restart(seconds(now));
        return;
      case A::StopAll: launcher.stop_all(std::chrono::milliseconds(2000)); return;
    }
  }

};

}  // namespace

// The run: start, loop, stop, and its outputs.
struct Runner::Impl : Supervision {
  using Supervision::Supervision;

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

  void loop() {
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
    for (const auto& [name, c] : roster.running()) {
      roster.mark_launched(name);
      launcher.start(c);
    }
    started = Clock::now();
    loop();
    if (machine.phase() != Phase::Done) progress_line.end_line();
    if (failed) {
      try {
        send(RunCommandKind::Abort, 0, verdict);
      } catch (const std::exception& e) {  // the verdict stands; the components also stop on the launcher's signal
        std::fprintf(stderr, "[%s] could not send the abort: %s\n", s.name.c_str(), e.what());
      }
      launcher.stop_all(std::chrono::milliseconds(2000));
      join_last_rows();
    }
    return finish();
  }

  // Keep the data, each file checked: the recording (whole rows, also of a failed run) becomes recording.csv only if
  // every row reached the disk; metrics.json only for a complete run, metrics.partial.json for a failed one; then
  // run.json with the verdict and the quality.
  RunResult finish() {
    RunResult result;
    if (csv && !csv_lost) {
      try {
        csv->commit();
        result.files.push_back(csv->final_path());
      } catch (const record::FileWriteError& e) {
        csv_lost = true;
        output_fault(std::string("could not keep the recording: ") + e.what());
      }
    }
    const bool realtime = s.run.mode == config::RunMode::Realtime;
    std::vector<MeasuredLink> links;
    if (realtime && !s.network.empty()) {
      std::vector<LinkReport> reports;  // the receivers' last reports
      for (const auto& [name, st] : seen) reports.insert(reports.end(), st.links.begin(), st.links.end());
      links = measured_links(s, reports);
      for (const auto& l : links) std::fprintf(stderr, "[%s] link %s\n", s.name.c_str(), describe(l).c_str());
    }
    write_metrics(result, realtime);
    result.rows = recorder.rows_written();
    result.wall_seconds = now_s() - seconds(started);
    result.loop_seconds = loop_seconds;
    if (const auto* st = plant_stats()) result.stats = *st;
    RunReport report;
    report.quality = judge_quality(s, result.stats, recorder.held_inputs(), recorder.rows_written());
    const bool degraded = !failed && report.quality.degraded;
    report.accepted = degraded && (options.accept_degraded || s.run.quality.accept);
    result.exit_code = failed ? (interrupted ? kExitInterrupted : kExitFailed) : degraded && !report.accepted ? kExitDegraded : kExitOk;
    result.headline = failed ? "FAILED" : degraded ? (report.accepted ? "DEGRADED (accepted)" : "DEGRADED") : "OK";
    const std::string completed = "completed " + std::to_string(result.rows) + " steps in " +
                                  config::format_double(std::round(result.wall_seconds * 1000) / 1000) + " s";
    result.verdict = failed ? verdict : degraded ? report.quality.figures + "; " + completed : completed;
    result.status = failed ? "failed" : degraded && !report.accepted ? "degraded" : "ok";
    if (timing) merge_timing(s, roster.launched(), options.out_dir, result.files);
    report.result = &result;
    report.failed = failed;
    report.fail_step = fail_step;
    report.run_id = options.run_id;
    report.domain = options.domain;
    report.pki_dir = options.pki_dir;
    report.notes = notes;
    for (const auto& [name, st] : seen) report.dropped.add(st.drops);
    report.dropped.add(own_drops);
    report.refused = admission.refused();
    report.links = std::move(links);
    try {
      record::write_file_atomic(options.out_dir / "run.json", run_json(s, report));
      result.files.push_back(options.out_dir / "run.json");
    } catch (const record::FileWriteError& e) {
      result.verdict = (failed ? result.verdict + "; and " : std::string()) + "could not write the verdict: " + e.what();
      result.exit_code = kExitFailed;
      result.headline = "FAILED";
    }
    return result;
  }

  // A complete run: metrics.json (and network.csv, a scenario with a network in lockstep; in real time the links'
  // figures are what their receivers measured, in run.json). A failed one: metrics.partial.json over the rows recorded.
  void write_metrics(RunResult& result, bool realtime) {
    try {
      if (!s.network.empty() && (failed || !realtime)) {
        record::write_file_atomic_streamed(options.out_dir / "network.csv", [&](const auto& append) { record::network_csv(s, append); });
        result.files.push_back(options.out_dir / "network.csv");
      }
      if (!failed) {
        auto m = recorder.metrics().metrics();  // accumulated as the rows were written (recorder.h)
        if (!s.network.empty() && !realtime) m.links = record::link_figures(s);
        record::write_file_atomic(options.out_dir / "metrics.json", record::metrics_json(m, s.name));
        result.files.push_back(options.out_dir / "metrics.json");
        return;
      }
    } catch (const record::FileWriteError& e) {
      output_fault(std::string(failed ? "could not write the partial metrics: " : "could not write the metrics: ") + e.what());
      return;
    }
    std::string text;
    try {
      text = partial_metrics_json(s, recorder.metrics(), recorder.rows_written(), fail_step, verdict);
    } catch (const std::exception& e) {
      notes.push_back(std::string("no partial metrics: ") + e.what());
      return;
    }
    try {
      record::write_file_atomic(options.out_dir / "metrics.partial.json", text);
      result.files.push_back(options.out_dir / "metrics.partial.json");
      result.partial_metrics = true;
    } catch (const record::FileWriteError& e) {
      output_fault(std::string("could not write the partial metrics: ") + e.what());
    }
  }
};

Runner::Runner(const config::Scenario& scenario, Endpoint& endpoint, Launcher& launcher, RunnerOptions options)
    : scenario_(scenario), endpoint_(endpoint), launcher_(launcher), options_(std::move(options)) {}

RunResult Runner::run() {
  Impl impl(scenario_, endpoint_, launcher_, options_);
  return impl.run();
}

}  // namespace dobcsim::services
