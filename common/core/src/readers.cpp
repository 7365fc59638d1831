#include "dobcsim/config/readers.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <regex>
#include <sstream>

namespace dobcsim::config {
namespace {
std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

bool plain_number(const std::string& s, double& out) {
  if (s.empty()) return false;
  const char* first = s.data();
  if (*first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

std::string shape(const Eigen::MatrixXd& m) { return std::to_string(m.rows()) + "×" + std::to_string(m.cols()); }

Eigen::MatrixXd rows_matrix(const ConfigNode& node) {
  const auto& rows = node.items();
  if (rows.empty()) node.fail("a matrix needs at least one row; write {zeros: [rows, cols]} for an empty one");
  Eigen::Index cols = -1;
  for (const auto& row : rows) {
    if (!row.is_sequence()) node.fail("a matrix is a list of rows [[a, b], [c, d]]; row " + row.path() + " is " + row.brief());
    if (cols < 0) cols = static_cast<Eigen::Index>(row.items().size());
    if (static_cast<Eigen::Index>(row.items().size()) != cols) {
      row.fail("has " + std::to_string(row.items().size()) + " entries, expected " + std::to_string(cols) +
               " like the first row");
    }
  }
  if (static_cast<Eigen::Index>(rows.size()) > kMaxDimension || cols > kMaxDimension) {
    node.fail("is " + std::to_string(rows.size()) + "×" + std::to_string(cols) + "; a matrix may have at most " +
              std::to_string(kMaxDimension) + " rows and columns");
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), cols);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < rows[r].items().size(); ++c) {
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = as_entry(rows[r].items()[c]);
    }
  }
  return m;
}
}  // namespace

bool parse_number(std::string_view text, double& out) {
  const std::string s = trim(text);
  if (plain_number(s, out)) return true;
  // YAML's spellings of non-finite numbers are numbers too (refused later, with a clear message).
  static const std::regex non_finite(R"(^([+-]?)\.(inf|Inf|INF)$|^\.(nan|NaN|NAN)$)");
  std::smatch nm;
  if (std::regex_match(s, nm, non_finite)) {
    out = nm[3].matched ? std::numeric_limits<double>::quiet_NaN() : (nm[1] == "-" ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity());
    return true;
  }
  // [coefficient[*]]pi[/divisor]
  static const std::regex pi_form(R"(^([+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)?\s*\*?\s*(-?)pi\s*(?:/\s*([0-9]+\.?[0-9]*))?$)");
  std::smatch m;
  if (!std::regex_match(s, m, pi_form)) return false;
  double coefficient = 1.0;
  if (m[1].matched && !plain_number(m[1].str(), coefficient)) return false;
  if (m[2] == "-") coefficient = -coefficient;
  double divisor = 1.0;
  if (m[3].matched && (!plain_number(m[3].str(), divisor) || divisor == 0.0)) return false;
  out = coefficient * std::numbers::pi / divisor;
  return true;
}

std::string format_double(double value) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, ec == std::errc() ? ptr : buf);
}

MapReader::MapReader(const ConfigNode& node, std::initializer_list<std::string_view> allowed) : node_(node) {
  if (!node.is_map()) node.fail("expected a map of keys, found " + node.brief());
  for (auto a : allowed) allowed_.emplace_back(a);
}

MapReader::MapReader(const ConfigNode& node, std::vector<std::string> allowed) : node_(node), allowed_(std::move(allowed)) {
  if (!node.is_map()) node.fail("expected a map of keys, found " + node.brief());
}

const ConfigNode& MapReader::required(const std::string& key) const {
  const ConfigNode* n = node_.find(key);
  if (n == nullptr) {
    throw ConfigError(node_.where(), node_.path().empty() ? key : node_.path() + "." + key, "is required but missing");
  }
  return *n;
}

const ConfigNode* MapReader::optional(const std::string& key) const { return node_.find(key); }

void MapReader::finish() const {
  for (const auto& [key, value] : node_.entries()) {
    bool known = false;
    for (const auto& a : allowed_) known = known || a == key;
    if (!known) {
      std::string list;
      for (const auto& a : allowed_) list += (list.empty() ? "" : ", ") + a;
      value.fail("unknown key '" + key + "' (expected one of: " + list + ")");
    }
  }
}

double as_double(const ConfigNode& node) {
  if (!node.is_scalar()) node.fail("expected a number, found " + node.brief());
  double v = 0.0;
  if (!parse_number(node.text(), v)) node.fail("expected a number (or a multiple of pi), found " + node.brief());
  if (!std::isfinite(v)) node.fail("value " + node.brief() + " is not finite; expected a finite number");
  return v;
}

double as_entry(const ConfigNode& node) {
  const double v = as_double(node);
  if (std::abs(v) > kMaxEntry) {
    node.fail("value " + node.brief() + " is too large for a matrix or vector entry: at most " + format_double(kMaxEntry) +
              " in magnitude (beyond, the eigenvalue, Riccati and integration arithmetic has no digits left for the "
              "other entries; rescale the units)");
  }
  return v;
}

