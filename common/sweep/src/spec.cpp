#include "dobcsim/sweep/spec.h"

#include "dobcsim/config/readers.h"
#include "dobcsim/config/scenario.h"
#include "dobcsim/util/counter_random.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace dobcsim::sweep {
namespace fs = std::filesystem;
using config::ConfigNode;
using config::MapReader;

namespace {

// The k-th uniform number in (0, 1) of draw (seed, sample, key): 53 random bits, never 0 (for the logarithm).
double unit(std::uint64_t seed, std::uint64_t sample, std::uint64_t key, std::uint64_t k) {
  return util::open_unit(util::draw_bits(seed, {sample, key, k}));
}

Distribution parse_distribution(const ConfigNode& node) {
  constexpr const char* kExpected = "expected one of {uniform: [lo, hi]}, {normal: [mean, std]}, {integers: [lo, hi]}, {choice: [v, ...]}";
  if (!node.is_map() || node.entries().size() != 1) node.fail(kExpected);
  const auto& [kind, args] = node.entries().front();
  Distribution d;
  if (kind != "choice" && kind != "uniform" && kind != "normal" && kind != "integers") {
    node.fail("unknown distribution '" + kind + "' (" + kExpected + ")");
  }
  if (kind == "choice") {
    d.kind = Distribution::Kind::Choice;
    if (!args.is_sequence() || args.items().empty()) args.fail("expected a non-empty list of numbers");
    for (const auto& v : args.items()) d.choices.push_back(config::as_double(v));
    return d;
  }
  if (!args.is_sequence() || args.items().size() != 2) args.fail("expected two numbers [a, b] for " + kind);
  d.a = config::as_double(args.items()[0]);
  d.b = config::as_double(args.items()[1]);
  if (kind == "uniform") {
    d.kind = Distribution::Kind::Uniform;
    if (!(d.a <= d.b)) args.fail("uniform needs lo ≤ hi");
  } else if (kind == "normal") {
    d.kind = Distribution::Kind::Normal;
    if (!(d.b >= 0.0)) args.fail("normal needs a standard deviation ≥ 0");
  } else {
    d.kind = Distribution::Kind::Integers;
    if (d.a != std::floor(d.a) || d.b != std::floor(d.b) || !(d.a <= d.b) || std::abs(d.a) > 9e15 || std::abs(d.b) > 9e15) {
      args.fail("integers needs whole numbers lo ≤ hi (|·| ≤ 9e15)");
    }
  }
  return d;
}

std::string strip_derived(const config::Scenario& s) {
  std::ostringstream out;
  config::write_scenario(s, out);
  YAML::Node root = YAML::Load(out.str());
  root.remove("derived");
  YAML::Emitter e;
  e << root;
  return std::string(e.c_str()) + "\n";
}

// FNV-1a of a key's path: a key's draws do not change when other keys are added to the sweep.
std::uint64_t key_id(const std::string& path) { return util::fnv1a(path); }

}  // namespace

double Distribution::draw(std::uint64_t seed, std::uint64_t sample, std::uint64_t key) const {
  const double u = unit(seed, sample, key, 0);
  switch (kind) {
    case Kind::Uniform: return a + (b - a) * u;
    case Kind::Normal: {  // Box–Muller
      const double v = unit(seed, sample, key, 1);
      return a + b * std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * v);
    }
    case Kind::Integers: return std::min(b, a + std::floor(u * (b - a + 1.0)));
    case Kind::Choice: return choices[std::min<std::size_t>(choices.size() - 1, static_cast<std::size_t>(u * static_cast<double>(choices.size())))];
  }
  return 0.0;
}

bool is_variable(const std::string& key) {
  if (key.empty() || std::isdigit(static_cast<unsigned char>(key[0]))) return false;
  for (char c : key) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  }
  return true;
}

std::string SweepSpec::unit_of(const std::string& key) const {
  for (const auto& [k, u] : units) {
    if (k == key) return u;
  }
  return "";
}

std::uint64_t SweepSpec::cases_per_scenario() const {
  std::uint64_t n = samples;
  for (const auto& g : grid) n *= g.grid.size();
  return n;
}


