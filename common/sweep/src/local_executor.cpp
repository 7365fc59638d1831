#include "dobcsim/record/atomic_file.h"
#include "dobcsim/orchestrator/spawn.h"
#include "dobcsim/sweep/executor.h"
#include "dobcsim/sweep/results.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

namespace dobcsim::sweep {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_stop_signal(int sig) { g_stop = sig; }

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// SIGINT/SIGTERM set g_stop for the time of a local sweep (no SA_RESTART: waitpid returns EINTR).
class StopSignals {
 public:
  StopSignals() {
    g_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

std::string format_eta(double s) {
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  }
  return buf;
}

// The run id of a case: unique per sweep and case, within the runner's 64-character limit.
std::string run_id_of(const SweepSpec& spec, const Case& c) { return spec.name.substr(0, 40) + "-" + std::to_string(c.index); }
}  // namespace

fs::path run_dir(const fs::path& out, const Case& c) { return out / "runs" / c.id; }
fs::path case_file(const fs::path& out, const Case& c) { return out / "cases" / (c.id + ".yaml"); }

namespace {
// A case of the slice still to run, with its scenario's text.
struct Todo {
  const Case* c;
  std::string text;
};

// The slice's cases: their scenario files written, and those already done with the same scenario counted as resumed.
std::vector<Todo> cases_to_run(const SweepSpec& spec, const std::vector<Case>& cases, const LocalOptions& o, LocalOutcome& outcome) {
  std::vector<Todo> todo;
  for (const auto& c : cases) {
    if (c.index % o.slices != o.slice) continue;
    const std::string text = case_scenario(spec, c);
    const auto file = case_file(o.out, c);
    fs::create_directories(file.parent_path());
    if (!fs::exists(file) || read_text(file) != text) record::write_file_atomic(file, text);
    const auto dir = run_dir(o.out, c);
    if (fs::exists(dir / "done") && read_text(dir / "done") == text) {
      ++outcome.resumed;
      continue;
    }
    todo.push_back({&c, text});
  }
  return todo;
}

// A stop signal came: each run still going gets SIGTERM, and SIGKILL after 5 s; every one is reaped.
template <class Running>
void stop_running(Running& running) {
  for (const auto& [pid, r] : running) ::kill(pid, SIGTERM);
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  while (!running.empty()) {
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      running.erase(pid);
      continue;
    }
    if (pid < 0 && errno == ECHILD) break;
    if (Clock::now() > deadline) {
      for (const auto& [p, r] : running) ::kill(p, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}
}  // namespace

LocalOutcome run_local(const SweepSpec& spec, const std::vector<Case>& cases, const LocalOptions& o) {
  const fs::path runner = o.bin_dir / "dobcsim-run";
  if (::access(runner.c_str(), X_OK) != 0) {
    throw std::runtime_error("cannot run the sweep: " + runner.string() + " is missing or not executable (pass --bin-dir)");
  }
  LocalOutcome outcome;
  const std::vector<Todo> todo = cases_to_run(spec, cases, o, outcome);
  const StopSignals signals;
  struct Running {
    const Todo* t;
    int slot;
  };
  std::map<pid_t, Running> running;
  std::vector<bool> slot_busy(static_cast<std::size_t>(std::max(1, o.jobs)), false);
  const auto started = Clock::now();
  const std::uint64_t total = todo.size();
  std::uint64_t next = 0, finished = 0;
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  auto progress = [&](bool final) {
    if (!o.progress) return;
    const double el = std::chrono::duration<double>(Clock::now() - started).count();
    const double rate = el > 0 ? static_cast<double>(finished) / el : 0.0;
    const std::uint64_t every = std::max<std::uint64_t>(1, total / 20);
    if (!tty && !final && finished % every != 0) return;
    std::fprintf(stderr, "%s[sweep %s] %llu/%llu runs · %llu failed · %llu resumed · %.2f runs/s · %s %s%s", tty ? "\r" : "",
                 spec.name.c_str(), static_cast<unsigned long long>(finished), static_cast<unsigned long long>(total),
                 static_cast<unsigned long long>(outcome.failed), static_cast<unsigned long long>(outcome.resumed), rate,
                 final ? "took" : "ETA", format_eta(final ? el : (rate > 0 ? static_cast<double>(total - finished) / rate : 0.0)).c_str(),
                 tty && !final ? "" : "\n");
    std::fflush(stderr);
  };
  auto launch = [&](const Todo& t) {
    int slot = 0;
    while (slot_busy[static_cast<std::size_t>(slot)]) ++slot;
    const auto dir = run_dir(o.out, *t.c);
    fs::create_directories(dir);
    fs::remove(dir / "done");
    std::vector<std::string> args = {runner.string(), case_file(o.out, *t.c).string(), "--out", dir.string(), "--run-id",
                                     run_id_of(spec, *t.c), "--no-plots", "-q"};
    if (spec.mode == RunMode::InProcess) {
      args.push_back("--in-process");
    } else {
      args.insert(args.end(), {"--domain", std::to_string((o.domain_base + slot) % 233)});
    }
    args.insert(args.end(), o.run_args.begin(), o.run_args.end());
    const pid_t pid = runtime::spawn(args, dir / "run.log");
    slot_busy[static_cast<std::size_t>(slot)] = true;
    running[pid] = {&t, slot};
  };
  auto reap = [&](pid_t pid, int status) {
    const auto it = running.find(pid);
    if (it == running.end()) return;
    const auto& t = *it->second.t;
    slot_busy[static_cast<std::size_t>(it->second.slot)] = false;
    running.erase(it);
    const auto dir = run_dir(o.out, *t.c);
    ++finished;
    const auto result = read_case_result(dir);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && result.status == CaseResult::Status::Ok) {
      if (!o.keep_recordings) fs::remove(dir / "recording.csv");
      record::write_file_atomic(dir / "done", t.text);
      ++outcome.ran;
    } else if (!g_stop) {
      ++outcome.failed;
      if (o.progress) {
        std::fprintf(stderr, "%s[sweep %s] run %s failed (dobcsim-run %s): %s (log: %s)\n", tty ? "\n" : "", spec.name.c_str(),
                     t.c->id.c_str(), runtime::describe_wait_status(status).c_str(),
                     result.verdict.empty() ? "no verdict" : result.verdict.c_str(), (dir / "run.log").c_str());
      }
    }
    progress(false);
  };
  while ((next < todo.size() || !running.empty())) {
    while (!g_stop && next < todo.size() && running.size() < slot_busy.size()) launch(todo[next++]);
    if (g_stop) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid > 0) reap(pid, status);
    if (pid < 0 && errno == ECHILD) break;
  }
  if (g_stop) {
    outcome.interrupted = true;
    stop_running(running);
    if (o.progress) std::fprintf(stderr, "\n[sweep %s] interrupted (signal %d): the runs done so far are kept; run again to resume\n",
                                 spec.name.c_str(), static_cast<int>(g_stop));
  }
  progress(true);
  outcome.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
  return outcome;
}

}  // namespace dobcsim::sweep
