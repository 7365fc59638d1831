#include "dobcsim/record/atomic_file.h"
#include "dobcsim/orchestrator/spawn.h"
#include "dobcsim/sweep/executor.h"
#include "dobcsim/sweep/results.h"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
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

// SIGPIPE ignored for the time of a local sweep: a write to a worker that has died fails with EPIPE instead.
class IgnoreSigpipe {
 public:
  IgnoreSigpipe() {
    struct sigaction sa {};
    sa.sa_handler = SIG_IGN;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGPIPE, &sa, &old_);
  }
  ~IgnoreSigpipe() { sigaction(SIGPIPE, &old_, nullptr); }
  IgnoreSigpipe(const IgnoreSigpipe&) = delete;
  IgnoreSigpipe& operator=(const IgnoreSigpipe&) = delete;

 private:
  struct sigaction old_ {};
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
  std::string run_id;  ///< run_id_of(spec, *c)
};
const std::string& run_id_of_case(const Todo& t) { return t.run_id; }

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
    todo.push_back({&c, text, {}});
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

namespace {
// The counts and the progress line of a local sweep; what a case's end means (done, failed) is decided here, for
// either driver.
class Ledger {
 public:
  Ledger(const SweepSpec& spec, const LocalOptions& o, LocalOutcome& outcome, std::uint64_t total)
      : spec_(spec), o_(o), outcome_(outcome), total_(total), tty_(::isatty(STDERR_FILENO) == 1) {}

  // Before a case runs: its folder, without the `done` of an earlier run of another scenario text.
  fs::path prepare(const Todo& t) const {
    const auto dir = run_dir(o_.out, *t.c);
    fs::create_directories(dir);
    fs::remove(dir / "done");
    return dir;
  }

  // The arguments of dobcsim-run for the sweep's runs, beside the case's own.
  std::vector<std::string> run_args(const fs::path& runner, int slot) const {
    std::vector<std::string> args = {runner.string(), "--no-plots", "-q"};
    if (spec_.mode == RunMode::InProcess) {
      args.push_back("--in-process");
    } else {
      args.insert(args.end(), {"--domain", std::to_string((o_.domain_base + slot) % 233)});
    }
    if (!o_.keep_recordings && !o_.process_per_run) args.push_back("--no-recording");
    args.insert(args.end(), o_.run_args.begin(), o_.run_args.end());
    return args;
  }

  // A case has ended: `exited_ok` when its dobcsim-run returned 0, `how` what it returned ("exited with code 1").
  void finished(const Todo& t, bool exited_ok, const std::string& how) {
    const auto dir = run_dir(o_.out, *t.c);
    ++finished_;
    const auto result = read_case_result(dir);
    if (exited_ok && result.status == CaseResult::Status::Ok) {
      if (!o_.keep_recordings) fs::remove(dir / "recording.csv");
      record::write_file_atomic(dir / "done", t.text);
      ++outcome_.ran;
    } else if (!g_stop) {
      ++outcome_.failed;
      if (o_.progress) {
        std::fprintf(stderr, "%s[sweep %s] run %s failed (dobcsim-run %s): %s (log: %s)\n", tty_ ? "\n" : "", spec_.name.c_str(),
                     t.c->id.c_str(), how.c_str(), result.verdict.empty() ? "no verdict" : result.verdict.c_str(),
                     (dir / "run.log").c_str());
      }
    }
    progress(false);
  }

  void progress(bool final) const {
    if (!o_.progress) return;
    const double el = std::chrono::duration<double>(Clock::now() - started_).count();
    const double rate = el > 0 ? static_cast<double>(finished_) / el : 0.0;
    const std::uint64_t every = std::max<std::uint64_t>(1, total_ / 20);
    if (!tty_ && !final && finished_ % every != 0) return;
    std::fprintf(stderr, "%s[sweep %s] %llu/%llu runs · %llu failed · %llu resumed · %.2f runs/s · %s %s%s", tty_ ? "\r" : "",
                 spec_.name.c_str(), static_cast<unsigned long long>(finished_), static_cast<unsigned long long>(total_),
                 static_cast<unsigned long long>(outcome_.failed), static_cast<unsigned long long>(outcome_.resumed), rate,
                 final ? "took" : "ETA",
                 format_eta(final ? el : (rate > 0 ? static_cast<double>(total_ - finished_) / rate : 0.0)).c_str(),
                 tty_ && !final ? "" : "\n");
    std::fflush(stderr);
  }

