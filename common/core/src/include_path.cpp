#include "dobcsim/config/include_path.h"

#include <algorithm>
#include <cstdlib>
#include <system_error>

namespace dobcsim::config {
namespace fs = std::filesystem;

namespace {
// `dir` absolute and lexically normal, without a trailing '/' (so "/a/b/" and "/a/b" are one folder).
fs::path normal_dir(const fs::path& dir) {
  fs::path p = fs::absolute(dir).lexically_normal();
  if (!p.has_filename() && p.has_parent_path() && p != p.root_path()) p = p.parent_path();
  return p;
}

void add(IncludePath& path, const fs::path& dir, const std::string& origin) {
  const fs::path d = normal_dir(dir);
  for (const auto& have : path.dirs) {
    if (have.dir == d) return;
  }
  path.dirs.push_back({d, origin});
}
}  // namespace

IncludePath IncludePath::from(const std::vector<std::string>& option_dirs, std::string_view env_value,
                              const std::optional<IncludeDir>& fallback) {
  IncludePath path;
  for (const auto& d : option_dirs) {
    if (!d.empty()) add(path, d, "--include-path");
  }
  for (std::size_t start = 0; start <= env_value.size();) {
    const std::size_t colon = std::min(env_value.find(':', start), env_value.size());
    if (colon > start) add(path, std::string(env_value.substr(start, colon - start)), "$DOBCSIM_PATH");
    start = colon + 1;
  }
  if (fallback) add(path, fallback->dir, fallback->origin);
  return path;
}

IncludePath IncludePath::standard(const std::vector<std::string>& option_dirs) {
  const char* env = std::getenv("DOBCSIM_PATH");
  return from(option_dirs, env != nullptr ? env : "", default_scenario_dir());
}

std::vector<std::string> IncludePath::as_arguments() const {
  std::vector<std::string> args;
  for (const auto& d : dirs) args.insert(args.end(), {"--include-path", d.dir.string()});
  return args;
}

std::optional<IncludeDir> default_scenario_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return std::nullopt;
  const fs::path installed = (exe.parent_path() / ".." / "share" / "dobcsim" / "scenarios").lexically_normal();
  if (fs::is_directory(installed, ec)) return IncludeDir{installed, "the installed scenarios"};
#if defined(DOBCSIM_BUILD_BIN_DIR) && defined(DOBCSIM_SOURCE_SCENARIO_DIR)
  // Run from the build tree (no share/ beside it): the scenarios of the source tree it was built from.
  std::error_code bin_ec, exe_ec;
  const fs::path bin = fs::weakly_canonical(DOBCSIM_BUILD_BIN_DIR, bin_ec);
  const fs::path here = fs::weakly_canonical(exe.parent_path(), exe_ec);
  if (!bin_ec && !exe_ec && here == bin && fs::is_directory(DOBCSIM_SOURCE_SCENARIO_DIR, ec)) {
    return IncludeDir{normal_dir(DOBCSIM_SOURCE_SCENARIO_DIR), "the source tree's scenarios"};
  }
#endif
  return std::nullopt;
}

}  // namespace dobcsim::config
