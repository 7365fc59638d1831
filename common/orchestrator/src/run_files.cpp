#include "dobcsim/orchestrator/run_files.h"

#include "dobcsim/record/atomic_file.h"
#include "dobcsim/record/step_timing.h"
#include "dobcsim/services/service_factory.h"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace dobcsim::services {
namespace fs = std::filesystem;

const fs::path& remove_earlier_outputs(const fs::path& dir) {
  for (const char* f : {"metrics.json", "metrics.partial.json", "network.csv", "run.json", "timing.json"}) {
    std::error_code ec;
    fs::remove(dir / f, ec);
    if (ec) throw record::FileWriteError(dir / f, "remove the earlier", ec.value());
  }
  std::error_code ec;
  fs::remove_all(record::timing_folder(dir), ec);  // an earlier run's components' files
  if (ec) throw record::FileWriteError(record::timing_folder(dir), "remove the earlier", ec.value());
  return dir;
}

void merge_timing(const config::Scenario& s, const std::set<std::string>& launched, const fs::path& out_dir,
                  std::vector<fs::path>& files) {
  const fs::path folder = record::timing_folder(out_dir);
  std::vector<record::TimingSummary> figures;
  std::vector<std::string> absent;  // launched, no figures
  bool all_read = true;
  for (const auto& c : plan_components(s)) {
    if (launched.count(c.name) == 0) continue;
    const fs::path file = record::timing_file(folder, c.name);
    std::error_code ec;
    if (!fs::exists(file, ec)) {
      absent.push_back(c.name);
      continue;
    }
    try {
      std::ifstream in(file, std::ios::binary);
      std::stringstream text;
      text << in.rdbuf();
      figures.push_back(record::parse_timing_component(text.str()));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "[%s] timing: %s: %s\n", s.name.c_str(), file.c_str(), e.what());
      absent.push_back(c.name);
      all_read = false;
    }
  }
  try {
    record::write_file_atomic(out_dir / "timing.json", record::timing_json(figures, absent));
    files.push_back(out_dir / "timing.json");
  } catch (const record::FileWriteError& e) {
    std::fprintf(stderr, "[%s] could not write the timing: %s\n", s.name.c_str(), e.what());
    return;
  }
  if (all_read) {
    std::error_code ec;
    fs::remove_all(folder, ec);
  }
  std::string line;  // said even without the progress line: it was asked for
  char buf[200];
  for (const auto& f : figures) {
    std::snprintf(buf, sizeof buf, "%s%s %.3g µs (p99 %.3g µs)", line.empty() ? "" : "; ", f.name.c_str(), f.mean * 1e6, f.p99 * 1e6);
    line += buf;
  }
  for (const auto& m : absent) line += (line.empty() ? "" : "; ") + m + " (no figures)";
  std::fprintf(stderr, "[%s] compute per step (timing.json): %s\n", s.name.c_str(), line.c_str());
}

}  // namespace dobcsim::services