SweepSpec load_sweep(const fs::path& path, const config::IncludePath& include_path) {
  const auto root = ConfigNode::load_file(path.string());
  if (!root.is_map()) root.fail("a sweep file is a map (name, scenarios, seed, mode, grid, sample, set, units)");
  MapReader r(root, {"name", "scenarios", "seed", "mode", "grid", "sample", "set", "units"});
  SweepSpec spec;
  spec.source = fs::absolute(path).lexically_normal();
  spec.name = r.has("name") ? config::as_string(r.required("name")) : path.stem().string();
  if (spec.name.empty() || spec.name.find_first_of("/ \t*?[]") != std::string::npos) {
    (r.has("name") ? r.required("name") : root).fail("a sweep name must be non-empty without '/', blanks or * ? [ ]");
  }
  const auto& list = r.required("scenarios");
  if (!list.is_sequence() || list.items().empty()) list.fail("expected a non-empty list of scenario files");
  std::set<std::string> names;
  for (const auto& item : list.items()) {
    const fs::path file = fs::absolute(spec.source.parent_path() / config::as_string(item)).lexically_normal();
    config::Scenario s;
    try {
      s = config::load_scenario(file.string(), include_path);
    } catch (const config::ConfigError&) {
      throw;
    } catch (const std::exception& e) {
      item.fail("cannot load scenario " + file.string() + ": " + e.what());
    }
    if (!names.insert(s.name).second) item.fail("two scenarios of the sweep are named '" + s.name + "'");
    spec.scenarios.push_back({file, s.name, strip_derived(s)});
  }
  if (const auto* seed = r.optional("seed")) spec.seed = static_cast<std::uint64_t>(config::as_int(*seed, 0, std::numeric_limits<std::int64_t>::max()));
  if (const auto* mode = r.optional("mode")) {
    spec.mode = config::as_choice(*mode, {"in-process", "distributed"}) == "in-process" ? RunMode::InProcess : RunMode::Distributed;
  }
  std::set<std::string> seen;
  std::vector<std::pair<std::string, const ConfigNode*>> variables;  // declared, with where
  auto check_key = [&](const std::string& key, const ConfigNode& at) {
    if (!seen.insert(key).second) at.fail("key '" + key + "' is varied twice");
    if (is_variable(key)) {  // the sweep's own: `set:` writes it into the scenario
      variables.emplace_back(key, &at);
      return;
    }
    bool anywhere = false;
    for (const auto& b : spec.scenarios) {
      try {
        anywhere = has_number_at(b.resolved, key) || anywhere;
      } catch (const std::invalid_argument& e) {
        at.fail(std::string(e.what()) + " in scenario '" + b.name + "'");
      }
    }
    if (!anywhere) at.fail("no scenario of the sweep has a number at '" + key + "' (keys are paths into the resolved scenario, e.g. plant.A0[3][2])");
  };
  if (const auto* grid = r.optional("grid")) {
    if (!grid->is_map()) grid->fail("expected a map of key: [values]");
    for (const auto& [key, values] : grid->entries()) {
      check_key(key, values);
      VariedKey k{key, values.where(), {}, std::nullopt};
      if (!values.is_sequence() || values.items().empty()) values.fail("expected a non-empty list of values");
      for (const auto& v : values.items()) k.grid.push_back(config::as_double(v));
      spec.grid.push_back(std::move(k));
    }
  }
  if (const auto* sample = r.optional("sample")) {
    MapReader sr(*sample, {"count", "keys"});
    spec.samples = static_cast<std::uint64_t>(config::as_int(sr.required("count"), 1, static_cast<std::int64_t>(kMaxCases)));
    const auto& keys = sr.required("keys");
    if (!keys.is_map() || keys.entries().empty()) keys.fail("expected a map of key: distribution");
    for (const auto& [key, dist] : keys.entries()) {
      check_key(key, dist);
      spec.sampled.push_back({key, dist.where(), {}, parse_distribution(dist)});
    }
    sr.finish();
  }
  if (const auto* set = r.optional("set")) {
    if (!set->is_map() || set->entries().empty()) set->fail("expected a map of key: expression of the sweep's variables");
    std::string declared;
    for (const auto& [name, at] : variables) declared += (declared.empty() ? "" : ", ") + name;
    for (const auto& [key, text] : set->entries()) {
      if (is_variable(key)) text.fail("'" + key + "' is not a scenario key (a path such as disturbance.W[1][2])");
      if (seen.count(key) != 0) text.fail("key '" + key + "' is both varied and set");
      check_key(key, text);
      if (!text.is_scalar()) text.fail("expected an expression, e.g. -omega or 2*pi*f");
      SetKey k{key, text.where(), {}};
      try {
        k.expression = Expression::parse(config::as_string(text));
      } catch (const std::invalid_argument& e) {
        text.fail(std::string("a bad expression ") + e.what());
      }
      for (const auto& v : k.expression.variables()) {
        bool known = false;
        for (const auto& [name, at] : variables) known = known || name == v;
        if (!known) {
          text.fail("'" + v + "' is not a variable of this sweep (" +
                    (declared.empty() ? std::string("it declares none: a variable is a grid or sample key without '.' or '[', e.g. omega")
                                      : "its variables: " + declared) + ")");
        }
      }
      spec.set.push_back(std::move(k));
    }
  }
  for (const auto& [name, at] : variables) {
    bool used = false;
    for (const auto& k : spec.set) {
      for (const auto& v : k.expression.variables()) used = used || v == name;
    }
    if (!used) {
      at->fail("'" + name + "' is a variable of the sweep (no '.' or '['), but no `set:` expression uses it; a scenario key is a path such as plant.x0[1]");
    }
  }
  if (const auto* units = r.optional("units")) {
    if (!units->is_map()) units->fail("expected a map of varied key: unit, e.g. {omega: rad/s}");
    for (const auto& [key, unit] : units->entries()) {
      if (seen.count(key) == 0) unit.fail("'" + key + "' is not a varied or set key of this sweep");
      spec.units.emplace_back(key, config::as_string(unit));
    }
  }
  r.finish();
  long double total = static_cast<long double>(spec.samples) * static_cast<long double>(spec.scenarios.size());
  for (const auto& g : spec.grid) total *= static_cast<long double>(g.grid.size());
  if (total > static_cast<long double>(kMaxCases)) {
    root.fail("the sweep has " + std::to_string(static_cast<double>(total)) + " cases; at most " + std::to_string(kMaxCases));
  }
  return spec;
}

