#pragma once
// The runner: launches the components of a scenario, holds them at a start barrier until every endpoint has
// matched its peers (both sides, so no first sample is lost), releases the loop, records every step, plays the
// scenario's timeline, and supervises.
//
// Timeline (lockstep and real time alike): for an event at step k_e the runner sends RunUntil(k_e), waits until
// the plant holds before sample k_e, acts (start a controller and wait until it has matched everyone; stop or kill
// one), updates the list of controllers the plant may obey, and releases the plant. So a scripted swap happens at
// the same step on every run. A controller with launch: manual that appears (started by hand) joins the same way
// at the next step boundary. Disturbance events need no hold: the generator knows them in advance.
//
// Verdicts name the component at fault when one dies, fails, rejects a sample, stops answering (no heartbeat)
// or stops making progress; the runner then stops the others and keeps the recording up to the last complete step.
// A controller that dies is not fatal while another controller of the plant's list is alive: the plant fails
// over to it (liveliness); with none left the run stops.
//
//   Inputs:  dobcsim/record (the recording), dobcsim/run/status (readiness, heartbeats, failures, loop figures),
//            the launcher's ChildExited events
//   Output:  dobcsim/run/command  RunUntil(k) with the controllers the plant may obey, then Stop or Abort
//   Files:   <out>/recording.csv (written as recording.csv.partial and renamed at the end; kept as .partial if a
//            row could not be written), <out>/metrics.json (a complete run only), <out>/metrics.partial.json (a
//            failed run: the same figures over the rows it recorded, with "complete": false, "failed_at": {step, t},
//            "recorded": {rows, t: [first, last]}, "window_recorded" and the verdict; the window's figures are null
//            when no recorded row falls in it), <out>/network.csv (a scenario with a network section),
//            <out>/run.json (always: status ok | failed | degraded, verdict, which metrics file, failed_at, quality,
//            signals). Every write is checked (record/atomic_file.h): a file that cannot be kept fails the run, naming
//            it and the error.
//
// Quality (run.json "quality": verdict ok | degraded, reasons, thresholds, measured): a real-time run is judged
// against the scenario's run.quality — deadline misses ≤ max_miss_fraction of the steps, no input held for more than
// max_held_steps consecutive steps after start-up (the steps before the first command that came in time), the
// plant's latency p99 ≤ max_latency_p99 (default h/2). A degraded run's verdict lists the figures that broke a
// threshold and the run exits kExitDegraded, unless accepted (RunnerOptions::accept_degraded, run.quality.accept:
// then kExitOk, status ok, quality still degraded, "accepted": true). A lockstep run is always ok (its "why" says so).
// A failed run stays failed (kExitFailed) whatever its quality.
//
// Signals (run.json "signals"): every column of recording.csv → {name, unit} from the scenario's `signals` (the
// column's own name and "" where none is declared), for plots and for recordings' metadata (MCAP, MAT).
//
// Timing (RunnerOptions::timing or run.timing: on; record/step_timing.h): the launcher has every component it starts
// write its compute time per step to <out>/timing/<name>.json when it ends; once all have ended the runner merges
// them into <out>/timing.json (components in the scenario's order; "missing": those launched that left no file, a
// killed one) and removes <out>/timing. Nothing of it goes into recording.csv, metrics.json or run.json, which are
// the same bytes with and without it (run.json's wall-clock fields aside, as always); a timing.json that cannot be
// written is said on stderr and fails nothing. Components started elsewhere (ExternalLauncher) are not timed.
#include "dobcsim/config/scenario.h"
#include "dobcsim/util/exit_codes.h"
#include "dobcsim/runtime/endpoint.h"
#include "dobcsim/orchestrator/launcher.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace dobcsim::services {

/// A fault to inject for testing supervision: send `signal` to component `name` once `at_step` steps are recorded.
struct InjectedFault {
  std::string name;
  int signal = 9;  ///< SIGKILL; SIGSTOP freezes the process
  std::uint64_t at_step = 0;
};

struct RunnerOptions {
  std::filesystem::path out_dir;
  std::string run_id;   ///< written to run.json; the components of the run were given the same id
  int domain = 0;       ///< for the join commands the runner prints
  std::filesystem::path pki_dir;  ///< DDS Security: the run's PKI (in run.json and the join commands); empty: none
  bool progress = true;   ///< progress line on stderr
  std::chrono::milliseconds heartbeat_timeout{3000};
  std::vector<InjectedFault> faults;
  bool accept_degraded = false;  ///< --accept-degraded: a degraded real-time run exits kExitOk (still reported degraded)
  /// --timing (or the scenario's run.timing: on): <out>/timing.json, the components' compute time per step.
  bool timing = false;
  /// The discovery server the run's participants use (--discovery-server IP:PORT); empty: none. A start or join
  /// timeout names it.
  std::string discovery_server;
  /// false (--no-recording, a sweep's runs): no recording.csv; the metrics are still computed as the rows are joined.
  bool record = true;
};

struct RunResult {
  int exit_code = kExitOk;  ///< util/exit_codes.h: kExitOk, kExitFailed, kExitDegraded
  std::string headline = "OK";  ///< the verdict line's first words: OK, FAILED, DEGRADED or "DEGRADED (accepted)"
  std::string status = "ok";    ///< run.json "status": ok, failed or degraded (a degraded run accepted is ok)
  std::string verdict;
  bool partial_metrics = false;  ///< a failed run whose metrics.partial.json was written
  std::uint64_t rows = 0;
  double wall_seconds = 0.0;  ///< from the release to the end: the loop, the components' exit, the files
  double loop_seconds = 0.0;  ///< from the release to the last row recorded (0: the run did not complete)
  runtime::LoopStats stats;  ///< the plant's last report
  std::vector<std::filesystem::path> files;  ///< outputs written, fsync'd and renamed to their final names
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
