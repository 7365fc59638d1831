// The sections of observers and controllers (with their LMI designs), declared once (section.h), and what they
// share: component names and references, eigenvalue checks.
#include "scenario_sections.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <regex>
#include <sstream>

namespace dobcsim::config::sections {

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& M) { return Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues(); }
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
  s.key("L", {"matrix", "", "", "q × n (disturbance), (n + q) × p (full_order)"},
        "the gain; W + L B0 V (disturbance) or A − L C (full_order) must be Hurwitz (checked). Either L or design",
        [](const ConfigNode& n, O& o, const Scenario& sc) {
          builtin_observer(n, o, "L");
          o.L = as_matrix(n);
          const auto states = sc.plant.model.states(), q = sc.disturbance.W.rows();
          if (o.kind == ObserverKind::FullOrder) {
            require_shape(n, o.L, states + q, sc.plant.model.outputs(), "(states + rows of W) × outputs");
          } else {
            require_shape(n, o.L, q, states, "rows of W × states");
          }
        },
        [](YAML::Emitter& e, const O& o) {
          if (o.kind != ObserverKind::Component) kvm(e, "L", o.L);
        });
  s.key("design", {"section", "", "", "`design`"},
        "L from an LMI at load: (17) (disturbance) or (12) (full_order); the resolved scenario holds the L found",
        [](const ConfigNode& n, O& o, const Scenario&) {
          builtin_observer(n, o, "design");
          o.designed = parse_designed(n);
        },
        [](YAML::Emitter&, const O&) {});
  s.key("w_hat0", {"vector", "", "0", "q entries"}, "ŵ(0)",
        [](const ConfigNode& n, O& o, const Scenario& sc) {
          builtin_observer(n, o, "w_hat0");
          o.w_hat0 = as_vector(n, sc.disturbance.W.rows());
        },
        [](YAML::Emitter& e, const O& o) {
          if (o.kind != ObserverKind::Component) kvv(e, "w_hat0", o.w_hat0);
        })
      .otherwise([](const MapReader&, O& o, const Scenario& sc) {
        if (o.kind != ObserverKind::Component) o.w_hat0 = Eigen::VectorXd::Zero(sc.disturbance.W.rows());
      });
  s.key("x_hat0", {"vector", "state units", "0", "n entries"}, "x̂(0) (full_order only)",
        [](const ConfigNode& n, O& o, const Scenario& sc) {
          builtin_observer(n, o, "x_hat0");
          if (o.kind != ObserverKind::FullOrder) n.fail("only a full_order observer estimates x; x_hat0 does not apply");
          o.x_hat0 = as_vector(n, sc.plant.model.states());
        },
        [](YAML::Emitter& e, const O& o) {
          if (o.kind == ObserverKind::FullOrder) kvv(e, "x_hat0", o.x_hat0);
        })
      .otherwise([](const MapReader&, O& o, const Scenario& sc) {
        if (o.kind != ObserverKind::Component) o.x_hat0 = Eigen::VectorXd::Zero(o.kind == ObserverKind::FullOrder ? sc.plant.model.states() : 0);
      });
  s.key("discretization", {"choice", "", "zoh", "zoh \\| euler"},
        "disturbance only: zoh is exact for held inputs; euler exists only to show why not",
        [](const ConfigNode& n, O& o, const Scenario&) {
          builtin_observer(n, o, "discretization");
          if (o.kind == ObserverKind::FullOrder) n.fail("a full_order observer is always discretised exactly (zero-order hold)");
          o.discretization = as_choice(n, {"zoh", "euler"}) == "zoh" ? estimation::Discretization::ZeroOrderHold
                                                                     : estimation::Discretization::ForwardEuler;
        },
        [](YAML::Emitter& e, const O& o) {
          if (o.kind != ObserverKind::Disturbance) return;
          kv(e, "discretization", std::string(o.discretization == estimation::Discretization::ZeroOrderHold ? "zoh" : "euler"));
        });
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
        o.L = g.gain;
        o.designed->certificate = g.certificate;
      } catch (const design::DesignError& e) {
        d_node->fail(e.what());
      }
    }
    // The linear error dynamics must decay, or the estimate never converges: (14) for the disturbance observer,
    // A − L C for the full-order one.
    const auto aug = design::augment(plant, W, V);
    const Eigen::MatrixXd M = full ? Eigen::MatrixXd(aug.A - o.L * aug.C) : Eigen::MatrixXd(W + o.L * plant.B0 * V);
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

