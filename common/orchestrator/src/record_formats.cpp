#include "dobcsim/orchestrator/record_formats.h"

#include "dobcsim/config/readers.h"
#include "dobcsim/formats/mat.h"
#include "dobcsim/formats/mcap.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dobcsim::orchestrator {
namespace fs = std::filesystem;

std::vector<RecordFormat> parse_record_formats(const std::string& list) {
  std::vector<RecordFormat> out{RecordFormat::Csv};
  if (list.empty()) throw std::invalid_argument("--record '': expected a list of csv, mcap, mat (e.g. csv,mcap,mat)");
  std::stringstream in(list);
  std::vector<std::string> seen;
  for (std::string item; std::getline(in, item, ',');) {
    if (std::find(seen.begin(), seen.end(), item) != seen.end()) {
      throw std::invalid_argument("--record '" + list + "': '" + item + "' is named twice");
    }
    seen.push_back(item);
    bool known = false;
    for (const auto& [f, name] : config::kRecordFormatNames) {
      if (name != item) continue;
      known = true;
      if (f != RecordFormat::Csv) out.push_back(f);
    }
    if (!known) throw std::invalid_argument("--record '" + list + "': '" + item + "' is not a format (expected csv, mcap or mat)");
  }
  if (list.back() == ',') throw std::invalid_argument("--record '" + list + "': ends with ','");
  return out;
}

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

formats::RecordingMeta meta_of(const config::Scenario& s, const fs::path& dir) {
  formats::RecordingMeta meta;
  meta.scenario_name = s.name;
  meta.step_seconds = s.time.step;
  meta.metadata = {{"scenario", s.name},
                   {"description", s.description},
                   {"step", config::format_double(s.time.step)},
                   {"steps", std::to_string(s.time.steps)}};
  if (s.plant.fmu) meta.metadata.emplace("plant.fmu", fs::path(s.plant.fmu->path).filename().string());
  // Units of the scenario's signals, as run.json states them: {"x1": {"name": "u", "unit": "ft/s"}, …}.
  std::ifstream run(dir / "run.json");
  if (run) {
    const auto j = nlohmann::json::parse(run, nullptr, false);
    if (!j.is_discarded() && j.contains("signals") && j["signals"].is_object()) {
      for (const auto& [column, signal] : j["signals"].items()) {
        if (signal.is_object() && signal.contains("unit") && signal["unit"].is_string() && !signal["unit"].get<std::string>().empty()) {
          meta.units[column] = signal["unit"].get<std::string>();
        }
      }
    }
  }
  if (fs::exists(dir / "scenario.yaml")) meta.attachments.emplace_back("scenario.yaml", slurp(dir / "scenario.yaml"));
  return meta;
}
}  // namespace

std::vector<fs::path> write_recording_formats(const config::Scenario& scenario, const fs::path& dir,
                                              const std::vector<RecordFormat>& formats) {
  std::vector<fs::path> written;
  const bool any = std::any_of(formats.begin(), formats.end(), [](RecordFormat f) { return f != RecordFormat::Csv; });
  if (!any) return written;
  const auto csv = dir / "recording.csv";
  const auto meta = meta_of(scenario, dir);
  for (const auto f : formats) {
    if (f == RecordFormat::Mcap) {
      formats::write_mcap(csv, meta, dir / "recording.mcap");
      written.push_back(dir / "recording.mcap");
    } else if (f == RecordFormat::Mat) {
      formats::write_mat(csv, meta, dir / "recording.mat");
      written.push_back(dir / "recording.mat");
    }
  }
  return written;
}

}  // namespace dobcsim::orchestrator
