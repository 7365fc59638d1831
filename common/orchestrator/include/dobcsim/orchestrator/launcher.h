#pragma once
// Starting and stopping the components of a run: as OS processes (ProcessLauncher, the distributed run over
// Fast DDS) or in the runner's own thread on an in-memory bus (InlineLauncher, the in-process run of the same service code).
// Either way, a component's end is reported to the runner's inbox as LocalEvent{ChildExited, name, code, text}.
#include "dobcsim/orchestrator/spawn.h"
#include "dobcsim/config/scenario.h"
#include "dobcsim/runtime/in_memory_bus.h"
#include "dobcsim/services/service_factory.h"

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace dobcsim::services {

/// How a launcher's components run: what the supervision may expect of them (an external component's exit is
/// not the runner's to see).
enum class LaunchKind { Process, InProcess, External };

class Launcher {
 public:
  virtual ~Launcher() = default;
  virtual LaunchKind kind() const = 0;
  virtual void start(const PlannedComponent& component) = 0;
  /// Asks every running component to stop, waits up to `grace`, then kills what is left; returns when all ended.
  virtual void stop_all(std::chrono::milliseconds grace) = 0;
  /// Sends a signal to one component: SIGKILL ends it at once, SIGTERM asks it to stop, SIGSTOP freezes it
  /// (processes only; a thread treats SIGKILL and SIGTERM as a stop request). Unknown names are ignored.
  virtual void signal(const std::string& name, int sig) = 0;
  /// "pid 1234" or "in-process"; empty if unknown.
  virtual std::string describe(const std::string& name) const = 0;
  /// The process id of a component this launcher started as a process (for binding its identity); 0 if it did
  /// not start it as a process (a thread, or started by someone else), −1 if it did not start it at all.
  virtual int pid_of(const std::string& name) const = 0;
  /// Components that run in the runner's own thread (InlineLauncher) do their queued work here; true if any did.
  virtual bool pump() { return false; }
  /// When such a component next has something to do without an event (else: never).
  virtual std::chrono::steady_clock::time_point next_deadline() const { return std::chrono::steady_clock::time_point::max(); }
  /// Timing (the runner's --timing): components started from now on measure their compute time per step and write
  /// it to record::timing_file(folder, name) when they end (a process: --timing FILE). An ExternalLauncher's
  /// components are started by someone else: they are not told.
  virtual void time_components(const std::filesystem::path& folder) { (void)folder; }
};

struct ProcessOptions {
  std::filesystem::path bin_dir;        ///< where dobcsim-plant etc. are
  std::filesystem::path scenario_file;  ///< the resolved scenario every component loads
  int domain = 0;
  std::string run_id;                   ///< passed to every component (--run-id)
  std::filesystem::path qos_file;       ///< empty: the components' default
  std::filesystem::path pki_dir;        ///< DDS Security: the run's PKI (--pki); empty: none
  std::string participant_profile;      ///< --dds-profile for every component; empty: their default
  std::string discovery_server;         ///< --discovery-server IP:PORT for every component; empty: none
  std::string peers;                    ///< --peers IP,IP for every component; empty: none
  /// A command each component's executable is started under (`ip netns exec NS`, `taskset -c 1`), by component
  /// name; "*" for every component without its own. The component's own arguments follow it.
  std::map<std::string, std::vector<std::string>> wrap;
  std::filesystem::path log_dir;        ///< stdout and stderr of each component go to <log_dir>/<name>.log
  /// Where user components (`component: NAME`) are looked for, in order (the runner puts --component-path,
  /// $DOBCSIM_COMPONENT_PATH, the folder of the dobcsim executables, then $PATH here).
  std::vector<std::filesystem::path> component_path;
};

/// How a component's process ended, for the verdict (LocalEvent text): runtime::describe_wait_status, and unless it
/// ended as the runner may ask (code 0, kExitStopped, SIGKILL, SIGTERM) the line of its log that says why
/// (runtime::error_line; `program`: the component's executable, whose own report is preferred):
/// `exited with code 1; its log says: "…/dobcsim-plant: …" (<out>/logs/plant.log)`.
std::string exit_text(int wait_status, const std::filesystem::path& log, const std::string& program = {});

/// The executable that runs a role: "dobcsim-plant", "dobcsim-disturbance", "dobcsim-observer", "dobcsim-controller".
std::string executable_name(runtime::Role role);

/// The executable of a planned component: the role's in `bin_dir`, or a user component's: an absolute path as
/// given, else the first executable file of that name in `search`. Throws std::runtime_error listing where it
/// looked if there is none.
std::filesystem::path executable_for(const PlannedComponent& component, const std::filesystem::path& bin_dir,
                                     const std::vector<std::filesystem::path>& search);

/// The arguments an executable_for() needs before the usual ones: {"--script", FILE} for a Python law, else none.
std::vector<std::string> component_args(const PlannedComponent& component);

/// The directories of a PATH-like list ("a:b:c"; empty entries skipped).
std::vector<std::filesystem::path> split_path_list(const std::string& list);

class ProcessLauncher final : public Launcher {
 public:
  LaunchKind kind() const override { return LaunchKind::Process; }
  /// Throws std::runtime_error naming every missing or non-executable program before anything is started.
  ProcessLauncher(ProcessOptions options, const std::vector<PlannedComponent>& components, runtime::Inbox& events);
  ~ProcessLauncher() override;
  void start(const PlannedComponent& component) override;
  void stop_all(std::chrono::milliseconds grace) override;
  void signal(const std::string& name, int sig) override;
  std::string describe(const std::string& name) const override;
  int pid_of(const std::string& name) const override;
  void time_components(const std::filesystem::path& folder) override { timing_folder_ = folder; }

 private:
  struct Child {
    pid_t pid = -1;
    std::thread reaper;
    bool exited = false;
  };
  ProcessOptions options_;
  runtime::Inbox& events_;
  std::map<std::string, std::filesystem::path> executables_;  // resolved once, before anything starts
  std::filesystem::path timing_folder_;                       // time_components(); empty: no timing
  std::uint64_t starts_ = 0;  // components started: each has its TMPDIR <log_dir>/tmp/<name>-<n>, removed when it ends
  mutable std::mutex mutex_;
  std::map<std::string, std::unique_ptr<Child>> children_;
};

/// In-process mode: every component in this thread, on the in-memory bus. pump() gives each component its turn
/// (Component::poll: what is queued for it and its due timers) until none has anything to do or a bound is reached;
/// the runner calls it in its loop. No thread hand-offs: a lockstep step is a few function calls, and the
/// components run the same service code, in the same order of events per component, as in their own processes.
class InlineLauncher final : public Launcher {
 public:
  LaunchKind kind() const override { return LaunchKind::InProcess; }
  /// `catalog`: the component kinds it builds from (the built-in ones by default; a test may add its own).
  InlineLauncher(const config::Scenario& scenario, runtime::InMemoryBus& bus, runtime::Inbox& events, Catalog catalog = {});
  ~InlineLauncher() override;
  void start(const PlannedComponent& component) override;
  void stop_all(std::chrono::milliseconds grace) override;
  void signal(const std::string& name, int sig) override;
  std::string describe(const std::string& name) const override;
  int pid_of(const std::string& name) const override;
  bool pump() override;
  std::chrono::steady_clock::time_point next_deadline() const override;
  void time_components(const std::filesystem::path& folder) override { timing_folder_ = folder; }

 private:
  struct Entry {
    std::string name;
    std::unique_ptr<runtime::Endpoint> endpoint;
    std::unique_ptr<runtime::Component> component;
  };
  void finish(Entry& e);
  const config::Scenario& scenario_;
  runtime::InMemoryBus& bus_;
  runtime::Inbox& events_;
  Catalog catalog_;
  std::vector<Entry> entries_;  // in start order
  std::filesystem::path timing_folder_;  // time_components(); empty: no timing
};

/// Components started by someone else (docker compose, another terminal): start() only waits for them to show up,
/// stop_all() leaves stopping to the runner's STOP/ABORT command, and their death is noticed by their heartbeat.
class ExternalLauncher final : public Launcher {
 public:
  LaunchKind kind() const override { return LaunchKind::External; }
  void start(const PlannedComponent&) override {}
  void stop_all(std::chrono::milliseconds) override {}
  void signal(const std::string&, int) override {}
  std::string describe(const std::string&) const override { return "external"; }
  int pid_of(const std::string&) const override { return 0; }
};

using runtime::describe_wait_status;  ///< dobcsim/orchestrator/spawn.h

}  // namespace dobcsim::services
