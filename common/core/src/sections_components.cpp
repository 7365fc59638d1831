// The sections of observers and controllers (with their LMI designs), declared once (section.h), and what they
// share: component names and references, eigenvalue checks.
#include "scenario_sections.h"

#include "dobcsim/config/builtin_params.h"
#include "dobcsim/linalg/linalg.h"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <regex>
#include <sstream>

namespace dobcsim::config::sections {

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& M) { return linalg::eigenvalues(M); }
bool hurwitz(const Eigen::MatrixXd& M) { return eigenvalues(M).real().maxCoeff() < 0.0; }

std::string format_eigenvalues(const Eigen::VectorXcd& eigs) {
  std::string out;
  for (Eigen::Index i = 0; i < eigs.size(); ++i) {
    std::ostringstream os;
    os.precision(6);
    os << eigs[i].real() << (eigs[i].imag() < 0 ? "-" : "+") << std::abs(eigs[i].imag()) << "j";
    out += (i ? ", " : "") + os.str();
  }
  return out;
}

void check_name(const ConfigNode& node, const std::string& name) {
  static const std::regex ok("^[A-Za-z][A-Za-z0-9_-]{0,62}$");
  for (const char* reserved : {"plant", "disturbance", "runner"}) {
    if (name == reserved) node.fail("name '" + name + "' is reserved for the " + reserved + "; choose another");
  }
  if (!std::regex_match(name, ok)) {
    node.fail("name '" + name + "' is not valid; expected a letter then letters, digits, '_' or '-' (at most 63)");
  }
}

std::string parse_component_ref(const ConfigNode& node) {
  static const std::regex word("^[A-Za-z0-9_][A-Za-z0-9_.+-]{0,127}$");
  static const std::string python = "python:";
  const std::string given = as_string(node);
  const bool is_python = given.rfind(python, 0) == 0;
  const std::string v = is_python ? given.substr(python.size()) : given;
  const std::filesystem::path base = node.where().file ? std::filesystem::path(*node.where().file).parent_path() : std::filesystem::path();
  if (is_python) {
    if (v.size() < 4 || v.substr(v.size() - 3) != ".py") node.fail("expected python:FILE.py (a Python file that defines class Law or Observer), found '" + given + "'");
    const auto file = std::filesystem::path(v).is_absolute() ? std::filesystem::path(v) : std::filesystem::absolute(base / v).lexically_normal();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) node.fail("no Python file " + file.string());
    return python + file.string();
  }
  if (v.find('/') == std::string::npos && !std::regex_match(v, word)) {
    node.fail("component '" + v + "' is not valid: expected the name of an executable on the component path "
              "(letters, digits, '_', '.', '+', '-') or a path to one containing '/'");
  }
  if (v.empty() || v.size() > 4096) node.fail("component must be a name or a path");
  if (v.find('/') == std::string::npos || v.front() == '/') return v;
  // A relative path is relative to the file that says it (as includes are); kept absolute from here on.
  return std::filesystem::absolute(base / v).lexically_normal().string();
}

namespace {

using O = ObserverSettings;
using K = ControllerSettings;

// observer: NAME, or [NAME, STANDBY, ...]: standbys run from the start, each named once; every name must exist.
std::string parse_observer_ref(const ConfigNode& o, const Scenario& s) {
  const std::string name = as_string(o);
  bool found = false;
  for (const auto& obs : s.observers) found = found || obs.name == name;
  if (!found) o.fail("no observer named '" + name + "' in this scenario");
  return name;
}

void parse_observer_refs(const ConfigNode& o, const Scenario& s, K& c) {
  if (!o.is_sequence()) {
    c.observer = parse_observer_ref(o, s);
    return;
  }
  if (o.items().empty()) o.fail("expected an observer's name or a list of them (the first in use, the rest its standbys)");
  for (const auto& item : o.items()) {
    const std::string name = parse_observer_ref(item, s);
    if (name == c.observer || std::find(c.standby_observers.begin(), c.standby_observers.end(), name) != c.standby_observers.end()) {
      item.fail("observer '" + name + "' is listed twice");
    }
    if (c.observer.empty()) {
      c.observer = name;
      continue;
    }
    if (s.observer(name).launch != Launch::Start) item.fail("a standby observer runs from the start (launch: start)");
    c.standby_observers.push_back(name);
  }
}

void emit_observer_refs(YAML::Emitter& e, const K& c) {
  if (c.observer.empty()) return;
  if (c.standby_observers.empty()) {
    kv(e, "observer", c.observer);
    return;
  }
  e << YAML::Key << "observer" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& o : c.observers()) e << o;
  e << YAML::EndSeq;
}

