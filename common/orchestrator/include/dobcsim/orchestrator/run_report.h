#pragma once
// What a run reports besides its recording, built from what the runner gathered. Pure: text in memory, no files
// (the runner writes them atomically); runner.h describes the files and their keys.
//
//   judge_quality         a real-time run against run.quality's thresholds (deadline misses, held inputs, latency
//                         p99); a lockstep run is always ok
//   run_json              run.json: status, verdict, notes, the metrics file, failed_at, quality, mode, security,
//                         rows and wall-clock rates, dropped and refused participants, the plant's loop figures, the
//                         real-time links, the signals (each recording column → name and unit)
//   partial_metrics_json  metrics.partial.json of a failed run: the metrics over the rows recorded, "complete":
//                         false, failed_at, recorded, window_recorded (null for the window's figures when no recorded
//                         row falls in the window) and the verdict
#include "dobcsim/config/scenario.h"
#include "dobcsim/orchestrator/link_report.h"
#include "dobcsim/orchestrator/recorder.h"
#include "dobcsim/orchestrator/runner.h"
#include "dobcsim/record/metrics.h"
#include "dobcsim/runtime/messages.h"

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace dobcsim::services {

struct Quality {
  bool realtime = false;
  bool degraded = false;
  std::vector<std::string> reasons;  ///< each threshold broken, with its figures
  std::string figures;               ///< the reasons joined by "; ", for the verdict line
  // Real time: what was judged (run.json quality.thresholds and quality.measured).
  double max_p99_ms = 0;
  double miss_fraction = 0;
  std::uint64_t steps = 0;
  runtime::LoopStats stats;
  Recorder::HeldInputs held;
};

/// The quality of a run that recorded `rows` rows, from the plant's last loop figures and the recorder's tally of
/// held inputs: deadline misses over the steps ≤ run.quality.max_miss_fraction; the longest run of consecutive held
/// inputs after start-up ≤ max_held_steps (no row in time at all: degraded); the plant's latency p99 ≤
/// max_latency_p99 (default h/2).
Quality judge_quality(const config::Scenario& scenario, const runtime::LoopStats& stats, const Recorder::HeldInputs& held,
                      std::uint64_t rows);

/// Samples dropped per topic name: from participants that are not admitted members (unbound), and malformed ones
/// from non-members.
struct Dropped {
  std::map<std::string, std::uint64_t> unbound, malformed;
  void add(const std::vector<runtime::TopicDrops>& drops);
};

struct RunReport {
  const RunResult* result = nullptr;  ///< status, verdict, rows, times, the plant's figures, partial_metrics
  Quality quality;
  bool accepted = false;      ///< a degraded run accepted (--accept-degraded, run.quality.accept)
  bool failed = false;
  std::uint64_t fail_step = 0;
  std::string run_id;
  int domain = 0;
  std::filesystem::path pki_dir;  ///< empty: not secure
  std::vector<std::string> notes;
  Dropped dropped;
  std::vector<runtime::RunCommand::Binding> refused;
  std::vector<MeasuredLink> links;  ///< real time with a network: configured beside measured
};

std::string run_json(const config::Scenario& scenario, const RunReport& report);

/// Throws std::exception if the metrics cannot be computed (the caller notes it and writes none).
std::string partial_metrics_json(const config::Scenario& scenario, const record::MetricsAccumulator& metrics,
                                 std::uint64_t rows_written, std::uint64_t fail_step, const std::string& verdict);

}  // namespace dobcsim::services
