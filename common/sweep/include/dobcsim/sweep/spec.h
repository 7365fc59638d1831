#pragma once
// A sweep: base scenarios and the scenario keys to vary, expanded into cases (one run each).
//
//   name: a4d-uncertainty                     # default: the file's stem
//   scenarios: [../a4d/robust.yaml, ../a4d/dobc.yaml]   # relative to the sweep file
//   seed: 1                                   # of the random sample
//   mode: in-process | distributed            # how each run is run (default in-process)
//   grid:                                     # every combination of these lists (Cartesian product)
//     disturbance.w0[1]: [0.5, 1, 2]
//   sample:                                   # `count` random draws, each a value per key
//     count: 100
//     keys:
//       plant.f01[1].seed: {integers: [1, 1000000]}
//       plant.x0[1]:       {uniform: [-0.3, 0.3]}
//       disturbance.w0[2]: {normal: [0, 0.5]}          # mean, standard deviation
//       controllers.robust.epsilon: {choice: [0.05, 0.1, 0.2]}
//   set:                                      # derived keys: an expression of the sweep's variables (expression.h)
//     disturbance.W[1][2]: omega              #   a variable is a grid or sample key without '.' or '[' (omega),
//     disturbance.W[2][1]: -omega             #   not a scenario key: one value written into several entries
//   units: {omega: rad/s}                     # optional: units of varied keys, for the plots' axes
//
// Keys are paths into the resolved scenario (docs/scenarios.md): map keys joined by '.', list and matrix entries
// by [i] (1-based), e.g. plant.A0[3][2]. The value at a key must be a number there. A key that one scenario does
// not have (controllers.robust.* in the DOBC scenario) is left out of that scenario's runs — and out of its grid, so
// it has no duplicate runs; a key that none has is an error.
//
// Cases: for each scenario, for each point of its grid (the last key varies fastest), for each draw. The draws do not
// depend on the scenario or the grid point, so the runs of two controllers at the same case are paired: the same
// uncertainty, initial state and disturbance. Draw s of a key is a pure function of (seed, s, the key's path) (a
// counter-based generator): any slice of the cases (a Slurm array task) draws the same values as the whole sweep,
// and adding a key leaves the draws of the others as they were.
#include "dobcsim/config/config_node.h"
#include "dobcsim/config/include_path.h"
#include "dobcsim/sweep/expression.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dobcsim::sweep {

struct Distribution {
  enum class Kind { Uniform, Normal, Integers, Choice } kind = Kind::Uniform;
  double a = 0.0, b = 1.0;      ///< uniform [a, b]; normal mean a, std b; integers [a, b]
  std::vector<double> choices;  ///< choice
  /// The value of draw `sample` of the key whose id is `key` (pure).
  double draw(std::uint64_t seed, std::uint64_t sample, std::uint64_t key) const;
};

struct VariedKey {
  std::string path;  ///< as written, e.g. "plant.A0[3][2]"
  config::SourceLocation where;
  std::vector<double> grid;                 ///< grid keys
  std::optional<Distribution> distribution;  ///< sampled keys
};

/// A derived key: the scenario number at `path` is `expression` of the case's variables.
struct SetKey {
  std::string path;
  config::SourceLocation where;
  Expression expression;
};

/// Whether a varied key is one of the sweep's own variables (a name: letters, digits, '_', not starting with a
/// digit) rather than a path into the scenario (which always has a '.' or a '[').
bool is_variable(const std::string& key);

enum class RunMode { InProcess, Distributed };

/// A base scenario, loaded and checked when the sweep is loaded.
struct BaseScenario {
  std::filesystem::path path;  ///< absolute
  std::string name;            ///< its `name:` (unique in a sweep)
  std::string resolved;        ///< config::write_scenario of it, without the derived section
};

struct SweepSpec {
  std::string name;
  std::filesystem::path source;     ///< the sweep file
  std::vector<BaseScenario> scenarios;
  std::uint64_t seed = 1;
  RunMode mode = RunMode::InProcess;
  std::vector<VariedKey> grid;    ///< in file order
  std::uint64_t samples = 1;      ///< draws (1 when there is no sample section: the base values)
  std::vector<VariedKey> sampled;  ///< in file order
  std::vector<SetKey> set;         ///< in file order
  std::vector<std::pair<std::string, std::string>> units;  ///< varied key → unit, as declared
  /// The unit declared for a varied key, or "".
  std::string unit_of(const std::string& key) const;
  /// Grid points × draws: the most cases of one scenario (one that has every grid key).
  std::uint64_t cases_per_scenario() const;
};

/// Most cases in one sweep (a run folder each).
inline constexpr std::uint64_t kMaxCases = 1'000'000;

/// Loads a sweep file; its scenarios (relative to it) look for their includes as `include_path` says. Throws
/// config::ConfigError naming file:line:column, the key and what was expected.
SweepSpec load_sweep(const std::filesystem::path& path, const config::IncludePath& include_path = {});

/// One varied value of a case.
struct Setting {
  std::string path;
  double value = 0.0;
};

/// One run of the sweep.
struct Case {
  std::uint64_t index = 0;     ///< 0-based over the whole sweep
  std::size_t scenario = 0;    ///< into SweepSpec::scenarios
  std::uint64_t point = 0;     ///< point of the scenario's grid
  std::uint64_t sample = 0;    ///< draw
  std::vector<Setting> settings;  ///< grid keys then sampled keys, in file order (only those the scenario has)
  std::vector<Setting> derived;   ///< the `set:` keys the scenario has, evaluated from the case's variables
  std::string id;  ///< "<scenario name>/<point>-<sample>", the run's folder under runs/
};

/// Every case, in the order described at the top of this header.
std::vector<Case> expand(const SweepSpec& spec);

/// The scenario file of a case: the base's resolved text with each setting (not the variables) and each derived
/// value written at its key. Throws
/// std::invalid_argument naming the key if a path does not lead to a number.
std::string case_scenario(const SweepSpec& spec, const Case& c);

/// Whether the YAML document `text` has a number at `path` ("plant.A0[3][2]"); throws std::invalid_argument for a
/// malformed path, and for a path that leads to something other than a number (a matrix, a name).
bool has_number_at(const std::string& text, const std::string& path);
/// `text` with the number at `path` replaced by `value` (shortest round-trip form) and the `derived` section
/// removed. Throws std::invalid_argument as has_number_at, or if there is no such key.
std::string set_number_at(const std::string& text, const std::string& path, double value);

}  // namespace dobcsim::sweep