DesignedGain parse_designed(const ConfigNode& n) {
  DesignedGain d;
  design().parse(n, d.options, 0.0);
  return d;
}

// A key of the built-in observers only.
void builtin_observer(const ConfigNode& n, const O& o, const std::string& key) {
  if (o.kind == ObserverKind::Component) {
    n.fail("'" + key + "' belongs to the built-in observers; a component takes its parameters in params: {...}");
  }
}

// ---- The built-in kinds' parameters (builtin_params.h) as section keys ----

// The reference's shape of a matrix or vector: "m × n", "(n + q) × p", "q entries"; "" for the other kinds.
std::string shape_text(const ParamSpec& p) {
  const auto word = [](const std::string& w) {
    if (w.empty()) return std::string("any");
    if (w.find('+') == std::string::npos) return w;
    std::string out = "(";
    for (char c : w) out += c == '+' ? std::string(" + ") : std::string(1, c);
    return out + ")";
  };
  if (p.kind == ParamKind::Vector) return word(p.rows) + " entries";
  if (p.kind == ParamKind::Matrix) return word(p.rows) + " × " + word(p.cols);
  std::string range = param_range_text(p);
  for (std::size_t i = 0; (i = range.find('|', i)) != std::string::npos; i += 2) range.replace(i, 1, "\\|");
  return range;
}

// A built-in role: its kinds, each with its name and schema, and how a section names its kind.
template <class S, class Kind>
struct BuiltinRole {
  std::string role;                            // "observer", "law", for messages
  std::vector<Kind> kinds;                      // the built-in kinds, in the reference's order
  std::function<std::string(Kind)> name_of;     // "disturbance", "robust"
  std::function<const ParamSchema&(Kind)> schema_of;
  std::function<Kind(const S&)> kind_of;
  std::function<bool(const S&)> is_builtin;     // false: a component (or an FMU law), whose keys are in params/fmu
  std::function<void(const ConfigNode&, const S&, const std::string&)> refuse_not_builtin;

  // The built-in kinds that declare `key`, and the list of their names ("robust", "dobc and state_feedback").
  std::vector<Kind> declaring(const std::string& key) const {
    std::vector<Kind> out;
    for (Kind k : kinds) {
      if (schema_of(k).find(key) != nullptr) out.push_back(k);
    }
    return out;
  }
  std::string names(const std::vector<Kind>& ks) const {
    std::string out;
    for (std::size_t i = 0; i < ks.size(); ++i) out += (i == 0 ? "" : i + 1 == ks.size() ? " and " : ", ") + name_of(ks[i]);
    return out;
  }
  // The reference of `key`: one row whatever the kinds that declare it (their shapes and descriptions differ).
  std::pair<KeyDoc, std::string> doc(const std::string& key) const {
    const auto ks = declaring(key);
    const ParamSpec& first = *schema_of(ks.front()).find(key);
    std::string kind = param_kind_text(first);
    kind = kind.substr(0, kind.find(" ("));
    const bool everywhere = ks.size() == kinds.size();
    std::string dflt = !first.default_text                  ? "required"
                       : first.fill == ParamFill::Empty && (first.kind == ParamKind::Vector || first.kind == ParamKind::Matrix)
                           ? ""
                           : param_default_text(first);
    if (dflt == "required" && !everywhere) dflt += " (" + names(ks) + ")";
    std::string range, description;
    bool same_shape = true, same_text = true;
    for (Kind k : ks) {
      same_shape = same_shape && shape_text(*schema_of(k).find(key)) == shape_text(first);
      same_text = same_text && schema_of(k).find(key)->description == first.description;
    }
    for (Kind k : ks) {
      const ParamSpec& p = *schema_of(k).find(key);
      if (!same_shape) range += (range.empty() ? "" : ", ") + shape_text(p) + " (" + name_of(k) + ")";
      if (!same_text) description += (description.empty() ? "" : "; ") + name_of(k) + ": " + p.description;
    }
    if (same_shape) range = shape_text(first);
    if (same_text) description = first.description;
    if (!everywhere) description += " (" + names(ks) + " only)";
    return {KeyDoc{kind, first.unit, dflt, range}, description};
  }
  // `key` given in a section of kind `o`: refused unless o's schema declares it.
  const ParamSpec& spec_for(const ConfigNode& n, const S& o, const std::string& key) const {
    if (!is_builtin(o)) refuse_not_builtin(n, o, key);
    const ParamSchema& schema = schema_of(kind_of(o));
    if (const ParamSpec* p = schema.find(key)) return *p;
    std::string own;
    for (const auto& p : schema.specs()) own += (own.empty() ? "" : ", ") + p.name;
    n.fail("'" + key + "' does not apply to " + role + " " + name_of(kind_of(o)) + ", whose parameters are " +
           (own.empty() ? std::string("none") : own) + " ('" + key + "' is a parameter of " + names(declaring(key)) + ")");
  }
};

