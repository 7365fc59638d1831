#pragma once
// Declared parameters (ros2_control's declared parameters, Drake's config structs): each has a name, a kind, a
// unit, a description, an optional default and, for numbers, a range. This is the one parameter system of dobcsim:
// - a user component declares its schema once, and the same declaration parses the scenario's `params:` map
//   (unknown key, wrong kind, out of range or missing → the scenario's file:line:column error), prints the
//   reference (`--params`) and documents it;
// - the built-in observers and laws declare theirs the same way (builtin_params.h). Their keys sit directly in
//   the component's section (`controllers.NAME.K`), and the scenario's key reference, its parsing and the resolved
//   scenario follow from the declaration.
//
//   controllers:
//     mine: {component: saturated-dobc, observer: dob, params: {K: [[...]], u_max: 20}}
//     dobc: {law: dobc, observer: dob, K: [[...]]}
#include "dobcsim/config/config_node.h"

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dobcsim::config {

enum class ParamKind { Number, Integer, Bool, String, Choice, Vector, Matrix };

/// What an absent vector or matrix with a default is: empty ("not given"), or zeros or the identity of its shape.
enum class ParamFill { Empty, Zeros, Identity };

struct ParamSpec {
  std::string name;
  ParamKind kind = ParamKind::Number;
  std::string unit;         ///< e.g. "deg", "rad/s", "1" for dimensionless; "" if not applicable
  std::string description;
  std::optional<std::string> default_text;  ///< as written in YAML ("20", "[1, 2]"); none: required
  double min = -std::numeric_limits<double>::infinity();  ///< Number/Integer: allowed range [min, max]
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;    ///< min < value instead of min ≤ value
  std::string rows;         ///< Vector: its size; Matrix: its rows. A number, n, m, p, q (the loop's sizes), or a sum
                            ///< of them ("n+q"); "" any
  std::string cols;         ///< Matrix: its columns, the same way
  std::vector<std::string> choices;       ///< Choice: the words allowed
  ParamFill fill = ParamFill::Empty;      ///< Vector/Matrix with a default: what the default is
};

/// Sizes of the loop a component runs in, for shapes like "m × n": n states, m inputs, p outputs, q exosystem states.
struct LoopSizes {
  Eigen::Index n = 0, m = 0, p = 0, q = 0;
};

/// The allowed range of a number: min ≤ value ≤ max (min < value when min_open).
struct ParamRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
};

/// A component's declared parameters, built fluently:
///   ParamSchema().matrix("K", "m", "n", "", "state feedback gain").number("u_max", "deg", "input limit", {0, 1e6, true})
class ParamSchema {
 public:
  using Range = ParamRange;
  ParamSchema& number(std::string name, std::string unit, std::string description, Range range = {},
                      std::optional<double> default_value = std::nullopt);
  ParamSchema& integer(std::string name, std::string description, Range range = {},
                       std::optional<std::int64_t> default_value = std::nullopt);
  ParamSchema& boolean(std::string name, std::string description, std::optional<bool> default_value = std::nullopt);
  ParamSchema& string(std::string name, std::string description, std::optional<std::string> default_value = std::nullopt);
  ParamSchema& choice(std::string name, std::vector<std::string> choices, std::string description,
                      std::optional<std::string> default_value = std::nullopt);
  /// Shapes: a number, or 'n', 'm', 'p', 'q' for the loop's sizes, or a sum of those ("n+q"); "" any.
  /// Not required: absent is empty (Params::has is false), or `fill` (zeros, the identity) of the shape.
  ParamSchema& vector(std::string name, std::string size, std::string unit, std::string description, bool required = true,
                      ParamFill fill = ParamFill::Empty);
  ParamSchema& matrix(std::string name, std::string rows, std::string cols, std::string unit, std::string description,
                      bool required = true, ParamFill fill = ParamFill::Empty);

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(const std::string& name) const;  ///< nullptr if not declared
  /// The reference as a Markdown table: key, kind/shape, unit, default, range, description.
  std::string markdown() const;

 private:
  ParamSchema& add(ParamSpec spec);
  std::vector<ParamSpec> specs_;
};

/// A parameter's kind and shape as the reference says it ("matrix (m × n)"), and its range ("0 < value ≤ 1"; "" if
/// none; a choice's words).
std::string param_kind_text(const ParamSpec& p);
std::string param_range_text(const ParamSpec& p);
/// Its default as the reference says it: as written, "0" or "identity" (a fill), or "required".
std::string param_default_text(const ParamSpec& p);

/// Parameter values, parsed and checked against a schema.
class Params {
 public:
  Params() = default;
  /// Parses `node` (a map, or null/absent for "no params") against `schema`; throws config::ConfigError at the
  /// offending key (unknown key, listing the declared ones; wrong kind, shape or range; missing required key).
  static Params parse(const ConfigNode* node, const ParamSchema& schema, const LoopSizes& sizes,
                      const SourceLocation& owner);
  /// Reads one parameter: `given` (its value in the scenario), or, if null, its default (a required one missing is
  /// an error at `owner`, the section that should hold it).
  void read(const ParamSpec& spec, const ConfigNode* given, const ConfigNode& owner, const LoopSizes& sizes);
  /// Replaces a value found at load (a designed gain), so the resolved scenario holds it.
  void set(const std::string& name, Eigen::MatrixXd value);

  double number(const std::string& name) const;
  std::int64_t integer(const std::string& name) const;
  bool boolean(const std::string& name) const;
  const std::string& string(const std::string& name) const;  ///< a String or a Choice
  const Eigen::VectorXd& vector(const std::string& name) const;  ///< empty if optional and not given
  const Eigen::MatrixXd& matrix(const std::string& name) const;  ///< empty if optional and not given
  bool has(const std::string& name) const;

 private:
  std::map<std::string, double> numbers_;
  std::map<std::string, std::int64_t> integers_;  // integers and booleans
  std::map<std::string, std::string> strings_;
  std::map<std::string, Eigen::VectorXd> vectors_;
  std::map<std::string, Eigen::MatrixXd> matrices_;
};

}  // namespace dobcsim::config