  double elapsed() const { return std::chrono::duration<double>(Clock::now() - started_).count(); }

 private:
  const SweepSpec& spec_;
  const LocalOptions& o_;
  LocalOutcome& outcome_;
  std::uint64_t total_, finished_ = 0;
  bool tty_;
  Clock::time_point started_ = Clock::now();
};

// A dobcsim-run process per case, `jobs` at a time (distributed sweeps, or process_per_run).
void run_processes(const std::vector<Todo>& todo, const fs::path& runner, const LocalOptions& o, Ledger& ledger) {
  struct Running {
    const Todo* t;
    int slot;
  };
  std::map<pid_t, Running> running;
  std::vector<bool> slot_busy(static_cast<std::size_t>(std::max(1, o.jobs)), false);
  std::size_t next = 0;
  auto launch = [&](const Todo& t) {
    int slot = 0;
    while (slot_busy[static_cast<std::size_t>(slot)]) ++slot;
    const auto dir = ledger.prepare(t);
    auto args = ledger.run_args(runner, slot);
    args.insert(args.begin() + 1, {case_file(o.out, *t.c).string(), "--out", dir.string(), "--run-id", run_id_of_case(t)});
    const pid_t pid = runtime::spawn(args, dir / "run.log");
    slot_busy[static_cast<std::size_t>(slot)] = true;
    running[pid] = {&t, slot};
  };
  while (next < todo.size() || !running.empty()) {
    while (!g_stop && next < todo.size() && running.size() < slot_busy.size()) launch(todo[next++]);
    if (g_stop) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0 && errno == ECHILD) break;
    const auto it = running.find(pid);
    if (pid <= 0 || it == running.end()) continue;
    const Todo& t = *it->second.t;
    slot_busy[static_cast<std::size_t>(it->second.slot)] = false;
    running.erase(it);
    ledger.finished(t, WIFEXITED(status) && WEXITSTATUS(status) == 0, runtime::describe_wait_status(status));
  }
  if (g_stop) stop_running(running);
}

// In-process sweeps: `jobs` workers (dobcsim-run --serve), each given a case at a time on its stdin and answering
// with the run's exit code, a line each. A worker that dies is reaped and replaced; its case is failed, and says how.
class Workers {
 public:
  Workers(const std::vector<Todo>& todo, const fs::path& runner, const LocalOptions& o, Ledger& ledger)
      : todo_(todo), o_(o), ledger_(ledger), args_(ledger.run_args(runner, 0)) {
    args_.insert(args_.begin() + 1, "--serve");
    fs::create_directories(o.out / "workers");
  }
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;
  ~Workers() { stop(); }

