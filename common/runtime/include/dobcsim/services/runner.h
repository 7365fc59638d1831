#pragma once
// The runner: launches the components of a scenario, holds them at a start barrier until every endpoint has
// matched its peers (both sides, so no first sample is lost), releases the lockstep, records every step, and
// supervises. Its verdict names the component at fault when one dies, fails, rejects a sample, stops
// answering (no heartbeat) or stops making progress; it then stops the others and keeps the recording up to
// the last complete step.
//
//   Inputs:  every data topic (for the recording), dobcsim/run/status (readiness, heartbeats, failures),
//            the launcher's ChildExited events
//   Output:  dobcsim/run/command  RunUntil(N + 1) with the controllers the plant may obey, then Stop or Abort
//   Files:   <out>/recording.csv, <out>/metrics.json (on success), <out>/run.json (always)
#include "dobcsim/config/scenario.h"
#include "dobcsim/runtime/endpoint.h"
#include "dobcsim/services/launcher.h"

#include <cstdint>
#include <filesystem>
#include <string>

namespace dobcsim::services {

/// A fault to inject for testing supervision: send `signal` to component `name` once `at_step` steps are recorded.
struct InjectedFault {
  std::string name;
  int signal = 9;  ///< SIGKILL; SIGSTOP freezes the process
  std::uint64_t at_step = 0;
};

struct RunnerOptions {
  std::filesystem::path out_dir;
  bool progress = true;   ///< progress line on stderr
  std::chrono::milliseconds heartbeat_timeout{3000};
  std::vector<InjectedFault> faults;
};

/// Exit codes of dobcsim-run.
enum RunExit : int { kRunOk = 0, kRunFailed = 1, kRunBadInput = 2, kRunSetupError = 3, kRunPlotFailed = 4 };

struct RunResult {
  int exit_code = kRunOk;
  std::string verdict;
  std::uint64_t rows = 0;
  double wall_seconds = 0.0;
};

class Runner {
 public:
  /// `endpoint` is the runner's own (spec: endpoint_spec(Role::Runner, "runner")); the launcher must report
  /// to endpoint.inbox().
  Runner(const config::Scenario& scenario, runtime::Endpoint& endpoint, Launcher& launcher, RunnerOptions options);
  RunResult run();

 private:
  struct Impl;
  const config::Scenario& scenario_;
  runtime::Endpoint& endpoint_;
  Launcher& launcher_;
  RunnerOptions options_;
};

}  // namespace dobcsim::services