// Writes a parameter's value back (the resolved scenario), in the form the scenario reader reads.
void emit_value(YAML::Emitter& e, const ParamSpec& p, const Params& v) {
  switch (p.kind) {
    case ParamKind::Number: kvd(e, p.name, v.number(p.name)); break;
    case ParamKind::Integer: kv(e, p.name, v.integer(p.name)); break;
    case ParamKind::Bool: kv(e, p.name, v.boolean(p.name)); break;
    case ParamKind::String:
    case ParamKind::Choice: kv(e, p.name, v.string(p.name)); break;
    case ParamKind::Vector: kvv(e, p.name, v.vector(p.name)); break;
    case ParamKind::Matrix: kvm(e, p.name, v.matrix(p.name)); break;
  }
}

// One key per parameter the role's built-in kinds declare, in the order of their schemas: parsed against the
// schema of the section's own kind (which a key declared before it set), filled from its default when absent,
// written back from `values`. A new parameter in a schema is a new key, in the reference too.
template <class S, class Kind>
void builtin_param_keys(Section<S, Scenario>& s, const BuiltinRole<S, Kind>& role) {
  std::vector<std::string> keys;
  for (Kind k : role.kinds) {
    for (const auto& p : role.schema_of(k).specs()) {
      if (std::find(keys.begin(), keys.end(), p.name) == keys.end()) keys.push_back(p.name);
    }
  }
  for (const auto& key : keys) {
    auto [doc, description] = role.doc(key);
    s.key(key, std::move(doc), std::move(description),
          [role, key](const ConfigNode& n, S& o, const Scenario& sc) {
            o.values.read(role.spec_for(n, o, key), &n, n, loop_sizes(sc));
          },
          [role, key](YAML::Emitter& e, const S& o) {
            if (!role.is_builtin(o)) return;
            if (const ParamSpec* p = role.schema_of(role.kind_of(o)).find(key)) emit_value(e, *p, o.values);
          })
        .otherwise([role, key](const MapReader& r, S& o, const Scenario& sc) {
          if (!role.is_builtin(o)) return;
          const ParamSpec* p = role.schema_of(role.kind_of(o)).find(key);
          if (p == nullptr) return;
          if (!p->default_text) r.required(key);
          o.values.read(*p, nullptr, r.node(), loop_sizes(sc));
        });
  }
}

BuiltinRole<O, ObserverKind> observer_role() {
  return {"observer",
          builtin_observer_kinds(),
          [](ObserverKind k) { return k == ObserverKind::FullOrder ? std::string("full_order") : std::string("disturbance"); },
          observer_schema,
          [](const O& o) { return o.kind; },
          [](const O& o) { return o.kind != ObserverKind::Component; },
          [](const ConfigNode& n, const O& o, const std::string& key) { builtin_observer(n, o, key); }};
}

