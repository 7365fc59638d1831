#include "dobcsim/config/params.h"

#include "dobcsim/config/readers.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dobcsim::config {

std::string param_kind_text(const ParamSpec& p) {
  switch (p.kind) {
    case ParamKind::Number: return "number";
    case ParamKind::Integer: return "integer";
    case ParamKind::Bool: return "true/false";
    case ParamKind::String: return "text";
    case ParamKind::Choice: return "choice";
    case ParamKind::Vector: return "vector" + (p.rows.empty() ? std::string() : " (" + p.rows + ")");
    case ParamKind::Matrix:
      return "matrix" + (p.rows.empty() && p.cols.empty() ? std::string()
                                                          : " (" + (p.rows.empty() ? "any" : p.rows) + " × " +
                                                                (p.cols.empty() ? "any" : p.cols) + ")");
  }
  return "?";
}

std::string param_range_text(const ParamSpec& p) {
  if (p.kind == ParamKind::Choice) {
    std::string out;
    for (const auto& c : p.choices) out += (out.empty() ? "" : " | ") + c;
    return out;
  }
  if (p.kind != ParamKind::Number && p.kind != ParamKind::Integer) return "";
  const bool lo = std::isfinite(p.min), hi = std::isfinite(p.max);
  if (!lo && !hi) return "";
  std::string out = lo ? format_double(p.min) + (p.min_open ? " < " : " ≤ ") : std::string();
  out += "value";
  if (hi) out += " ≤ " + format_double(p.max);
  return out;
}

std::string param_default_text(const ParamSpec& p) {
  if (!p.default_text) return "required";
  switch (p.fill) {
    case ParamFill::Zeros: return "0";
    case ParamFill::Identity: return "identity";
    case ParamFill::Empty: break;
  }
  return *p.default_text;
}

namespace {
// The terms of a shape: "n+q" → {n, q}; "" → {} (any).
std::vector<std::string> shape_terms(const std::string& shape) {
  std::vector<std::string> out;
  std::size_t from = 0;
  while (!shape.empty() && from <= shape.size()) {
    const auto plus = shape.find('+', from);
    out.push_back(shape.substr(from, plus == std::string::npos ? std::string::npos : plus - from));
    if (plus == std::string::npos) break;
    from = plus + 1;
  }
  return out;
}

// A shape: "" (any) → −1; otherwise the sum of its terms, each a number or one of n, m, p, q.
Eigen::Index dimension(const std::string& shape, const LoopSizes& s) {
  if (shape.empty()) return -1;
  Eigen::Index total = 0;
  for (const auto& word : shape_terms(shape)) {
    total += word == "n" ? s.n : word == "m" ? s.m : word == "p" ? s.p : word == "q" ? s.q
                                                                    : static_cast<Eigen::Index>(std::stoll(word));
  }
  return total;
}

void check_shape_word(const std::string& shape, const std::string& param) {
  for (const auto& word : shape_terms(shape)) {
    if (word == "n" || word == "m" || word == "p" || word == "q") continue;
    bool digits = !word.empty();
    for (char c : word) digits = digits && c >= '0' && c <= '9';
    if (!digits) {
      throw std::invalid_argument("parameter '" + param + "': shape '" + shape +
                                  "' is not a size (a number, n, m, p or q, or a sum of them)");
    }
  }
}

ParamSpec spec(std::string name, ParamKind kind, std::string unit, std::string description) {
  ParamSpec p;
  p.name = std::move(name);
  p.kind = kind;
  p.unit = std::move(unit);
  p.description = std::move(description);
  return p;
}

// The declared default, as if written in a scenario (a document is a map, so it is parsed as {value: TEXT}).
ConfigNode parse_default(const ParamSpec& p) {
  const auto doc = ConfigNode::parse("value: " + *p.default_text, "<default of " + p.name + ">");
  return *doc.find("value");
}
}  // namespace

ParamSchema& ParamSchema::add(ParamSpec spec) {
  for (const auto& s : specs_) {
    if (s.name == spec.name) throw std::invalid_argument("parameter '" + spec.name + "' is declared twice");
  }
  check_shape_word(spec.rows, spec.name);
  check_shape_word(spec.cols, spec.name);
  specs_.push_back(std::move(spec));
  return *this;
}

