#pragma once
// Recorder: joins the components' record batches (dobcsim/record) by step into one row per sample interval
// k = 0..N−1 and writes each row to CSV as soon as it is complete, in order, straight to the file (no user-space
// buffer), so a crash loses no complete step; rows are appended whole (record::PartialFile), and a failed write
// throws record::FileWriteError naming the file and the error.
//
// Row k: t_k, x_k, y_k, u_k (the input the plant held over [t_k, t_{k+1}), reported with sample k+1), the
// owner's command before bumpless blending (ucmd), the controller it came from, d_k and w_k (as the plant saw them), and each observer's d̂_k, ŵ_k. Numbers are written
// as the shortest text that reads back to the same double, so equal runs give equal bytes.
// A step reported twice must be reported identically; a conflicting duplicate is an error.
//
// Memory does not grow with the run: a row is kept only until it is written; the metrics are accumulated as the rows
// are written (record::MetricsAccumulator) and so is the tally of held inputs run.json's quality reads.
#include "dobcsim/config/scenario.h"
#include "dobcsim/record/atomic_file.h"
#include "dobcsim/record/metrics.h"
#include "dobcsim/runtime/messages.h"

#include <cstdint>
#include <deque>
#include <set>
#include <string>
#include <vector>

namespace dobcsim::services {

class Recorder {
 public:
  /// `csv` may be null (nothing written). The header is written at construction.
  Recorder(const config::Scenario& scenario, record::PartialFile* csv);

  /// Takes RecordBatch messages (others are ignored). Throws std::runtime_error on a conflicting duplicate or a
  /// batch whose width does not fit the scenario, record::FileWriteError if the CSV cannot be written.
  void on_message(const runtime::Message& message);

  /// The observer `name` has ended (crashed, a standby took over): the rows it has not reported get empty cells for
  /// it, its later reports are ignored, and the rows that were waiting only for it are written.
  void observer_ended(const std::string& name);

  /// Rows joined so far (and, with a CSV, written to it: a failed write leaves the rows before it).
  std::uint64_t rows_written() const { return written_; }
  bool complete() const { return next_row_ >= steps_; }
  /// What the next row still waits for, e.g. "the plant's sample 124, observer 'dob' at step 123".
  std::string waiting_for() const;
  /// The metrics over the rows written to the CSV (all of them, once complete()).
  const record::MetricsAccumulator& metrics() const { return metrics_; }

  /// Real time: rows whose controller column ends in " (held)" (the owner's command missed its deadline), over the
  /// rows joined (a row whose write failed included).
  struct HeldInputs {
    std::uint64_t rows = 0;        ///< rows joined
    std::uint64_t held = 0;        ///< of those, held
    std::uint64_t startup = 0;     ///< held rows before the first row that was not
    bool started_up = false;       ///< a row that was not held has come
    std::uint64_t longest = 0;     ///< the longest run of consecutive held rows after start-up
    std::uint64_t longest_at = 0;  ///< its first row
    std::uint64_t run = 0;         ///< the current run of held rows
    void add(const std::string& source);
  };
  const HeldInputs& held_inputs() const { return held_; }

 private:
  /// Row k as it is joined: its numbers in CSV order [x_k, y_k, u_k, ucmd_k, d_k, w_k, then d̂_k, ŵ_k of each
  /// observer], and which reports came: the plant's sample k, its sample k + 1 (with u_k), each observer's.
  struct Row {
    std::vector<double> values;
    std::string u_source;
    std::vector<unsigned char> have;  ///< [plant, u, observer 1, observer 2, …]
  };
  void take_plant(const runtime::RecordBatch& b);
  void take_observer(const runtime::RecordBatch& b, std::size_t observer);
  void write_ready_rows();
  bool ready(const Row& row) const;
  /// Row k ≥ next_row_ (k < steps_), made empty if it is not there yet.
  Row& row(std::uint64_t k);

  std::uint64_t steps_;
  double step_;
  Eigen::Index n_, p_, m_, q_;
  Eigen::Index width_;  ///< numbers in a row
  std::vector<std::string> observers_;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> active_;
  std::set<std::size_t> ended_;  ///< observers that have ended (observer_ended)  ///< each observer's steps [first, end) (Scenario::active_steps)
  record::PartialFile* csv_;
  std::uint64_t next_row_ = 0;
  std::uint64_t written_ = 0;
  bool lost_ = false;  ///< a write to the CSV failed: the rows from then on are never counted as written
  std::deque<Row> rows_;     ///< rows_[i] is row next_row_ + i
  std::vector<Row> spare_;   ///< written rows, kept for their storage
  std::string block_;        ///< the CSV text of the rows written at once
  std::vector<Row> done_;    ///< the rows in block_, for the metrics once it is written
  record::MetricsAccumulator metrics_;
  HeldInputs held_;
  Eigen::VectorXd x_, u_, u_cmd_, d_;  ///< a written row's parts, as the metrics take them
  std::vector<Eigen::VectorXd> d_hat_;
  std::vector<const Eigen::VectorXd*> d_hat_of_;
};

/// The CSV header the recorder writes for a scenario.
std::string csv_header(const config::Scenario& scenario);

}  // namespace dobcsim::services