Section<O, Scenario> declare_observer() {
  Section<O, Scenario> s("observers.NAME",
                         "an observer: the Section 4 disturbance observer (13) (full state measured), the Section 3 "
                         "full-order observer (4) on y, or a component of one's own. NAME: a letter, then letters, "
                         "digits, '_' or '-'; not a controller's, not plant, disturbance or runner");
  s.key("component", {"name", "", "a built-in kind", "a name, a path, python:FILE.py"},
        std::string(kComponentDoc) + "; or python:OBS.py, a Python observer",
        [](const ConfigNode& n, O& o, const Scenario&) {
          o.kind = ObserverKind::Component;
          o.component = parse_component_ref(n);
        },
        [](YAML::Emitter& e, const O& o) {
          if (o.kind == ObserverKind::Component) kv(e, "component", o.component);
        });
  params_key(s, "params apply to component: observers; a built-in kind takes its keys directly");
  s.key("launch", {"choice", "", "start", "start \\| timeline"},
        "start: from step 0; timeline: joins at its start event (and leaves with stop:)",
        [](const ConfigNode& n, O& o, const Scenario&) {
          o.launch = as_choice(n, {"start", "timeline"}) == "start" ? Launch::Start : Launch::Timeline;
        },
        [](YAML::Emitter& e, const O& o) {
          if (o.launch != Launch::Start) kv(e, "launch", std::string("timeline"));
        });
  cpu_key(s);
  s.key("kind", {"choice", "", "disturbance", "disturbance \\| full_order"},
        "disturbance: observer (13) from the full state; full_order: observer (4) from y, Assumption 2 checked",
        [](const ConfigNode& n, O& o, const Scenario& sc) {
          builtin_observer(n, o, "kind");
          o.kind = as_choice(n, {"disturbance", "full_order"}) == "disturbance" ? ObserverKind::Disturbance : ObserverKind::FullOrder;
          if (o.kind != ObserverKind::FullOrder) return;
          // Assumption 2: (A, C) of the composite system (3) and (W, B0 V) observable.
          const auto& plant = sc.plant.model;
          double margin = 0;
          const auto aug = design::augment(plant, sc.disturbance.W, sc.disturbance.V);
          if (!design::observable(aug.A, aug.C, &margin)) {
            n.fail("Assumption 2 fails: (A, C) of the composite system (3) is not observable with plant.C0 and plant.D0 (PBH "
                   "margin " + format_double(margin) + "): the outputs cannot reveal x and w; measure more states");
          }
          if (!design::observable(sc.disturbance.W, plant.B0 * sc.disturbance.V, &margin)) {
            n.fail("Assumption 2 fails: (W, B0 V) is not observable");
          }
        },
        [](YAML::Emitter& e, const O& o) {
          if (o.kind != ObserverKind::Component) kv(e, "kind", o.kind_name());
        });
  builtin_param_keys(s, observer_role());
  s.key("design", {"section", "", "", "`design`"},
        "L from an LMI at load: (17) (disturbance) or (12) (full_order); the resolved scenario holds the L found",
        [](const ConfigNode& n, O& o, const Scenario&) {
          builtin_observer(n, o, "design");
          o.designed = parse_designed(n);
        },
        [](YAML::Emitter&, const O&) {});
  s.check([](const MapReader& r, O& o, const Scenario& sc) {
    if (o.kind == ObserverKind::Component) return;
    const bool full = o.kind == ObserverKind::FullOrder;
    const auto* l_node = r.optional("L");
    const auto* d_node = r.optional("design");
    if ((l_node == nullptr) == (d_node == nullptr)) {
      r.node().fail("give either L (numbers) or design: {alpha: ...} (an LMI design), not both or neither");
    }
    const auto& plant = sc.plant.model;
    const auto& W = sc.disturbance.W;
    const auto& V = sc.disturbance.V;
    if (d_node != nullptr) {
      try {
        auto g = full ? design::design_full_order_observer(plant, W, V, o.designed->options)
                      : design::design_disturbance_observer(plant, W, V, o.designed->options);
        o.values.set("L", g.gain);  // the resolved scenario holds the L found
        o.designed->certificate = g.certificate;
      } catch (const design::DesignError& e) {
        d_node->fail(e.what());
      }
    }
    // The linear error dynamics must decay, or the estimate never converges: (14) for the disturbance observer,
    // A − L C for the full-order one.
    const auto aug = design::augment(plant, W, V);
    const Eigen::MatrixXd M = full ? Eigen::MatrixXd(aug.A - o.L() * aug.C) : Eigen::MatrixXd(W + o.L() * plant.B0 * V);
    if (!hurwitz(M)) {
      (l_node ? *l_node : *d_node)
          .fail(std::string(full ? "A − L C" : "W + L B0 V") + " is not Hurwitz (eigenvalues " +
                format_eigenvalues(eigenvalues(M)) + "): the estimation error would not decay");
    }
  });
  return s;
}

