#include "dobcsim/orchestrator/launcher.h"

#include "dobcsim/orchestrator/spawn.h"
#include "dobcsim/record/step_timing.h"
#include "dobcsim/util/exit_codes.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <utility>
#include <stdexcept>

namespace dobcsim::services {
namespace fs = std::filesystem;
using runtime::LocalEvent;
using runtime::Role;

std::string executable_name(Role role) {
  switch (role) {
    case Role::Plant: return "dobcsim-plant";
    case Role::Disturbance: return "dobcsim-disturbance";
    case Role::Observer: return "dobcsim-observer";
    case Role::Controller: return "dobcsim-controller";
    case Role::Runner: return "dobcsim-run";
  }
  return "?";
}

std::vector<fs::path> split_path_list(const std::string& list) {
  std::vector<fs::path> out;
  std::size_t from = 0;
  while (from <= list.size()) {
    const auto to = std::min(list.find(':', from), list.size());
    if (to > from) out.emplace_back(list.substr(from, to - from));
    from = to + 1;
  }
  return out;
}

namespace {
constexpr std::string_view kPython = "python:";
bool is_python(const std::string& component) { return component.rfind(kPython, 0) == 0; }
}  // namespace

std::vector<std::string> component_args(const PlannedComponent& c) {
  if (is_python(c.component)) return {"--script", c.component.substr(kPython.size())};
  return {};
}

fs::path executable_for(const PlannedComponent& c, const fs::path& bin_dir, const std::vector<fs::path>& search) {
  if (c.component.empty()) return bin_dir / executable_name(c.role);
  if (is_python(c.component)) {
    const std::string role(runtime::role_name(c.role));
    const fs::path exe = bin_dir / ("dobcsim-py-" + role);  // dobcsim-py-controller, dobcsim-py-observer
    if (::access(exe.c_str(), X_OK) != 0) {
      throw std::runtime_error(role + " '" + c.name + "' is written in Python, and " + exe.string() + " was not built " +
                               "(install pybind11-dev and python3-dev: scripts/install-deps.sh, then rebuild)");
    }
    return exe;
  }
  const fs::path given(c.component);
  if (given.is_absolute()) {
    if (const auto why = runtime::program_problem(given); !why.empty()) {
      throw std::runtime_error("component " + given.string() + " of " + std::string(runtime::role_name(c.role)) + " '" + c.name + "' " + why);
    }
    return given;
  }
  std::string looked;
  for (const auto& dir : search) {
    const fs::path candidate = dir / given;
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) return candidate;
    looked += (looked.empty() ? "" : ", ") + dir.string();
  }
  throw std::runtime_error("component '" + c.component + "' of " + std::string(runtime::role_name(c.role)) + " '" + c.name +
                           "' was not found on the component " +
                           "path (looked in: " + looked + "); build or install it, or pass --component-path DIR");
}

std::string exit_text(int status, const fs::path& log, const std::string& program) {
  std::string text = runtime::describe_wait_status(status);
  // An end the runner asked for (a stop, a kill, its SIGTERM) has nothing to quote; any other failure does.
  const bool asked = WIFEXITED(status) ? WEXITSTATUS(status) == kExitOk || WEXITSTATUS(status) == kExitStopped
                                       : WIFSIGNALED(status) && (WTERMSIG(status) == SIGKILL || WTERMSIG(status) == SIGTERM);
  if (asked) return text;
  const std::string line = runtime::log_error_line(log, program);
  return text + (line.empty() ? "; its log " + log.string() + " is empty" : "; its log says: \"" + line + "\" (" + log.string() + ")");
}

ProcessLauncher::ProcessLauncher(ProcessOptions options, const std::vector<PlannedComponent>& components,
                                 runtime::Inbox& events)
    : options_(std::move(options)), events_(events) {
  const auto cpus = runtime::allowed_cpus();
  for (const auto& c : components) {  // the scenario may have been written on another machine: checked here
    if (c.cpu >= 0 && std::find(cpus.begin(), cpus.end(), c.cpu) == cpus.end()) {
      throw std::runtime_error("cannot start the run: " + std::string(runtime::role_name(c.role)) + " '" + c.name + "' has cpu: " +
                               std::to_string(c.cpu) + ", but the runner may use CPUs " + runtime::cpu_list(cpus) +
                               " only (sched_getaffinity); give one of those, or drop the key");
    }
  }
  std::string missing;
  for (const auto& c : components) {
    if (!c.component.empty()) {
      executables_[c.name] = executable_for(c, options_.bin_dir, options_.component_path);  // throws, naming the path searched
      continue;
    }
    const fs::path exe = options_.bin_dir / executable_name(c.role);
    if (::access(exe.c_str(), X_OK) != 0) missing += (missing.empty() ? "" : ", ") + exe.string();
    executables_[c.name] = exe;
  }
  if (!missing.empty()) {
    throw std::runtime_error("cannot start the run: missing or not executable: " + missing +
                             " (build the project, or pass --bin-dir with the folder that holds the dobcsim executables)");
  }
  fs::create_directories(options_.log_dir);
}