std::vector<Case> expand(const SweepSpec& spec) {
  std::vector<Case> out;
  for (std::size_t si = 0; si < spec.scenarios.size(); ++si) {
    const auto& base = spec.scenarios[si];
    // The set keys this scenario has, and the variables they use: a variable no set key of the scenario uses is not
    // a dimension of its grid (no duplicate runs), as a scenario key it lacks is not.
    std::vector<const SetKey*> set;
    std::set<std::string> used;
    for (const auto& k : spec.set) {
      if (!has_number_at(base.resolved, k.path)) continue;
      set.push_back(&k);
      used.insert(k.expression.variables().begin(), k.expression.variables().end());
    }
    auto has = [&](const VariedKey& k) { return is_variable(k.path) ? used.count(k.path) != 0 : has_number_at(base.resolved, k.path); };
    std::vector<const VariedKey*> grid;
    for (const auto& g : spec.grid) {
      if (has(g)) grid.push_back(&g);
    }
    std::vector<const VariedKey*> sampled;
    for (const auto& k : spec.sampled) {
      if (has(k)) sampled.push_back(&k);
    }
    std::uint64_t points = 1;
    for (const auto* g : grid) points *= g->grid.size();
    for (std::uint64_t p = 0; p < points; ++p) {
      // Grid point p in mixed radix, the last key fastest.
      std::vector<std::size_t> digit(grid.size());
      std::uint64_t rest = p;
      for (std::size_t j = grid.size(); j-- > 0;) {
        digit[j] = rest % grid[j]->grid.size();
        rest /= grid[j]->grid.size();
      }
      for (std::uint64_t s = 0; s < spec.samples; ++s) {
        Case c;
        c.index = out.size();
        c.scenario = si;
        c.point = p;
        c.sample = s;
        for (std::size_t j = 0; j < grid.size(); ++j) c.settings.push_back({grid[j]->path, grid[j]->grid[digit[j]]});
        for (const auto* k : sampled) c.settings.push_back({k->path, k->distribution->draw(spec.seed, s, key_id(k->path))});
        c.id = base.name + "/" + std::to_string(p) + "-" + std::to_string(s);
        for (const auto* k : set) {
          const double v = k->expression.evaluate([&](std::string_view name) -> std::optional<double> {
            for (const auto& st : c.settings) {
              if (st.path == name) return st.value;
            }
            return std::nullopt;
          });
          if (!std::isfinite(v)) {
            throw std::invalid_argument(k->where.str() + ": set " + k->path + " = " + k->expression.text() + " is " + config::format_double(v) +
                                        " in case " + c.id + " (expected a finite number)");
          }
          c.derived.push_back({k->path, v});
        }
        out.push_back(std::move(c));
      }
    }
  }
  return out;
}

}  // namespace dobcsim::sweep