// A key of the built-in laws only; `only_robust`: of law: robust only, `not_robust`: of the others only.
enum class Laws { Builtin, Robust, NotRobust };
void law_key(const ConfigNode& n, const K& c, const std::string& key, Laws laws) {
  if (c.law == ControllerLaw::Component) {
    n.fail("'" + key + "' belongs to the built-in laws; a component takes its parameters in params: {...}");
  }
  if (c.law == ControllerLaw::Fmu) {
    n.fail("'" + key + "' belongs to the built-in laws; law: fmu takes its gains from the FMU (fmu.parameters: {...})");
  }
  if (laws == Laws::Robust && c.law != ControllerLaw::Robust) n.fail("'" + key + "' applies only to law: robust");
  if (laws == Laws::NotRobust && c.law == ControllerLaw::Robust) {
    n.fail("a robust controller computes its gain; '" + key + "' does not apply");
  }
}

BuiltinRole<K, ControllerLaw> law_role() {
  return {"law",
          builtin_laws(),
          [](ControllerLaw l) { return to_string(l); },
          law_schema,
          [](const K& c) { return c.law; },
          [](const K& c) { return c.law != ControllerLaw::Component && c.law != ControllerLaw::Fmu; },
          [](const ConfigNode& n, const K& c, const std::string& key) { law_key(n, c, key, Laws::Builtin); }};
}

