#include "dobcsim/services/runner.h"

#include "dobcsim/config/readers.h"
#include "dobcsim/record/metrics.h"
#include "dobcsim/services/recorder.h"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace dobcsim::services {
namespace fs = std::filesystem;
using namespace runtime;
using Clock = std::chrono::steady_clock;

namespace {
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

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
  std::vector<PlannedComponent> plan;
  std::vector<EndpointSpec> specs;
  std::map<std::string, Seen> seen;
  std::map<std::string, std::string> exited;  // name → how
  std::ofstream csv;
  Recorder recorder;
  enum class Phase { Starting, Running, Finishing, Done } phase = Phase::Starting;
  std::uint64_t command_seq = 0;
  RunCommand last_command;
  Clock::time_point started = Clock::now();
  Clock::time_point last_progress = Clock::now();
  Clock::time_point last_print = Clock::now();
  Clock::time_point last_command_sent = Clock::now();
  std::uint64_t rows_at_last_progress = 0;
  std::string verdict;
  bool failed = false;
  struct PendingFault {
    InjectedFault fault;
    bool done = false;
  };
  std::vector<PendingFault> pending_faults;
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  int last_decile = -1;

  Impl(const config::Scenario& scenario, Endpoint& ep, Launcher& l, const RunnerOptions& o)
      : s(scenario), endpoint(ep), launcher(l), options(o), plan(plan_components(scenario)),
        csv(o.out_dir / "recording.csv", std::ios::binary | std::ios::trunc), recorder(scenario, &csv) {
    if (!csv) throw std::runtime_error("cannot write " + (o.out_dir / "recording.csv").string());
    for (const auto& f : o.faults) pending_faults.push_back({f, false});
    for (const auto& c : plan) specs.push_back(c.endpoint());
    specs.push_back(endpoint.spec());
  }

  std::string who(const std::string& name) const {
    std::string role = "component";
    for (const auto& c : plan) {
      if (c.name == name) role = std::string(role_name(c.role));
    }
    const std::string pid = launcher.describe(name);
    return (role == name ? role : role + " '" + name + "'") + (pid.empty() ? "" : " (" + pid + ")");
  }

  std::string step_note() const {
    const auto rows = recorder.rows_written();
    return rows == 0 ? "; no step was recorded"
                     : "; the recording keeps steps 0–" + std::to_string(rows - 1) + " of " + std::to_string(s.time.steps);
  }

  void fault(const std::string& why) {
    if (failed) return;
    failed = true;
    verdict = why + step_note();
  }

  void send(RunCommandKind kind, std::uint64_t until, const std::string& reason) {
    last_command.seq = ++command_seq;
    last_command.kind = kind;
    last_command.until_step = until;
    last_command.reason = reason;
    last_command.controllers.clear();
    for (const auto& c : s.controllers) last_command.controllers.push_back({c.name, c.strength});
    endpoint.publish(last_command);
    last_command_sent = Clock::now();
  }

  void on_event(const Event& ev) {
    if (const auto* d = std::get_if<Delivery>(&ev)) {
      if (const auto* st = std::get_if<Status>(&d->message)) {
        seen[st->name] = {*st, Clock::now()};
        if (st->state == ComponentState::Failed) fault(who(st->name) + " failed: " + st->message);
        return;
      }
      try {
        recorder.on_message(d->message);
      } catch (const std::exception& e) {
        fault(std::string("recording failed: ") + e.what());
      }
    } else if (const auto* r = std::get_if<Rejected>(&ev)) {
      fault("the runner rejected a sample on " + std::string(topic_name(r->topic)) + ": " + r->reason);
    } else if (const auto* l = std::get_if<LocalEvent>(&ev)) {
      if (l->kind == LocalEvent::Kind::StopRequested) {
        fault("interrupted (" + l->text + ")");
      } else {
        exited[l->name] = l->text;
        if (phase != Phase::Finishing || l->code != 0) {
          const auto it = seen.find(l->name);
          const std::string why = it != seen.end() && it->second.status.state == ComponentState::Failed
                                      ? ": " + it->second.status.message
                                      : std::string();
          fault(who(l->name) + " " + l->text + why);
        }
      }
    }
  }

