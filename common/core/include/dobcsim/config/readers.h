#pragma once
// Typed reads from a ConfigNode with the error discipline of scenario files: every failure throws a
// ConfigError that names file:line:column, the key path, the value found and what was expected.
//
// Numbers: YAML numbers, or multiples of pi written "pi", "10*pi", "-2.5*pi", "pi/2", "3*pi/4".
// NaN and ±inf are refused everywhere.
// Matrices: a list of rows [[a, b], [c, d]], or one of {identity: n}, {zeros: [rows, cols]},
// {diag: [a, b, ...]}, {transpose: <matrix>}. Vectors: a flat list [a, b, ...] or {zeros: n}.
#include "dobcsim/config/config_node.h"

#include <Eigen/Core>

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace dobcsim::config {

/// Reads a map and refuses keys it was not asked about: call finish() after the last read.
class MapReader {
 public:
  MapReader(const ConfigNode& node, std::initializer_list<std::string_view> allowed);
  MapReader(const ConfigNode& node, std::vector<std::string> allowed);
  const ConfigNode& node() const { return node_; }
  const ConfigNode& required(const std::string& key) const;
  const ConfigNode* optional(const std::string& key) const;
  bool has(const std::string& key) const { return node_.find(key) != nullptr; }
  /// Throws for the first key not in the allowed list, listing the allowed ones.
  void finish() const;

 private:
  const ConfigNode& node_;
  std::vector<std::string> allowed_;
};

double as_double(const ConfigNode& node);
/// Largest |entry| of a matrix or vector: double precision keeps about 16 digits, so an entry of 1e15 next to
/// entries of order 1 already leaves none of them any significance in A0 + B0 K, e^{Ah} or a Riccati solution.
inline constexpr double kMaxEntry = 1e15;
/// as_double with |value| ≤ kMaxEntry (the entries of matrices and vectors).
double as_entry(const ConfigNode& node);
/// as_double with lo ≤ value ≤ hi (or lo < value when lo_open).
double as_double_in(const ConfigNode& node, double lo, double hi, bool lo_open = false);
std::int64_t as_int(const ConfigNode& node, std::int64_t lo, std::int64_t hi);
bool as_bool(const ConfigNode& node);
std::string as_string(const ConfigNode& node);
/// One of `choices`; the error lists them.
std::string as_choice(const ConfigNode& node, std::initializer_list<std::string_view> choices);
std::string as_choice(const ConfigNode& node, const std::vector<std::string>& choices);
std::string as_choice(const ConfigNode& node, const std::vector<std::string_view>& choices);
/// Most rows or columns of a matrix and entries of a vector. A 1000×1000 matrix is 8 MB and the loader's checks
/// on it (eigenvalues, Riccati) take seconds; larger sizes would run the machine out of memory before an error.
inline constexpr Eigen::Index kMaxDimension = 1000;
/// rows/cols < 0: any size up to kMaxDimension.
Eigen::MatrixXd as_matrix(const ConfigNode& node, Eigen::Index rows = -1, Eigen::Index cols = -1);
Eigen::VectorXd as_vector(const ConfigNode& node, Eigen::Index size = -1);
/// Throws at `node` if m is not rows×cols, explaining `why` (e.g. "rows of A0").
void require_shape(const ConfigNode& node, const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols,
                   const std::string& why);

/// Parses a scalar number as written in a scenario ("0.5", "10*pi"); false if it is not one.
bool parse_number(std::string_view text, double& out);
/// Shortest text that reads back to exactly the same double (std::to_chars).
std::string format_double(double value);

}  // namespace dobcsim::config