Section<K, Scenario> declare_controller() {
  Section<K, Scenario> s("controllers.NAME",
                         "a controller: a built-in law or a component of one's own; the live one with the highest "
                         "strength drives the plant. NAME as for observers");
  s.key("component", {"name", "", "a built-in law", "a name, a path, python:FILE.py"},
        std::string(kComponentDoc) + "; or python:LAW.py, a Python law. Either law or component",
        [](const ConfigNode& n, K& c, const Scenario&) {
          c.law = ControllerLaw::Component;
          c.component = parse_component_ref(n);
        },
        [](YAML::Emitter& e, const K& c) {
          if (c.law == ControllerLaw::Component) kv(e, "component", c.component);
        });
  s.key("law", {"choice", "", "required without component", "dobc \\| robust \\| state_feedback \\| fmu"},
        "dobc: u = −d̂ + K x; robust: Petersen–Hollot, A0ᵀP + PA0 − P(B0B0ᵀ/ε − DDᵀ)P + EᵀE + εQ = 0, K = −B0ᵀP/(2ε); "
        "state_feedback: u = K x; fmu: a co-simulation FMU (`controllers.NAME.fmu`), e.g. the DOBC dobcsim-fmu-export writes",
        [](const ConfigNode& n, K& c, const Scenario&) {
          if (c.law == ControllerLaw::Component) n.fail("give either law (built in) or component (your own), not both");
          const std::string law = as_choice(n, {"dobc", "robust", "state_feedback", "fmu"});
          c.law = law == "dobc"     ? ControllerLaw::Dobc
                  : law == "robust" ? ControllerLaw::Robust
                  : law == "fmu"    ? ControllerLaw::Fmu
                                    : ControllerLaw::StateFeedback;
        },
        [](YAML::Emitter& e, const K& c) {
          if (c.law != ControllerLaw::Component) kv(e, "law", to_string(c.law));
        })
      .otherwise([](const MapReader& r, K& c, const Scenario&) {
        if (c.law != ControllerLaw::Component) r.required("law");
      });
  params_key(s, "params apply to component: controllers; a built-in law takes its keys directly");
  s.key("fmu", {"section", "", "required (law: fmu)", "`controllers.NAME.fmu`"},
        "the FMU that is the law: x in, u out, stepped once a sample (docs/fmi.md); law: fmu only",
        [](const ConfigNode& n, K& c, const Scenario&) {
          if (c.law != ControllerLaw::Fmu) n.fail("'fmu' applies only to law: fmu");
          ControllerFmuSettings f;
          f.where = n.where();
          controller_fmu().parse(n, f, 0.0);
          c.fmu = std::move(f);
        },
        [](YAML::Emitter& e, const K& c) {
          if (!c.fmu) return;
          e << YAML::Key << "fmu" << YAML::Value;
          controller_fmu().emit(e, *c.fmu);
        })
      .otherwise([](const MapReader& r, K& c, const Scenario&) {
        if (c.law == ControllerLaw::Fmu) r.required("fmu");
      });
  s.key("strength", {"integer", "", std::to_string(K{}.strength), "0 ≤ v ≤ 2^31 − 1"},
        "ownership strength: the live controller with the highest drives the plant",
        [](const ConfigNode& n, K& c, const Scenario&) { c.strength = static_cast<int>(as_int(n, 0, std::numeric_limits<int>::max())); },
        [](YAML::Emitter& e, const K& c) { kv(e, "strength", c.strength); });
  s.key("launch", {"choice", "", "start", "start \\| timeline \\| manual"},
        "start: from step 0; timeline: at its start event; manual: someone starts it, and it joins when it appears",
        [](const ConfigNode& n, K& c, const Scenario&) {
          const auto v = as_choice(n, {"start", "timeline", "manual"});
          c.launch = v == "start" ? Launch::Start : v == "timeline" ? Launch::Timeline : Launch::Manual;
        },
        [](YAML::Emitter& e, const K& c) {
          if (c.launch != Launch::Start) kv(e, "launch", std::string(c.launch == Launch::Timeline ? "timeline" : "manual"));
        });
  cpu_key(s);
  builtin_param_keys(s, law_role());
  s.key("design", {"section", "", "", "`design`"}, "K from LMI (16) at load; the resolved scenario holds the K found",
        [](const ConfigNode& n, K& c, const Scenario&) {
          law_key(n, c, "design", Laws::NotRobust);
          c.designed = parse_designed(n);
        },
        [](YAML::Emitter&, const K&) {});
  s.key("observer", {"name or list", "", "the only observer (dobc)", "an observer's name, or [NAME, STANDBY, ...]"},
        "whose d̂ (and x̂) the law uses; the rest of a list are hot standbys (launch: start), taken over when the one "
        "in use dies. dobc and components only",
        [](const ConfigNode& n, K& c, const Scenario& sc) {
          if (c.law == ControllerLaw::Robust) n.fail("a robust controller computes its gain; 'observer' does not apply");
          if (c.law == ControllerLaw::StateFeedback) n.fail("only a dobc controller uses an observer");
          if (c.law == ControllerLaw::Fmu) n.fail("law: fmu reads x from the plant; an FMU holds its own observer ('observer' does not apply)");
          parse_observer_refs(n, sc, c);
        },
        emit_observer_refs)
      .otherwise([](const MapReader& r, K& c, const Scenario& sc) {
        if (c.law != ControllerLaw::Dobc) return;
        if (sc.observers.size() == 1) {
          c.observer = sc.observers.front().name;
          return;
        }
        r.node().fail(sc.observers.empty() ? "a dobc controller needs an observer, and the scenario has none"
                                           : "a dobc controller must name its observer (the scenario has several)");
      });
  s.check([](const MapReader& r, K& c, const Scenario& sc) {
    const auto& plant = sc.plant.model;
    if (c.law == ControllerLaw::Component || c.law == ControllerLaw::Fmu) return;
    if (c.law == ControllerLaw::Robust) {
      const auto& eps_node = r.required("epsilon");
      const auto robust = c.robust_design();
      try {
        c.robust_result = control::petersen_hollot_gain(plant.A0, plant.B0, robust);
      } catch (const control::RiccatiError& e) {
        const auto range = control::petersen_hollot_epsilon_range(plant.A0, plant.B0, robust);
        std::ostringstream os;
        os << e.what() << "; expected an ε for which a stabilising P > 0 exists: "
           << (range.found ? "on this plant that is about " + format_double(range.lo) + " ≤ ε < " + format_double(range.hi)
                           : std::string("none was found in [1e-6, 1e3]"));
        eps_node.fail(os.str());
      } catch (const std::invalid_argument& e) {
        r.node().fail(e.what());
      }
      c.values.set("K", c.robust_result->K);  // derived: robust's schema has no K, so it is not written back
      return;
    }
    const auto* given = r.optional("K");
    const auto* d_node = r.optional("design");
    if ((given == nullptr) == (d_node == nullptr)) {
      r.node().fail("give either K (numbers) or design: {alpha: ...} (LMI (16)), not both or neither");
    }
    if (d_node != nullptr) {
      try {
        auto g = design::design_state_feedback(plant, c.designed->options);
        c.values.set("K", g.gain);  // the resolved scenario holds the K found
        c.designed->certificate = g.certificate;
      } catch (const design::DesignError& e) {
        d_node->fail(e.what());
      }
    }
    if (!hurwitz(plant.A0 + plant.B0 * c.K())) {
      (given ? *given : *d_node)
          .fail("A0 + B0 K is not Hurwitz (eigenvalues " + format_eigenvalues(eigenvalues(plant.A0 + plant.B0 * c.K())) +
                "): this gain does not stabilise the nominal plant");
    }
  });
  return s;
}

}  // namespace

