#pragma once
// One declaration per key of a flat scenario section (run, metrics, plant.integrator): its name, kind, unit,
// default (that of the settings struct), range and description. Parsing, writing the resolved scenario and the
// key reference in docs/scenarios.md are all derived from it, so they cannot drift (a test compares the docs).
//
//   Section<RunSettings> run("run", "...");
//   run.number("bumpless_time", &RunSettings::bumpless_time, "s", "...", Bound::at_least(0), Bound::duration());
#include "dobcsim/config/readers.h"

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace dobcsim::config {

/// A bound of a number's range: a constant, or the run's duration T (known when the section is parsed).
struct Bound {
  double value = 0.0;
  bool open = false;      ///< strict: value < v (lower) or v < value (upper)
  bool duration = false;  ///< the bound is T, not `value`
  static Bound at_least(double v) { return {v, false, false}; }
  static Bound above(double v) { return {v, true, false}; }
  static Bound at_most(double v) { return {v, false, false}; }
  static Bound T() { return {0.0, false, true}; }
  std::string text() const { return duration ? std::string("T") : format_double(value); }
};

template <class S>
class Section {
 public:
  using Value = std::variant<double, std::int64_t, std::string>;  // as written to the resolved scenario

  Section(std::string name, std::string description) : name_(std::move(name)), description_(std::move(description)) {}

  Section& number(std::string key, double S::*field, std::string unit, std::string description, Bound lo, Bound hi) {
    Key k{key, "number", std::move(unit), std::move(description), lo.text() + (lo.open ? " < v ≤ " : " ≤ v ≤ ") + hi.text(), {}, {}};
    k.parse = [field, lo, hi](const ConfigNode& n, S& s, double T) {
      s.*field = as_double_in(n, lo.duration ? T : lo.value, hi.duration ? T : hi.value, lo.open);
    };
    k.emit = [field](const S& s) -> Value { return s.*field; };
    return add(std::move(k));
  }
  Section& integer(std::string key, std::int64_t S::*field, std::string description, std::int64_t lo, std::int64_t hi) {
    Key k{key, "integer", "", std::move(description), std::to_string(lo) + " ≤ v ≤ " + std::to_string(hi), {}, {}};
    k.parse = [field, lo, hi](const ConfigNode& n, S& s, double) { s.*field = as_int(n, lo, hi); };
    k.emit = [field](const S& s) -> Value { return s.*field; };
    return add(std::move(k));
  }
  /// An enum (or bool) written as one of `names`.
  template <class E>
  Section& choice(std::string key, E S::*field, std::vector<std::pair<std::string, E>> names, std::string description) {
    std::string range, list;
    for (const auto& [n, v] : names) {
      range += (range.empty() ? "" : " \\| ") + n;
      list += (list.empty() ? "" : ", ") + n;
    }
    Key k{key, "choice", "", std::move(description), std::move(range), {}, {}};
    k.parse = [field, names, list](const ConfigNode& n, S& s, double) {
      const std::string v = as_string(n);
      for (const auto& [text, value] : names) {
        if (text == v) {
          s.*field = value;
          return;
        }
      }
      n.fail("value " + n.brief() + " is not one of: " + list);
    };
    k.emit = [field, names](const S& s) -> Value {
      for (const auto& [text, value] : names) {
        if (value == s.*field) return text;
      }
      return std::string("?");
    };
    return add(std::move(k));
  }

  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (const auto& k : keys_) out.push_back(k.name);
    return out;
  }
  /// The keys present in `node` (a map; unknown keys are errors naming the declared ones) into `out`.
  void parse(const ConfigNode& node, S& out, double duration) const {
    MapReader r(node, keys());
    for (const auto& k : keys_) {
      if (const auto* v = r.optional(k.name)) k.parse(*v, out, duration);
    }
    r.finish();
  }
  /// Every key with its value, in declaration order (the resolved scenario lists them all).
  std::vector<std::pair<std::string, Value>> emit(const S& s) const {
    std::vector<std::pair<std::string, Value>> out;
    for (const auto& k : keys_) out.emplace_back(k.name, k.emit(s));
    return out;
  }
  /// The reference: a Markdown table of key, kind, unit, default (of a default-constructed S), range, description.
  std::string markdown() const {
    const S defaults{};
    std::string out = "`" + name_ + "`: " + description_ + "\n\n| key | kind | unit | default | range | description |\n"
                      "|---|---|---|---|---|---|\n";
    for (const auto& k : keys_) {
      const Value v = k.emit(defaults);
      std::string text;
      if (const auto* d = std::get_if<double>(&v)) text = format_double(*d);
      if (const auto* i = std::get_if<std::int64_t>(&v)) text = std::to_string(*i);
      if (const auto* c = std::get_if<std::string>(&v)) text = *c;
      out += "| `" + k.name + "` | " + k.kind + " | " + (k.unit.empty() ? "" : k.unit) + " | " + text + " | " + k.range +
             " | " + k.description + " |\n";
    }
    return out;
  }

 private:
  struct Key {
    std::string name, kind, unit, description, range;
    std::function<void(const ConfigNode&, S&, double)> parse;
    std::function<Value(const S&)> emit;
  };
  Section& add(Key k) {
    keys_.push_back(std::move(k));
    return *this;
  }
  std::string name_, description_;
  std::vector<Key> keys_;
};

}  // namespace dobcsim::config