double as_double_in(const ConfigNode& node, double lo, double hi, bool lo_open) {
  const double v = as_double(node);
  if ((lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi)) {
    std::ostringstream os;
    os << "value " << node.brief() << " is out of range; expected " << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
    node.fail(os.str());
  }
  return v;
}

std::int64_t as_int(const ConfigNode& node, std::int64_t lo, std::int64_t hi) {
  if (!node.is_scalar()) node.fail("expected an integer, found " + node.brief());
  std::int64_t v = 0;
  const std::string s = trim(node.text());
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) node.fail("expected an integer, found " + node.brief());
  if (v < lo || v > hi) {
    node.fail("value " + node.brief() + " is out of range; expected an integer in [" + std::to_string(lo) + ", " +
              std::to_string(hi) + "]");
  }
  return v;
}

bool as_bool(const ConfigNode& node) {
  const std::string s = node.is_scalar() ? trim(node.text()) : std::string();
  if (s == "true" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "no" || s == "off") return false;
  node.fail("expected true or false, found " + node.brief());
}

std::string as_string(const ConfigNode& node) {
  if (!node.is_scalar()) node.fail("expected a string, found " + node.brief());
  return node.text();
}

std::string as_choice(const ConfigNode& node, std::initializer_list<std::string_view> choices) {
  return as_choice(node, std::vector<std::string_view>(choices));
}

std::string as_choice(const ConfigNode& node, const std::vector<std::string>& choices) {
  return as_choice(node, std::vector<std::string_view>(choices.begin(), choices.end()));
}

std::string as_choice(const ConfigNode& node, const std::vector<std::string_view>& choices) {
  const std::string s = as_string(node);
  std::string list;
  for (auto c : choices) {
    if (c == s) return s;
    list += (list.empty() ? "" : ", ") + std::string(c);
  }
  node.fail("value " + node.brief() + " is not one of: " + list);
}

Eigen::MatrixXd as_matrix(const ConfigNode& node, Eigen::Index rows, Eigen::Index cols) {
  Eigen::MatrixXd m;
  if (node.is_sequence()) {
    m = rows_matrix(node);
  } else if (node.is_map()) {
    if (node.entries().size() != 1) {
      node.fail("a matrix shorthand has exactly one key: identity, zeros, diag or transpose");
    }
    const auto& [key, value] = node.entries().front();
    if (key == "identity") {
      const auto n = as_int(value, 0, kMaxDimension);
      m = Eigen::MatrixXd::Identity(n, n);
    } else if (key == "zeros") {
      if (!value.is_sequence() || value.items().size() != 2) value.fail("expected [rows, cols], found " + value.brief());
      m = Eigen::MatrixXd::Zero(as_int(value.items()[0], 0, kMaxDimension), as_int(value.items()[1], 0, kMaxDimension));
    } else if (key == "diag") {
      m = as_vector(value).asDiagonal();
    } else if (key == "transpose") {
      m = as_matrix(value).transpose();
    } else {
      value.fail("unknown matrix shorthand '" + key + "' (expected identity, zeros, diag or transpose)");
    }
  } else {
    node.fail("expected a matrix (a list of rows [[a, b], [c, d]]), found " + node.brief());
  }
  if ((rows >= 0 && m.rows() != rows) || (cols >= 0 && m.cols() != cols)) {
    node.fail("is " + shape(m) + ", expected " + (rows >= 0 ? std::to_string(rows) : std::string("any")) + "×" +
              (cols >= 0 ? std::to_string(cols) : std::string("any")));
  }
  return m;
}

Eigen::VectorXd as_vector(const ConfigNode& node, Eigen::Index size) {
  Eigen::VectorXd v;
  if (node.is_sequence()) {
    if (static_cast<Eigen::Index>(node.items().size()) > kMaxDimension) {
      node.fail("has " + std::to_string(node.items().size()) + " entries; a vector may have at most " +
                std::to_string(kMaxDimension));
    }
    v.resize(static_cast<Eigen::Index>(node.items().size()));
    for (std::size_t i = 0; i < node.items().size(); ++i) {
      const auto& item = node.items()[i];
      if (!item.is_scalar()) item.fail("a vector is a flat list of numbers [a, b, c]; found " + item.brief());
      v[static_cast<Eigen::Index>(i)] = as_entry(item);
    }
  } else if (node.is_map() && node.entries().size() == 1 && node.entries().front().first == "zeros") {
    v = Eigen::VectorXd::Zero(as_int(node.entries().front().second, 0, kMaxDimension));
  } else {
    node.fail("expected a vector (a list of numbers [a, b, c]), found " + node.brief());
  }
  if (size >= 0 && v.size() != size) {
    node.fail("has " + std::to_string(v.size()) + " entries, expected " + std::to_string(size));
  }
  return v;
}

void require_shape(const ConfigNode& node, const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols,
                   const std::string& why) {
  if (m.rows() != rows || m.cols() != cols) {
    node.fail("is " + shape(m) + ", expected " + std::to_string(rows) + "×" + std::to_string(cols) + " (" + why + ")");
  }
}

}  // namespace dobcsim::config