  void run() {
    const std::size_t count = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, o_.jobs)), todo_.size());
    for (std::size_t i = 0; i < count && !g_stop; ++i) start_worker();
    while (!g_stop && !workers_.empty()) {
      std::vector<pollfd> fds;
      for (const auto& w : workers_) fds.push_back({w.child.from_child, POLLIN, 0});
      if (::poll(fds.data(), fds.size(), 500) < 0 && errno != EINTR) throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
      for (std::size_t i = fds.size(); i-- > 0;) {
        if (fds[i].revents != 0) read_from(i);
      }
    }
  }

 private:
  struct Worker {
    runtime::PipedChild child;
    const Todo* t = nullptr;  ///< the case it runs, or null
    std::string answer;        ///< what it has answered of its current line
    int number = 0;
  };

  void start_worker() {
    Worker w;
    w.number = started_++;
    w.child = runtime::spawn_piped(args_, o_.out / "workers" / ("worker-" + std::to_string(w.number) + ".log"));
    workers_.push_back(std::move(w));
    if (!give(workers_.back())) retire(workers_.size() - 1, false);
  }

  // The next case to `w`; false if none is left.
  bool give(Worker& w) {
    if (g_stop || next_ >= todo_.size()) return false;
    const Todo& t = todo_[next_++];
    const auto dir = ledger_.prepare(t);
    const std::string line = fs::absolute(case_file(o_.out, *t.c)).string() + "\t" + fs::absolute(dir).string() + "\t" +
                             run_id_of_case(t) + "\n";
    w.t = &t;
    write_all(w.child.to_child, line);  // false if it has died: the end of its answers says so next
    return true;
  }

  void read_from(std::size_t i) {
    Worker& w = workers_[i];
    char buf[256];
    const ssize_t n = ::read(w.child.from_child, buf, sizeof buf);
    if (n < 0 && errno == EINTR) return;
    if (n <= 0) {  // it ended: with a case, that case failed
      retire(i, true);
      return;
    }
    w.answer.append(buf, static_cast<std::size_t>(n));
    std::size_t nl;
    while ((nl = w.answer.find('\n')) != std::string::npos) {
      const std::string code = w.answer.substr(0, nl);
      w.answer.erase(0, nl + 1);
      if (w.t != nullptr) {
        const Todo& t = *w.t;
        w.t = nullptr;
        ledger_.finished(t, code == "0", "exited with code " + code);
      }
      if (!give(w)) {
        retire(i, false);
        return;
      }
    }
  }

  // Worker i leaves: its stdin closed, its exit awaited. `died`: it ended by itself; a case it had failed, and the
  // next worker takes the rest.
  void retire(std::size_t i, bool died) {
    Worker w = std::move(workers_[i]);
    workers_.erase(workers_.begin() + static_cast<std::ptrdiff_t>(i));
    close_fd(w.child.to_child);
    int status = 0;  // a worker given no more cases ends at the end of its stdin
    while (::waitpid(w.child.pid, &status, 0) < 0 && errno == EINTR) {
    }
    close_fd(w.child.from_child);
    if (w.t != nullptr) {
      const std::string how = "worker " + std::to_string(w.child.pid) + " " + runtime::describe_wait_status(status) +
                              " while running it (its log: " + (o_.out / "workers").string() + "/worker-" +
                              std::to_string(w.number) + ".log)";
      // The case's log says it too, so that its result (read_case_result, from the log's error line) names it.
      std::ofstream(run_dir(o_.out, *w.t->c) / "run.log", std::ios::app) << "\ndobcsim-run: the sweep's " << how << "\n";
      ledger_.finished(*w.t, false, how);
    }
    if (died && !g_stop && next_ < todo_.size()) start_worker();
  }

  // A stop signal (or an exception): each worker gets SIGTERM (its run ends as interrupted), SIGKILL after 5 s.
  void stop() {
    for (auto& w : workers_) {
      close_fd(w.child.to_child);
      ::kill(w.child.pid, SIGTERM);
    }
    const auto deadline = Clock::now() + std::chrono::seconds(5);
    for (auto& w : workers_) {
      int status = 0;
      while (::waitpid(w.child.pid, &status, WNOHANG) == 0) {
        if (Clock::now() > deadline) ::kill(w.child.pid, SIGKILL);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      close_fd(w.child.from_child);
    }
    workers_.clear();
  }

  static bool write_all(int fd, const std::string& text) {
    std::size_t at = 0;
    while (at < text.size()) {
      const ssize_t n = ::write(fd, text.data() + at, text.size() - at);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      at += static_cast<std::size_t>(n);
    }
    return true;
  }
  static void close_fd(int& fd) {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }

  const std::vector<Todo>& todo_;
  const LocalOptions& o_;
  Ledger& ledger_;
  std::vector<std::string> args_;
  std::vector<Worker> workers_;
  std::size_t next_ = 0;
  int started_ = 0;
};
}  // namespace

LocalOutcome run_local(const SweepSpec& spec, const std::vector<Case>& cases, const LocalOptions& o) {
  const fs::path runner = o.bin_dir / "dobcsim-run";
  if (::access(runner.c_str(), X_OK) != 0) {
    throw std::runtime_error("cannot run the sweep: " + runner.string() + " is missing or not executable (pass --bin-dir)");
  }
  LocalOutcome outcome;
  std::vector<Todo> todo = cases_to_run(spec, cases, o, outcome);
  for (auto& t : todo) t.run_id = run_id_of(spec, *t.c);
  const StopSignals signals;
  const IgnoreSigpipe no_sigpipe;  // a worker that died: its pipe's write fails with EPIPE, and the loop notices
  Ledger ledger(spec, o, outcome, todo.size());
  if (spec.mode == RunMode::InProcess && !o.process_per_run) {
    Workers(todo, runner, o, ledger).run();
  } else {
    run_processes(todo, runner, o, ledger);
  }
  if (g_stop) {
    outcome.interrupted = true;
    if (o.progress) std::fprintf(stderr, "\n[sweep %s] interrupted (signal %d): the runs done so far are kept; run again to resume\n",
                                 spec.name.c_str(), static_cast<int>(g_stop));
  }
  ledger.progress(true);
  outcome.wall_seconds = ledger.elapsed();
  return outcome;
}

}  // namespace dobcsim::sweep