ProcessLauncher::~ProcessLauncher() { stop_all(std::chrono::milliseconds(2000)); }

void ProcessLauncher::start(const PlannedComponent& c) {
  const auto known = executables_.find(c.name);
  const fs::path exe = known != executables_.end() ? known->second : executable_for(c, options_.bin_dir, options_.component_path);
  std::vector<std::string> args;
  if (auto w = options_.wrap.find(c.name); w != options_.wrap.end() || (w = options_.wrap.find("*")) != options_.wrap.end()) {
    args = w->second;
  }
  args.push_back(exe.string());
  for (auto& a : component_args(c)) args.push_back(std::move(a));
  args.insert(args.end(), {"--scenario", options_.scenario_file.string(), "--domain", std::to_string(options_.domain), "--run-id",
                           options_.run_id});
  if (c.role == Role::Observer || c.role == Role::Controller) {
    args.insert(args.end(), {"--name", c.name});
  }
  if (!options_.qos_file.empty()) args.insert(args.end(), {"--qos", options_.qos_file.string()});
  if (!options_.pki_dir.empty()) args.insert(args.end(), {"--pki", options_.pki_dir.string()});
  if (!options_.participant_profile.empty()) args.insert(args.end(), {"--dds-profile", options_.participant_profile});
  if (!options_.discovery_server.empty()) args.insert(args.end(), {"--discovery-server", options_.discovery_server});
  if (!options_.peers.empty()) args.insert(args.end(), {"--peers", options_.peers});
  if (!timing_folder_.empty()) args.insert(args.end(), {"--timing", record::timing_file(timing_folder_, c.name).string()});
  const fs::path log = options_.log_dir / (c.name + ".log");
  // Its own TMPDIR under the run's logs, removed when it ends: what it leaves there when it is killed or crashes (an
  // FMU plant's unpacked FMU) goes with it, and the folder of the run's temporary files with the last of them.
  const fs::path tmp = options_.log_dir / "tmp" / (c.name + "-" + std::to_string(++starts_));
  fs::create_directories(tmp);
  const pid_t pid = runtime::spawn(args, log, SIGKILL, c.cpu, {"TMPDIR=" + tmp.string()});  // dies with the runner, even if stopped
  auto child = std::make_unique<Child>();
  child->pid = pid;
  Child* raw = child.get();
  std::unique_ptr<Child> earlier;  // the same component started again (a timeline): its process has ended
  {
    std::lock_guard lock(mutex_);
    earlier = std::exchange(children_[c.name], std::move(child));
  }
  if (earlier && earlier->reaper.joinable()) earlier->reaper.join();
  raw->reaper = std::thread([this, raw, pid, name = c.name, log, tmp, program = exe.string()] {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    {
      std::lock_guard lock(mutex_);
      raw->exited = true;
    }
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::error_code ec;
    fs::remove_all(tmp, ec);
    fs::remove(tmp.parent_path(), ec);  // only once empty: the last component to end removes it
    events_.push(LocalEvent{LocalEvent::Kind::ChildExited, name, code, exit_text(status, log, program)});
  });
}

