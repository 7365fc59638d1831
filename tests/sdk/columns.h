#pragma once
// The columns of a recording.csv, by name, as text (an empty cell stays empty).
#include "../system/subprocess.h"

#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace dobcsim::testing {

inline std::map<std::string, std::vector<std::string>> columns(const std::filesystem::path& csv) {
  std::istringstream in(read_file(csv));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string n; std::getline(header, n, ',');) names.push_back(n);
  std::map<std::string, std::vector<std::string>> out;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::size_t i = 0;
    std::string v;
    for (; i < names.size() && std::getline(row, v, ','); ++i) out[names[i]].push_back(v);
    for (; i < names.size(); ++i) out[names[i]].push_back("");  // trailing empty cells
  }
  return out;
}

}  // namespace dobcsim::testing