control::RobustDesign& robust_of(K& c) {
  if (!c.robust) c.robust.emplace();
  return *c.robust;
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
  s.key("epsilon", {"number", "", "required (robust)", "0 < v ≤ 1e6"},
        "ε of the Riccati equation; refused, with the solvable range, if no stabilising P > 0 exists (robust only)",
        [](const ConfigNode& n, K& c, const Scenario&) {
          law_key(n, c, "epsilon", Laws::Robust);
          robust_of(c).epsilon = as_double_in(n, 0.0, 1e6, true);
        },
        [](YAML::Emitter& e, const K& c) {
          if (c.robust) kvd(e, "epsilon", c.robust->epsilon);
        })
      .otherwise([](const MapReader& r, K& c, const Scenario&) {
        if (c.law == ControllerLaw::Robust) r.required("epsilon");
      });
  s.key("Q", {"matrix", "", "identity", "n × n"}, "the Riccati equation's weight (robust only)",
        [](const ConfigNode& n, K& c, const Scenario& sc) {
          law_key(n, c, "Q", Laws::Robust);
          robust_of(c).Q = as_matrix(n, sc.plant.model.states(), sc.plant.model.states());
        },
        [](YAML::Emitter& e, const K& c) {
          if (c.robust) kvm(e, "Q", c.robust->Q);
        })
      .otherwise([](const MapReader&, K& c, const Scenario& sc) {
        if (c.law == ControllerLaw::Robust) robust_of(c).Q = Eigen::MatrixXd::Identity(sc.plant.model.states(), sc.plant.model.states());
      });
  for (const char* key : {"D", "E"}) {
    const bool is_D = key[0] == 'D';
    s.key(key, {"matrix", "", "required (robust)", is_D ? "n × r" : "s × n"},
          is_D ? "the uncertainty's input matrix (robust only)" : "the uncertainty's output matrix (robust only)",
          [key, is_D](const ConfigNode& n, K& c, const Scenario& sc) {
            law_key(n, c, key, Laws::Robust);
            const auto states = sc.plant.model.states();
            (is_D ? robust_of(c).D : robust_of(c).E) = is_D ? as_matrix(n, states, -1) : as_matrix(n, -1, states);
          },
          [key, is_D](YAML::Emitter& e, const K& c) {
            if (c.robust) kvm(e, key, is_D ? c.robust->D : c.robust->E);
          })
        .otherwise([key](const MapReader& r, K& c, const Scenario&) {
          if (c.law == ControllerLaw::Robust) r.required(key);
        });
  }
  s.key("K", {"matrix", "", "", "m × n"}, "the state feedback gain; A0 + B0 K must be Hurwitz (checked). Either K or design",
        [](const ConfigNode& n, K& c, const Scenario& sc) {
          law_key(n, c, "K", Laws::NotRobust);
          c.K = as_matrix(n);
          require_shape(n, c.K, sc.plant.model.inputs(), sc.plant.model.states(), "columns of B0 × states");
        },
        [](YAML::Emitter& e, const K& c) {
          if (c.law == ControllerLaw::Dobc || c.law == ControllerLaw::StateFeedback) kvm(e, "K", c.K);
        });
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
      try {
        c.robust_result = control::petersen_hollot_gain(plant.A0, plant.B0, *c.robust);
      } catch (const control::RiccatiError& e) {
        const auto range = control::petersen_hollot_epsilon_range(plant.A0, plant.B0, *c.robust);
        std::ostringstream os;
        os << e.what() << "; expected an ε for which a stabilising P > 0 exists: "
           << (range.found ? "on this plant that is about " + format_double(range.lo) + " ≤ ε < " + format_double(range.hi)
                           : std::string("none was found in [1e-6, 1e3]"));
        eps_node.fail(os.str());
      } catch (const std::invalid_argument& e) {
        r.node().fail(e.what());
      }
      c.K = c.robust_result->K;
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
        c.K = g.gain;
        c.designed->certificate = g.certificate;
      } catch (const design::DesignError& e) {
        d_node->fail(e.what());
      }
    }
    if (!hurwitz(plant.A0 + plant.B0 * c.K)) {
      (given ? *given : *d_node)
          .fail("A0 + B0 K is not Hurwitz (eigenvalues " + format_eigenvalues(eigenvalues(plant.A0 + plant.B0 * c.K)) +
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
