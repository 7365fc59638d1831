#pragma once
// One declaration per scenario section: each key's name, kind, unit, default, range and description, together
// with how it is read and written. Parsing (keys in declaration order, so a key may depend on those declared
// before it), writing the resolved scenario (the same order) and the key reference in docs/scenarios.md are all
// derived from it, so they cannot drift (ScenarioKeys.TheDocsHoldTheReferenceTheDeclarationsGive compares the docs).
//
//   Section<RunSettings> run("run", "...");                       // C, the context: here the run's duration T
//   run.number("bumpless_time", &RunSettings::bumpless_time, "s", "...", Bound::at_least(0), Bound::T());
//   Section<PlantSettings> plant("plant", "...");
//   plant.key("B0", {"matrix", "", "", "n × m"}, "input matrix", parse, emit).required();
//
// A key's parse runs when the key is present, its `otherwise` when it is absent (a default computed from the keys
// before it, or an error: `required()`); the section's check runs after every key, before unknown keys are refused.
#include "dobcsim/config/readers.h"
#include "yaml_out.h"

#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace dobcsim::config {

/// A bound of a number's range: a constant, or the run's duration T (the context of sections that know it).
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

/// What the reference says of a key: its kind ("number", "matrix", "section" …), unit, default and range as text.
struct KeyDoc {
  std::string kind, unit, default_text, range;
};

template <class S, class C = double>
class Section {
 public:
  using Parse = std::function<void(const ConfigNode& value, S& out, const C& ctx)>;
  using Otherwise = std::function<void(const MapReader& section, S& out, const C& ctx)>;
  using Emit = std::function<void(YAML::Emitter& e, const S& in)>;  ///< writes `key: value`, or nothing
  using Check = std::function<void(const MapReader& section, S& out, const C& ctx)>;

  Section(std::string name, std::string description) : name_(std::move(name)), description_(std::move(description)) {}

  /// A key of any kind.
  Section& key(std::string name, KeyDoc doc, std::string description, Parse parse, Emit emit) {
    Key k;
    k.name = std::move(name);
    k.doc = std::move(doc);
    k.description = std::move(description);
    k.parse = std::move(parse);
    k.emit = std::move(emit);
    keys_.push_back(std::move(k));
    return *this;
  }
  /// The last key must be given (its reference default reads "required").
  Section& required() {
    auto& k = last();
    k.doc.default_text = "required";
    k.default_of = nullptr;
    k.otherwise = [name = k.name](const MapReader& r, S&, const C&) { r.required(name); };
    return *this;
  }
  /// What happens when the last key is absent (a default computed from the keys before it, or an error).
  Section& otherwise(Otherwise o) {
    last().otherwise = std::move(o);
    return *this;
  }
  /// Rules across keys, run after every key was read.
  Section& check(Check c) {
    checks_.push_back(std::move(c));
    return *this;
  }

  // Plain keys of a field of S; their default is that of a default-constructed S.
  Section& number(std::string key, double S::*field, std::string unit, std::string description, Bound lo, Bound hi) {
    return plain(std::move(key), {"number", std::move(unit), "", lo.text() + (lo.open ? " < v ≤ " : " ≤ v ≤ ") + hi.text()},
                 std::move(description),
                 [field, lo, hi](const ConfigNode& n, S& s, const C& ctx) {
                   s.*field = as_double_in(n, bound(lo, ctx), bound(hi, ctx), lo.open);
                 },
                 [field](const S& s) { return format_double(s.*field); });
  }
  Section& integer(std::string key, std::int64_t S::*field, std::string description, std::int64_t lo, std::int64_t hi) {
    return plain(std::move(key), {"integer", "", "", std::to_string(lo) + " ≤ v ≤ " + std::to_string(hi)}, std::move(description),
                 [field, lo, hi](const ConfigNode& n, S& s, const C&) { s.*field = as_int(n, lo, hi); },
                 [field](const S& s) { return std::to_string(s.*field); });
  }
  /// An enum (or bool) written as one of `names`.
  template <class E>
  Section& choice(std::string key, E S::*field, std::vector<std::pair<std::string, E>> names, std::string description) {
    std::string range;
    for (const auto& [n, v] : names) range += (range.empty() ? "" : " \\| ") + n;
    return plain(std::move(key), {"choice", "", "", std::move(range)}, std::move(description),
                 [field, names](const ConfigNode& n, S& s, const C&) { s.*field = choose(n, names); },
                 [field, names](const S& s) { return name_of(names, s.*field); });
  }

