#pragma once
// Recorder: joins the samples of every topic by step into one row per sample interval k = 0..N−1 and writes
// each row to CSV the moment it is complete (rows are flushed in order, so a crash loses no complete step).
//
// Row k: t_k, x_k, y_k, u_k (the input the plant held over [t_k, t_{k+1}), from plant output k+1), the
// controller it came from, d_k and w_k (as the plant saw them), and each observer's d̂_k, ŵ_k. Numbers are written as the shortest text
// that reads back to the same double, so equal runs give equal bytes.
// A sample that arrives twice must be identical (a re-send); a conflicting duplicate is an error.
#include "dobcsim/config/scenario.h"
#include "dobcsim/record/metrics.h"
#include "dobcsim/runtime/messages.h"

#include <cstdint>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dobcsim::services {

class Recorder {
 public:
  /// `csv` may be null (nothing written). The header is written at construction.
  Recorder(const config::Scenario& scenario, std::ostream* csv);

  /// Throws std::runtime_error on a conflicting duplicate or a sample that does not fit the scenario.
  void on_message(const runtime::Message& message);

  std::uint64_t rows_written() const { return next_row_; }
  bool complete() const { return next_row_ >= steps_; }
  /// What the next row still waits for, e.g. "plant output 124, estimate 'dob' 123".
  std::string waiting_for() const;
  const record::Recording& recording() const { return recording_; }

 private:
  struct Row {
    std::optional<runtime::PlantOutput> output;
    std::optional<Eigen::VectorXd> u;
    std::string u_source;
    std::map<std::string, runtime::Estimate> estimates;
  };
  void write_ready_rows();
  bool ready(const Row& row) const;

  std::uint64_t steps_;
  std::vector<std::string> observers_;
  std::ostream* csv_;
  std::uint64_t next_row_ = 0;
  std::map<std::uint64_t, Row> rows_;
  record::Recording recording_;
};

/// The CSV header the recorder writes for a scenario.
std::string csv_header(const config::Scenario& scenario);

}  // namespace dobcsim::services
