// Key paths into a resolved scenario ("plant.A0[3][2]": map keys joined by '.', 1-based [i] into lists) and the
// scenario file of a case.
#include "dobcsim/config/readers.h"
#include "dobcsim/sweep/spec.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>
#include <variant>

namespace dobcsim::sweep {
namespace {

using Step = std::variant<std::string, std::size_t>;  // a map key, or a 0-based list index

std::vector<Step> parse_path(const std::string& path) {
  std::vector<Step> steps;
  std::size_t i = 0;
  auto bad = [&](const std::string& why) {
    throw std::invalid_argument("key '" + path + "': " + why + " (expected e.g. plant.A0[3][2] or controllers.robust.epsilon)");
  };
  while (i < path.size()) {
    if (path[i] == '[') {
      const auto close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) bad("unclosed or empty [ ]");
      const std::string digits = path.substr(i + 1, close - i - 1);
      if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) bad("an index must be a number ≥ 1");
      const auto n = std::stoul(digits);
      if (n == 0) bad("indices are 1-based");
      steps.emplace_back(static_cast<std::size_t>(n - 1));
      i = close + 1;
      if (i < path.size() && path[i] == '.') {
        ++i;
        if (i == path.size()) bad("ends with '.'");
      }
      continue;
    }
    const auto end = path.find_first_of(".[", i);
    const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (key.empty()) bad("an empty name");
    steps.emplace_back(key);
    i = end == std::string::npos ? path.size() : end;
    if (i < path.size() && path[i] == '.') {
      ++i;
      if (i == path.size()) bad("ends with '.'");
    }
  }
  if (steps.empty()) bad("empty");
  return steps;
}

// The node at the path, or an undefined node if a step is missing. yaml-cpp's operator[] on a non-const node
// inserts, so the walk is on const views until the leaf is known to exist.
YAML::Node walk(const YAML::Node& root, const std::vector<Step>& steps) {
  YAML::Node cur = root;
  for (const auto& s : steps) {
    if (const auto* key = std::get_if<std::string>(&s)) {
      if (!cur.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
      const YAML::Node next = static_cast<const YAML::Node&>(cur)[*key];
      if (!next.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
      cur.reset(next);
    } else {
      const auto index = std::get<std::size_t>(s);
      if (!cur.IsSequence() || index >= cur.size()) return YAML::Node(YAML::NodeType::Undefined);
      const YAML::Node next = static_cast<const YAML::Node&>(cur)[index];
      cur.reset(next);
    }
  }
  return cur;
}

bool number_at(const YAML::Node& root, const std::string& path) {
  const auto leaf = walk(root, parse_path(path));
  if (!leaf.IsDefined()) return false;
  double v = 0.0;
  if (!leaf.IsScalar() || !config::parse_number(leaf.Scalar(), v)) {
    throw std::invalid_argument("key '" + path + "' is not a number (it is " +
                                (leaf.IsScalar() ? "'" + leaf.Scalar() + "'" : std::string(leaf.IsMap() ? "a map" : "a list")) +
                                "); vary its entries, e.g. " + path + "[1]");
  }
  return true;
}

void set_number(YAML::Node& root, const std::string& path, double value) {
  if (!number_at(root, path)) throw std::invalid_argument("the scenario has no key '" + path + "'");
  auto leaf = walk(root, parse_path(path));
  // Whole numbers as integers (a seed of 1000000 must not read "1e+06"), the rest in shortest round-trip form.
  const bool whole = value == std::floor(value) && std::abs(value) < 9e15;
  leaf = whole ? std::to_string(static_cast<long long>(value)) : config::format_double(value);  // writes through
}

std::string emit(const YAML::Node& root) {
  YAML::Emitter e;
  e << root;
  return std::string(e.c_str()) + "\n";
}

}  // namespace

bool has_number_at(const std::string& text, const std::string& path) { return number_at(YAML::Load(text), path); }

std::string set_number_at(const std::string& text, const std::string& path, double value) {
  YAML::Node root = YAML::Load(text);
  set_number(root, path, value);
  root.remove("derived");
  return emit(root);
}

std::string case_scenario(const SweepSpec& spec, const Case& c) {
  YAML::Node root = YAML::Load(spec.scenarios.at(c.scenario).resolved);
  for (const auto& s : c.settings) {
    if (!is_variable(s.path)) set_number(root, s.path, s.value);
  }
  for (const auto& s : c.derived) set_number(root, s.path, s.value);
  root.remove("derived");
  return "# Case " + c.id + " of sweep " + spec.name + " (" + spec.source.string() + ")\n" + emit(root);
}

}  // namespace dobcsim::sweep