ParamSchema& ParamSchema::number(std::string name, std::string unit, std::string description, Range range,
                                 std::optional<double> default_value) {
  auto p = spec(std::move(name), ParamKind::Number, std::move(unit), std::move(description));
  if (default_value) p.default_text = format_double(*default_value);
  p.min = range.min;
  p.max = range.max;
  p.min_open = range.min_open;
  return add(std::move(p));
}

ParamSchema& ParamSchema::integer(std::string name, std::string description, Range range,
                                  std::optional<std::int64_t> default_value) {
  auto p = spec(std::move(name), ParamKind::Integer, "1", std::move(description));
  if (default_value) p.default_text = std::to_string(*default_value);
  p.min = range.min;
  p.max = range.max;
  p.min_open = range.min_open;
  return add(std::move(p));
}

ParamSchema& ParamSchema::boolean(std::string name, std::string description, std::optional<bool> default_value) {
  auto p = spec(std::move(name), ParamKind::Bool, "", std::move(description));
  if (default_value) p.default_text = *default_value ? "true" : "false";
  return add(std::move(p));
}

ParamSchema& ParamSchema::string(std::string name, std::string description, std::optional<std::string> default_value) {
  auto p = spec(std::move(name), ParamKind::String, "", std::move(description));
  if (default_value) p.default_text = "'" + *default_value + "'";
  return add(std::move(p));
}

ParamSchema& ParamSchema::choice(std::string name, std::vector<std::string> choices, std::string description,
                                 std::optional<std::string> default_value) {
  auto p = spec(std::move(name), ParamKind::Choice, "", std::move(description));
  p.choices = std::move(choices);
  if (default_value) {
    if (std::find(p.choices.begin(), p.choices.end(), *default_value) == p.choices.end()) {
      throw std::invalid_argument("parameter '" + p.name + "': its default '" + *default_value + "' is not one of its choices");
    }
    p.default_text = *default_value;
  }
  return add(std::move(p));
}

ParamSchema& ParamSchema::vector(std::string name, std::string size, std::string unit, std::string description,
                                 bool required, ParamFill fill) {
  auto p = spec(std::move(name), ParamKind::Vector, std::move(unit), std::move(description));
  p.rows = std::move(size);
  if (!required) p.default_text = "{zeros: 0}";
  p.fill = required ? ParamFill::Empty : fill;
  if (p.fill == ParamFill::Identity) throw std::invalid_argument("parameter '" + p.name + "': a vector has no identity");
  return add(std::move(p));
}

ParamSchema& ParamSchema::matrix(std::string name, std::string rows, std::string cols, std::string unit,
                                 std::string description, bool required, ParamFill fill) {
  auto p = spec(std::move(name), ParamKind::Matrix, std::move(unit), std::move(description));
  p.rows = std::move(rows);
  p.cols = std::move(cols);
  if (!required) p.default_text = "{zeros: [0, 0]}";
  p.fill = required ? ParamFill::Empty : fill;
  return add(std::move(p));
}

const ParamSpec* ParamSchema::find(const std::string& name) const {
  for (const auto& p : specs_) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

std::string ParamSchema::markdown() const {
  std::ostringstream os;
  os << "| key | kind | unit | default | range | description |\n|---|---|---|---|---|---|\n";
  for (const auto& p : specs_) {
    const auto dflt = param_default_text(p);
    os << "| `" << p.name << "` | " << param_kind_text(p) << " | " << p.unit << " | "
       << (p.default_text ? "`" + dflt + "`" : dflt) << " | "
       << param_range_text(p) << " | " << p.description << " |\n";
  }
  return os.str();
}

Params Params::parse(const ConfigNode* node, const ParamSchema& schema, const LoopSizes& sizes,
                     const SourceLocation& owner) {
  ConfigNode empty = ConfigNode::parse("{}", owner.file ? *owner.file : std::string("<scenario>"));
  if (node == nullptr || node->is_null()) node = &empty;
  if (!node->is_map()) node->fail("params must be a map of the component's parameters, found " + node->brief());
  std::vector<std::string> names;
  for (const auto& p : schema.specs()) names.push_back(p.name);
  for (const auto& [key, value] : node->entries()) {
    bool known = false;
    for (const auto& n : names) known = known || n == key;
    if (!known) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      value.fail("unknown parameter '" + key + "' (this component declares: " + (list.empty() ? "none" : list) + ")");
    }
  }
  Params out;
  for (const auto& p : schema.specs()) out.read(p, node->find(p.name), *node, sizes);
  return out;
}