  std::vector<std::string> not_ready() const {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < plan.size(); ++i) {
      const auto it = seen.find(plan[i].name);
      if (it == seen.end()) {
        out.push_back(who(plan[i].name) + ": no status received");
        continue;
      }
      const auto missing = missing_matches(expected_matches(specs[i], specs), it->second.status.matches);
      for (const auto& m : missing) out.push_back(who(plan[i].name) + ": " + m);
    }
    for (const auto& m : missing_matches(expected_matches(endpoint.spec(), specs), endpoint.matches())) {
      out.push_back("runner: " + m);
    }
    return out;
  }

  static std::string join(const std::vector<std::string>& v) {
    std::string out;
    for (const auto& x : v) out += (out.empty() ? "" : "; ") + x;
    return out;
  }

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
    std::fprintf(stderr, "%s[%s] step %llu/%llu (%5.1f%%) t = %.3f s · %.0f steps/s · %s %.1f s%s", tty ? "\r" : "",
                 s.name.c_str(), static_cast<unsigned long long>(rows), static_cast<unsigned long long>(N), pct,
                 s.time.time_of(rows), rate, final ? "took" : "ETA", final ? el : eta, tty && !final ? "" : "\n");
    std::fflush(stderr);
  }

  void tick() {
    const auto now = Clock::now();
    if (phase == Phase::Starting) {
      const auto missing = not_ready();
      if (missing.empty()) {
        send(RunCommandKind::RunUntil, s.time.steps + 1, "start");
        phase = Phase::Running;
        started = now;
        last_progress = now;
      } else if (seconds_since(started) > s.run.start_timeout) {
        fault("the components did not start within " + config::format_double(s.run.start_timeout) + " s: " + join(missing));
      }
      return;
    }
    if (phase != Phase::Running) return;
    for (auto& f : pending_faults) {
      if (!f.done && recorder.rows_written() >= f.fault.at_step) {
        launcher.signal(f.fault.name, f.fault.signal);
        f.done = true;
      }
    }
    if (recorder.rows_written() != rows_at_last_progress) {
      rows_at_last_progress = recorder.rows_written();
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
    for (const auto& [name, st] : seen) {
      if (exited.count(name) == 0 && now - st.at > options.heartbeat_timeout) {
        fault(who(name) + " stopped answering: no heartbeat for " +
              config::format_double(std::chrono::duration<double>(now - st.at).count()) + " s (last at step " +
              std::to_string(st.status.step) + ")");
        return;
      }
    }
    if (std::chrono::duration<double>(now - last_progress).count() > s.run.stall_timeout) {
      std::string states;
      for (const auto& [name, st] : seen) {
        states += "; " + name + " at step " + std::to_string(st.status.step) + " (" + std::string(state_name(st.status.state)) +
                  (st.status.message.empty() ? "" : ", waiting for " + st.status.message) + ")";
      }
      fault("no progress for " + config::format_double(s.run.stall_timeout) + " s; the recorder waits for " +
            recorder.waiting_for() + states);
      return;
    }
    if (recorder.complete()) {
      print_progress(true);
      send(RunCommandKind::Stop, 0, "complete");
      phase = Phase::Finishing;
      last_progress = now;
    }
  }

  bool all_exited() const {
    for (const auto& c : plan) {
      if (exited.count(c.name) == 0) return false;
    }
    return true;
  }

  RunResult run() {
    for (const auto& c : plan) launcher.start(c);
    started = Clock::now();
    while (!failed && phase != Phase::Done) {
      if (auto ev = endpoint.inbox().pop_until(Clock::now() + std::chrono::milliseconds(50))) {
        on_event(*ev);
        // Drain what is queued before the (comparatively costly) supervision checks.
        continue_draining();
      }
      if (failed) break;
      tick();
      if (phase == Phase::Finishing && all_exited()) phase = Phase::Done;
      if (phase == Phase::Finishing && std::chrono::duration<double>(Clock::now() - last_progress).count() > 5.0) {
        launcher.stop_all(std::chrono::milliseconds(2000));
        phase = Phase::Done;
      }
    }
    if (options.progress && tty && phase != Phase::Done) std::fputc('\n', stderr);
    if (failed) {
      try {
        send(RunCommandKind::Abort, 0, verdict);
      } catch (...) {
      }
      launcher.stop_all(std::chrono::milliseconds(2000));
    }
    csv.flush();
    RunResult result;
    result.rows = recorder.rows_written();
    result.wall_seconds = seconds_since(started);
    result.exit_code = failed ? kRunFailed : kRunOk;
    result.verdict = failed ? verdict
                            : "completed " + std::to_string(result.rows) + " steps in " +
                                  config::format_double(std::round(result.wall_seconds * 1000) / 1000) + " s";
    if (!failed) {
      const auto m = record::compute_metrics(recorder.recording(), s.time.duration, s.metrics.window_start,
                                             s.metrics.estimate_window);
      std::ofstream(options.out_dir / "metrics.json", std::ios::binary | std::ios::trunc) << record::metrics_json(m, s.name);
    }
    nlohmann::ordered_json j;
    j["scenario"] = s.name;
    j["status"] = failed ? "failed" : "ok";
    j["verdict"] = result.verdict;
    j["rows"] = result.rows;
    j["steps"] = s.time.steps;
    j["wall_seconds"] = result.wall_seconds;
    j["steps_per_second"] = result.wall_seconds > 0 ? static_cast<double>(result.rows) / result.wall_seconds : 0.0;
    std::ofstream(options.out_dir / "run.json", std::ios::trunc) << j.dump(2) << "\n";
    return result;
  }

  void continue_draining() {
    for (int i = 0; i < 256 && !failed; ++i) {
      auto ev = endpoint.inbox().pop_until(Clock::now());
      if (!ev) return;
      on_event(*ev);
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