  /// One of `names` (the error lists them).
  template <class E>
  static E choose(const ConfigNode& n, const std::vector<std::pair<std::string, E>>& names) {
    const std::string v = as_string(n);
    std::string list;
    for (const auto& [text, value] : names) {
      if (text == v) return value;
      list += (list.empty() ? "" : ", ") + text;
    }
    n.fail("value " + n.brief() + " is not one of: " + list);
  }
  template <class E>
  static std::string name_of(const std::vector<std::pair<std::string, E>>& names, E value) {
    for (const auto& [text, v] : names) {
      if (v == value) return text;
    }
    throw std::logic_error("a value without a name");
  }

  const std::string& name() const { return name_; }
  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (const auto& k : keys_) out.push_back(k.name);
    return out;
  }
  /// Reads the map `node` into `out`: each key in declaration order; unknown keys are errors naming the declared ones.
  void parse(const ConfigNode& node, S& out, const C& ctx) const {
    MapReader r(node, keys());
    for (const auto& k : keys_) {
      if (const auto* v = r.optional(k.name)) {
        k.parse(*v, out, ctx);
      } else if (k.otherwise) {
        k.otherwise(r, out, ctx);
      }
    }
    for (const auto& c : checks_) c(r, out, ctx);
    r.finish();
  }
  /// The section as a map, its keys in declaration order.
  void emit(YAML::Emitter& e, const S& s) const {
    e << YAML::BeginMap;
    for (const auto& k : keys_) k.emit(e, s);
    e << YAML::EndMap;
  }
  /// The reference: a Markdown table of key, kind, unit, default, range, description.
  std::string markdown() const {
    std::string out = "`" + name_ + "`: " + description_ + "\n\n| key | kind | unit | default | range | description |\n"
                      "|---|---|---|---|---|---|\n";
    for (const auto& k : keys_) {
      const std::string def = k.default_of ? k.default_of() : k.doc.default_text;
      out += "| `" + k.name + "` | " + k.doc.kind + " | " + k.doc.unit + " | " + def + " | " + k.doc.range + " | " +
             k.description + " |\n";
    }
    return out;
  }

 private:
  struct Key {
    std::string name, description;
    KeyDoc doc;
    Parse parse;
    Otherwise otherwise;
    Emit emit;
    std::function<std::string()> default_of;  ///< plain keys: the default of a default-constructed S
  };
  static double bound(const Bound& b, const C& ctx) {
    if (!b.duration) return b.value;
    if constexpr (std::is_same_v<C, double>) {
      return ctx;
    } else {
      throw std::logic_error("a bound of T in a section whose context is not the duration");
    }
  }
  Section& plain(std::string name, KeyDoc doc, std::string description, Parse parse, std::function<std::string(const S&)> text) {
    key(name, std::move(doc), std::move(description), std::move(parse),
        [name, text](YAML::Emitter& e, const S& s) { e << YAML::Key << name << YAML::Value << text(s); });
    last().default_of = [text] { return text(S{}); };
    return *this;
  }
  Key& last() {
    if (keys_.empty()) throw std::logic_error("no key declared yet");
    return keys_.back();
  }
  std::string name_, description_;
  std::vector<Key> keys_;
  std::vector<Check> checks_;
};

}  // namespace dobcsim::config