void Params::read(const ParamSpec& p, const ConfigNode* given, const ConfigNode& owner, const LoopSizes& sizes) {
  std::optional<ConfigNode> fallback;
  const bool absent = given == nullptr;
  if (absent) {
    if (!p.default_text) owner.fail("missing parameter '" + p.name + "' (" + param_kind_text(p) + ": " + p.description + ")");
    if (p.fill != ParamFill::Empty) {  // zeros or the identity of its declared shape
      const auto rows = dimension(p.rows, sizes);
      if (p.kind == ParamKind::Vector) {
        vectors_[p.name] = Eigen::VectorXd::Zero(rows);
      } else {
        const auto cols = dimension(p.cols, sizes);
        matrices_[p.name] = p.fill == ParamFill::Zeros ? Eigen::MatrixXd(Eigen::MatrixXd::Zero(rows, cols))
                                                         : Eigen::MatrixXd(Eigen::MatrixXd::Identity(rows, cols));
      }
      return;
    }
    fallback = parse_default(p);
    given = &*fallback;
  }
  const ConfigNode& v = *given;
  switch (p.kind) {
    case ParamKind::Number: {
      const double x = as_double(v);
      if (x < p.min || x > p.max || (p.min_open && x == p.min)) {
        v.fail("parameter '" + p.name + "' = " + format_double(x) + " is out of range: expected " + param_range_text(p));
      }
      numbers_[p.name] = x;
      break;
    }
    case ParamKind::Integer: {
      const auto lo = std::isfinite(p.min) ? static_cast<std::int64_t>(std::ceil(p.min + (p.min_open ? 0.5 : 0.0)))
                                           : std::numeric_limits<std::int64_t>::min();
      const auto hi = std::isfinite(p.max) ? static_cast<std::int64_t>(std::floor(p.max)) : std::numeric_limits<std::int64_t>::max();
      integers_[p.name] = as_int(v, lo, hi);
      break;
    }
    case ParamKind::Bool: integers_[p.name] = as_bool(v) ? 1 : 0; break;
    case ParamKind::String: strings_[p.name] = as_string(v); break;
    case ParamKind::Choice: strings_[p.name] = as_choice(v, p.choices); break;
    case ParamKind::Vector: vectors_[p.name] = as_vector(v, absent ? -1 : dimension(p.rows, sizes)); break;
    case ParamKind::Matrix:
      matrices_[p.name] = as_matrix(v, absent ? -1 : dimension(p.rows, sizes), absent ? -1 : dimension(p.cols, sizes));
      break;
  }
}

void Params::set(const std::string& name, Eigen::MatrixXd value) { matrices_[name] = std::move(value); }

namespace {
template <class Map>
const auto& lookup(const Map& m, const std::string& name, const char* kind) {
  const auto it = m.find(name);
  if (it == m.end()) throw std::out_of_range(std::string("no ") + kind + " parameter '" + name + "' was declared");
  return it->second;
}
}  // namespace

double Params::number(const std::string& name) const { return lookup(numbers_, name, "number"); }
std::int64_t Params::integer(const std::string& name) const { return lookup(integers_, name, "integer"); }
bool Params::boolean(const std::string& name) const { return lookup(integers_, name, "boolean") != 0; }
const std::string& Params::string(const std::string& name) const { return lookup(strings_, name, "text"); }
const Eigen::VectorXd& Params::vector(const std::string& name) const { return lookup(vectors_, name, "vector"); }
const Eigen::MatrixXd& Params::matrix(const std::string& name) const { return lookup(matrices_, name, "matrix"); }
bool Params::has(const std::string& name) const {
  if (const auto it = matrices_.find(name); it != matrices_.end()) return it->second.size() > 0;
  if (const auto it = vectors_.find(name); it != vectors_.end()) return it->second.size() > 0;
  return numbers_.count(name) != 0 || integers_.count(name) != 0 || strings_.count(name) != 0;
}

}  // namespace dobcsim::config
