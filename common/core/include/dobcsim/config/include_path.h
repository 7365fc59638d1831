#pragma once
// Where a scenario's relative `include:` entries are looked for (docs/scenarios.md, "Includes and the search path").
//
// A relative include is looked for first in the folder of the file that says it (always; so an include that was
// found there before a search path existed is found there still), then in each folder of an IncludePath, in order;
// the first folder that has it wins. An absolute include is read as it is. Only includes are searched: every other
// file a scenario names (plant.fmu.path, a component's path, python:FILE.py) stays relative to the file that names
// it.
//
// An executable builds its IncludePath once, with IncludePath::standard (its --include-path options, $DOBCSIM_PATH,
// the default folder), and passes it to the loader (ConfigNode::load_file, config::load_scenario); nothing reads it
// from a global. An empty IncludePath searches the including file's folder only.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dobcsim::config {

/// One folder of the search path and where it came from, for error messages.
struct IncludeDir {
  std::filesystem::path dir;  ///< absolute, lexically normal
  std::string origin;         ///< e.g. "--include-path", "$DOBCSIM_PATH", "the installed scenarios"
};

struct IncludePath {
  std::vector<IncludeDir> dirs;  ///< searched in order, after the including file's folder

  /// `option_dirs` (--include-path, in order), then the entries of `env_value` (the text of $DOBCSIM_PATH,
  /// colon-separated; empty entries are skipped), then `fallback` if given. Relative folders are made absolute
  /// against the current folder; a folder already listed is not listed again. Folders need not exist.
  static IncludePath from(const std::vector<std::string>& option_dirs, std::string_view env_value,
                          const std::optional<IncludeDir>& fallback);
  /// What every dobcsim executable that loads scenarios uses: from(option_dirs, $DOBCSIM_PATH, default_scenario_dir()).
  static IncludePath standard(const std::vector<std::string>& option_dirs);

  /// The folders as command-line options, "--include-path", DIR, ... (the runner passes its search path on to a
  /// component's --check, which loads the same scenario file).
  std::vector<std::string> as_arguments() const;
};

/// The default last folder of the search path, for the running executable (/proc/self/exe):
///  * <its folder>/../share/dobcsim/scenarios, if that is a folder: an installed dobcsim, wherever its prefix was
///    moved to ("the installed scenarios");
///  * else, if it is an executable of the build tree this library was built in (its bin folder), the source tree's
///    scenarios/ ("the source tree's scenarios");
///  * else none (e.g. a user's component in a folder of its own).
std::optional<IncludeDir> default_scenario_dir();

/// The --help text of --include-path, the same in every executable.
inline constexpr const char* kIncludePathHelp =
    "Folder to look in for a scenario's relative include: files when the including file's folder does not have "
    "them, before $DOBCSIM_PATH (colon-separated) and the installed share/dobcsim/scenarios; repeatable";

}  // namespace dobcsim::config