const Section<design::DesignOptions>& design() {
  static const Section<design::DesignOptions> section = [] {
    using D = design::DesignOptions;
    Section<D> s("design", "an LMI design at load (observers.NAME.design, controllers.NAME.design); the certificate is "
                           "in the resolved scenario's derived section");
    s.number("alpha", &D::alpha, "1/s", "the decay rate α the design guarantees", Bound::at_least(0.0), Bound::at_most(1e4))
        .number("margin", &D::margin, "1", "strictness: each LMI must hold with λ_min ≥ margin", Bound::above(0.0),
                Bound::at_most(1.0))
        .number("lambda_min", &D::lambda_min, "1", "λ search of (12): a log grid over [lambda_min, lambda_max]",
                Bound::above(0.0), Bound::at_most(1e6))
        .key("lambda_max", {"number", "1", format_double(D{}.lambda_max), "lambda_min ≤ v ≤ 1e+06"}, "the grid's top",
             [](const ConfigNode& n, D& o, const double&) { o.lambda_max = as_double_in(n, o.lambda_min, 1e6); },
             [](YAML::Emitter& e, const D& o) { kvd(e, "lambda_max", o.lambda_max); })
        .key("lambda_grid", {"integer", "", std::to_string(D{}.lambda_grid), "1 ≤ v ≤ 1000"}, "the grid's points",
             [](const ConfigNode& n, D& o, const double&) { o.lambda_grid = static_cast<int>(as_int(n, 1, 1000)); },
             [](YAML::Emitter& e, const D& o) { kv(e, "lambda_grid", o.lambda_grid); });
    return s;
  }();
  return section;
}

const Section<ObserverSettings, Scenario>& observer() {
  static const Section<ObserverSettings, Scenario> section = declare_observer();
  return section;
}

const Section<ControllerSettings, Scenario>& controller() {
  static const Section<ControllerSettings, Scenario> section = declare_controller();
  return section;
}

}  // namespace dobcsim::config::sections
