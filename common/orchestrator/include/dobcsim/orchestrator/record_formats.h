#pragma once
// Recordings in the formats people open (`dobcsim-run --record csv,mcap,mat`): recording.csv is always written (it
// is what the recorder writes row by row, crash-safe, and the source the others are converted from once the run has
// ended); recording.mcap (Foxglove, PlotJuggler: JSON channels per loop topic, zstd chunks, the scenario attached)
// and recording.mat (MATLAB, scipy: one struct of column vectors with units) are converted from it
// (common/formats). Units come from run.json's "signals" (the scenario's `signals:` section); metadata is the
// scenario's, never the wall clock's, so equal runs give equal bytes.
#include "dobcsim/config/scenario.h"

#include <filesystem>
#include <string>
#include <vector>

namespace dobcsim::orchestrator {

using RecordFormat = config::RecordFormat;  // declared with run.record, its names in config::kRecordFormatNames

/// "csv,mcap,mat" (any order, each once, csv implied). Throws std::invalid_argument naming the value and what is
/// expected.
std::vector<RecordFormat> parse_record_formats(const std::string& list);

/// Converts <dir>/recording.csv into each of `formats` but csv; returns the files written. Throws what the writers
/// throw (a bad cell of the CSV at its line:column, a file that cannot be written, naming it).
std::vector<std::filesystem::path> write_recording_formats(const config::Scenario& scenario, const std::filesystem::path& dir,
                                                           const std::vector<RecordFormat>& formats);

}  // namespace dobcsim::orchestrator