void ProcessLauncher::stop_all(std::chrono::milliseconds grace) {
  {
    std::lock_guard lock(mutex_);
    for (auto& [name, c] : children_) {
      if (!c->exited) {
        ::kill(c->pid, SIGTERM);
        ::kill(c->pid, SIGCONT);  // a stopped process must run to act on SIGTERM
      }
    }
  }
  const auto deadline = std::chrono::steady_clock::now() + grace;
  for (;;) {
    bool all = true;
    {
      std::lock_guard lock(mutex_);
      for (auto& [name, c] : children_) all = all && c->exited;
    }
    if (all) break;
    if (std::chrono::steady_clock::now() >= deadline) {
      std::lock_guard lock(mutex_);
      for (auto& [name, c] : children_) {
        if (!c->exited) ::kill(c->pid, SIGKILL);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::lock_guard lock(mutex_);
  for (auto& [name, c] : children_) {
    if (c->reaper.joinable()) c->reaper.join();
  }
}

void ProcessLauncher::signal(const std::string& name, int sig) {
  std::lock_guard lock(mutex_);
  const auto it = children_.find(name);
  if (it != children_.end() && !it->second->exited) ::kill(it->second->pid, sig);
}

int ProcessLauncher::pid_of(const std::string& name) const {
  std::lock_guard lock(mutex_);
  const auto it = children_.find(name);
  return it == children_.end() ? -1 : static_cast<int>(it->second->pid);
}

std::string ProcessLauncher::describe(const std::string& name) const {
  std::lock_guard lock(mutex_);
  const auto it = children_.find(name);
  if (it == children_.end()) return {};
  std::string out = "pid " + std::to_string(it->second->pid);
  auto w = options_.wrap.find(name);
  if (w == options_.wrap.end()) w = options_.wrap.find("*");
  if (w != options_.wrap.end()) {  // the pid is the wrapper's: its failure is the component's
    std::string words;
    for (const auto& word : w->second) words += (words.empty() ? "" : " ") + word;
    out += ", started under the wrapper '" + words + "'";
  }
  return out;
}

InlineLauncher::InlineLauncher(const config::Scenario& scenario, runtime::InMemoryBus& bus, runtime::Inbox& events,
                               Catalog catalog)
    : scenario_(scenario), bus_(bus), events_(events), catalog_(std::move(catalog)) {}

InlineLauncher::~InlineLauncher() { stop_all(std::chrono::milliseconds(2000)); }

void InlineLauncher::start(const PlannedComponent& c) {
  Entry e;
  e.name = c.name;
  e.endpoint = bus_.connect(c.endpoint());
  auto options = component_options(scenario_);
  if (!timing_folder_.empty()) options.timing_file = record::timing_file(timing_folder_, c.name);
  e.component = make_service(scenario_, c, *e.endpoint, std::move(options), catalog_);
  e.component->begin();
  entries_.push_back(std::move(e));
}

void InlineLauncher::finish(Entry& e) {
  const int code = e.component->end();
  e.component.reset();
  e.endpoint.reset();  // leave the bus: readers see the writer go, as with a process that ends
  events_.push(LocalEvent{LocalEvent::Kind::ChildExited, e.name, code, "exited with code " + std::to_string(code)});
}

bool InlineLauncher::pump() {
  bool any = false;
  // Rounds until nothing is left to do, at most 64: the runner gets its turn (records, supervision) regularly.
  for (int round = 0; round < 64; ++round) {
    bool worked = false;
    const auto now = std::chrono::steady_clock::now();  // a component that has events reads the clock after each
    for (auto& e : entries_) {
      if (!e.component) continue;
      worked = e.component->poll(now) || worked;
      if (e.component->finished()) finish(e);
    }
    std::erase_if(entries_, [](const Entry& e) { return !e.component; });
    any = any || worked;
    if (!worked) break;
  }
  return any;
}

std::chrono::steady_clock::time_point InlineLauncher::next_deadline() const {
  auto t = std::chrono::steady_clock::time_point::max();
  for (const auto& e : entries_) t = std::min(t, e.component->next_deadline());
  return t;
}

void InlineLauncher::stop_all(std::chrono::milliseconds grace) {
  for (auto& e : entries_) e.component->request_stop();
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (!entries_.empty() && std::chrono::steady_clock::now() < deadline) pump();
  for (auto& e : entries_) finish(e);  // request_stop is handled at the next poll; these did not get one
  entries_.clear();
}

void InlineLauncher::signal(const std::string& name, int sig) {
  if (sig != SIGKILL && sig != SIGTERM) return;
  for (auto& e : entries_) {
    if (e.name == name) e.component->request_stop();
  }
}

int InlineLauncher::pid_of(const std::string& name) const {
  for (const auto& e : entries_) {
    if (e.name == name) return 0;
  }
  return -1;
}

std::string InlineLauncher::describe(const std::string& name) const {
  for (const auto& e : entries_) {
    if (e.name == name) return "in-process";
  }
  return {};
}

}  // namespace dobcsim::services
