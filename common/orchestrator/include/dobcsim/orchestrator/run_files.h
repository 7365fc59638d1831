#pragma once
// The runner's file chores apart from the recording (recorder.h) and the reports' contents (run_report.h): clearing
// an earlier run's outputs from the folder, and merging the components' timing files (record/step_timing.h).
#include "dobcsim/config/scenario.h"

#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace dobcsim::services {

/// metrics.json, metrics.partial.json, network.csv, run.json, timing.json and timing/ of an earlier run in `dir` are
/// removed, so that none passes for this run's (the recording's PartialFile removes the earlier recording.csv).
/// Throws record::FileWriteError naming the file that could not be removed. Returns `dir`.
const std::filesystem::path& remove_earlier_outputs(const std::filesystem::path& dir);

/// timing.json in `out_dir` from the components' timing/<name>.json (every component has ended), in the scenario's
/// order; the components of `launched` that left no file are listed as missing; the folder goes once every file was
/// read. Never a fault (timing is about the run, not of it): errors and the summary line are said on stderr.
/// Appends timing.json to `files` when it is written.
void merge_timing(const config::Scenario& scenario, const std::set<std::string>& launched, const std::filesystem::path& out_dir,
                  std::vector<std::filesystem::path>& files);

}  // namespace dobcsim::services
