// Loading and writing scenarios: the top level declared once (section.h) over the sections of
// sections_plant.cpp, sections_components.cpp, sections_run.cpp and network_config.cpp; the `derived` section.
#include "dobcsim/config/scenario.h"

#include "scenario_sections.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <stdexcept>

namespace dobcsim::config {
using sections::eigenvalues;
using sections::format_eigenvalues;

static void emit_certificate(YAML::Emitter& e, const DesignedGain& d) {
  const auto& c = d.certificate;
  e << YAML::Key << "design" << YAML::Value << YAML::BeginMap;
  kv(e, "lmi", c.lmi);
  kv(e, "origin", std::string(d.verified_only ? "given, verified" : "designed"));
  kvd(e, "alpha", d.options.alpha);
  kv(e, "holds", c.holds);
  kv(e, "certified", c.certified());
  if (c.holds && !c.certified()) kv(e, "not_certified_because", c.not_certified_because());
  kvd(e, "margin", c.margin);
  if (!std::isnan(c.lambda)) kvd(e, "lambda", c.lambda);
  if (!std::isnan(c.bound)) kvd(e, "gain_bound", c.bound);
  kv(e, "solver", design::to_string(c.status) + " (CSDP code " + std::to_string(c.solver_code) + ")");
  kv(e, "eigenvalues", format_eigenvalues(c.eigenvalues));
  kvd(e, "decay_rate", c.decay_rate);
  if (c.P.size() > 0) kvm(e, "P", c.P);
  kv(e, "message", c.message);
  e << YAML::EndMap;
}

// The `derived` section of a resolved scenario: what the loader computes from the rest (steps, eigenvalues,
// gains, Riccati solutions) and the certificates of designs done when the file was resolved.
static void emit_derived(YAML::Emitter& e, const Scenario& s) {
  const auto& m = s.plant.model;
  e << YAML::BeginMap;
  kv(e, "steps", s.time.steps);
  kv(e, "eig_A0", format_eigenvalues(eigenvalues(m.A0)));
  for (const auto& c : s.controllers) {
    if (c.law == ControllerLaw::Fmu) continue;  // its gains are in the FMU
    e << YAML::Key << ("controller_" + c.name) << YAML::Value << YAML::BeginMap;
    kvm(e, "K", c.K());
    kv(e, "eig_A0_plus_B0K", format_eigenvalues(eigenvalues(m.A0 + m.B0 * c.K())));
    if (c.robust_result) {
      kvm(e, "P", c.robust_result->P);
      kvd(e, "relative_residual", c.robust_result->relative_residual);
      kvd(e, "min_eigenvalue_P", c.robust_result->min_eigenvalue_P);
    }
    if (c.designed) emit_certificate(e, *c.designed);
    e << YAML::EndMap;
  }
  for (const auto& o : s.observers) {
    if (o.kind == ObserverKind::Component) continue;  // its gains are its own
    e << YAML::Key << ("observer_" + o.name) << YAML::Value << YAML::BeginMap;
    if (o.kind == ObserverKind::Disturbance) {
      kv(e, "eig_W_plus_LB0V", format_eigenvalues(eigenvalues(s.disturbance.W + o.L() * m.B0 * s.disturbance.V)));
    } else {
      const auto aug = design::augment(m, s.disturbance.W, s.disturbance.V);
      kv(e, "eig_A_minus_LC", format_eigenvalues(eigenvalues(aug.A - o.L() * aug.C)));
    }
    if (o.designed) emit_certificate(e, *o.designed);
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
}

// A `derived` section read back (from a resolved scenario) must hold only keys the loader writes, with the values it
// computes for this scenario, so that an edited or hand-written one cannot pass for information about the run.
// Only the `design` entries (the certificate of an LMI design done when the file was resolved: the file holds
// the gains, which are not designed again) are not recomputed.
static void check_derived_node(const ConfigNode& given, const ConfigNode& computed) {
  const std::string why = "; 'derived' is written by dobcsim into resolved scenarios and checked when one is read: "
                          "remove it (or this key) from an input scenario";
  if (given.is_map() && computed.is_map()) {
    for (const auto& [key, value] : given.entries()) {
      const ConfigNode* want = computed.find(key);
      if (want == nullptr) {
        if (key == "design" && value.is_map()) continue;
        std::string known;
        for (const auto& [k, v] : computed.entries()) known += (known.empty() ? "" : ", ") + k;
        value.fail("unknown key '" + key + "' (the loader writes: " + known + ")" + why);
      }
      if (key == "design") continue;
      check_derived_node(value, *want);
    }
    return;
  }
  if (given.is_sequence() && computed.is_sequence() && given.items().size() == computed.items().size()) {
    for (std::size_t i = 0; i < given.items().size(); ++i) check_derived_node(given.items()[i], computed.items()[i]);
    return;
  }
  if (given.is_scalar() && computed.is_scalar() && given.text() == computed.text()) return;
  given.fail("value " + given.brief() + " is not what the loader computes (" + computed.brief() + ")" + why);
}

static void check_derived(const ConfigNode& given, const Scenario& s) {
  if (!given.is_map()) given.fail("expected a map, found " + given.brief());
  YAML::Emitter e;
  emit_derived(e, s);
  check_derived_node(given, ConfigNode::parse(e.c_str(), "<derived computed by the loader>"));
}

std::string to_string(ControllerLaw law) {
  switch (law) {
    case ControllerLaw::Dobc: return "dobc";
    case ControllerLaw::Robust: return "robust";
    case ControllerLaw::StateFeedback: return "state_feedback";
    case ControllerLaw::Component: return "component";
    case ControllerLaw::Fmu: return "fmu";
  }
  return "?";
}

std::vector<std::string> ControllerSettings::observers() const {
  std::vector<std::string> out;
  if (!observer.empty()) out.push_back(observer);
  out.insert(out.end(), standby_observers.begin(), standby_observers.end());
  return out;
}

std::string ControllerSettings::kind_name() const { return law == ControllerLaw::Component ? component : to_string(law); }

std::string to_string(Protection p) {
  switch (p) {
    case Protection::Encrypt: return "encrypt";
    case Protection::Payload: return "payload";
    case Protection::Sign: return "sign";
  }
  return "encrypt";
}

namespace {
const Eigen::MatrixXd& matrix_or_empty(const Params& values, const char* name) {
  static const Eigen::MatrixXd empty;
  return values.has(name) ? values.matrix(name) : empty;
}
}  // namespace

const Eigen::MatrixXd& ControllerSettings::K() const { return matrix_or_empty(values, "K"); }
const Eigen::MatrixXd& ObserverSettings::L() const { return matrix_or_empty(values, "L"); }

control::RobustDesign ControllerSettings::robust_design() const {
  return {values.number("epsilon"), values.matrix("Q"), values.matrix("D"), values.matrix("E")};
}

namespace sections {
namespace {

Section<Scenario> declare_top() {
  Section<Scenario> s("(top level)", "a scenario file; every section is declared below");
  s.key("name", {"name", "", "", "a letter, then letters, digits, '_' or '-' (at most 63)"}, "names the run and its output folder",
        [](const ConfigNode& n, Scenario& sc, const double&) {
          sc.name = as_string(n);
          check_name(n, sc.name);
        },
        [](YAML::Emitter& e, const Scenario& sc) { kv(e, "name", sc.name); })
      .required();
  s.key("description", {"text", "", "", ""}, "free text",
        [](const ConfigNode& n, Scenario& sc, const double&) { sc.description = as_string(n); },
        [](YAML::Emitter& e, const Scenario& sc) {
          if (!sc.description.empty()) kv(e, "description", sc.description);
        });
  s.key("time", {"section", "", "", "`time`"}, "h and T",
        [](const ConfigNode& n, Scenario& sc, const double&) { time().parse(n, sc.time, 0.0); },
        [](YAML::Emitter& e, const Scenario& sc) {
          e << YAML::Key << "time" << YAML::Value;
          time().emit(e, sc.time);
        })
      .required();
  s.key("plant", {"section", "", "", "`plant`"}, "the plant",
        [](const ConfigNode& n, Scenario& sc, const double&) {
          sc.plant.where = n.where();
          plant().parse(n, sc.plant, 0.0);
        },
        [](YAML::Emitter& e, const Scenario& sc) {
          e << YAML::Key << "plant" << YAML::Value;
          plant().emit(e, sc.plant);
        })
      .required();
  s.key("disturbance", {"section", "", "", "`disturbance`"}, "the disturbance's exosystem, or a source of one's own",
        [](const ConfigNode& n, Scenario& sc, const double&) {
          sc.disturbance.where = n.where();
          disturbance().parse(n, sc.disturbance, sc);
        },
        [](YAML::Emitter& e, const Scenario& sc) {
          e << YAML::Key << "disturbance" << YAML::Value;
          disturbance().emit(e, sc.disturbance);
        })
      .required();
  s.key("observers", {"map", "", "none", "NAME → `observers.NAME`"}, "the observers, by name",
        [](const ConfigNode& obs, Scenario& sc, const double&) {
          if (!obs.is_map()) obs.fail("expected a map of observer name → settings, found " + obs.brief());
          for (const auto& [name, node] : obs.entries()) {
            check_name(node, name);
            ObserverSettings o;
            o.name = name;
            o.where = node.where();
            observer().parse(node, o, sc);
            sc.observers.push_back(std::move(o));
          }
        },
        [](YAML::Emitter& e, const Scenario& sc) {
          if (sc.observers.empty()) return;
          e << YAML::Key << "observers" << YAML::Value << YAML::BeginMap;
          for (const auto& o : sc.observers) {
            e << YAML::Key << o.name << YAML::Value;
            observer().emit(e, o);
          }
          e << YAML::EndMap;
        });
  s.key("controllers", {"map", "", "", "NAME → `controllers.NAME`, at least one with launch: start"},
        "the controllers, by name (unlike the observers')",
        [](const ConfigNode& ctl, Scenario& sc, const double&) {
          if (!ctl.is_map() || ctl.entries().empty()) ctl.fail("expected a map of controller name → settings with at least one entry");
          for (const auto& [name, node] : ctl.entries()) {
            check_name(node, name);
            for (const auto& o : sc.observers) {
              if (o.name == name) node.fail("name '" + name + "' is used by an observer too; component names must be unique");
            }
            ControllerSettings c;
            c.name = name;
            c.where = node.where();
            controller().parse(node, c, sc);
            sc.controllers.push_back(std::move(c));
          }
        },
        [](YAML::Emitter& e, const Scenario& sc) {
          e << YAML::Key << "controllers" << YAML::Value << YAML::BeginMap;
          for (const auto& c : sc.controllers) {
            e << YAML::Key << c.name << YAML::Value;
            controller().emit(e, c);
          }
          e << YAML::EndMap;
        })
      .required();
  s.key("metrics", {"section", "", "its keys' defaults", "`metrics`"}, "what metrics.json measures",
        [](const ConfigNode& n, Scenario& sc, const double&) { metrics().parse(n, sc.metrics, sc.time.duration); },
        [](YAML::Emitter& e, const Scenario& sc) {
          e << YAML::Key << "metrics" << YAML::Value;
          metrics().emit(e, sc.metrics);
        });
  s.key("timeline", {"list", "", "none", "events (`timeline[]`)"}, "scripted events at step boundaries (docs/live-swap.md)",
        [](const ConfigNode& node, Scenario& sc, const double&) {
          if (!node.is_sequence()) node.fail("expected a list of events, found " + node.brief());
          for (const auto& item : node.items()) {
            TimelineEvent ev;
            event().parse(item, ev, sc);
            sc.timeline.push_back(std::move(ev));
          }
          std::stable_sort(sc.timeline.begin(), sc.timeline.end(), [](const auto& a, const auto& b) { return a.step < b.step; });
        },
        [](YAML::Emitter& e, const Scenario& sc) {
          if (sc.timeline.empty()) return;
          e << YAML::Key << "timeline" << YAML::Value << YAML::BeginSeq;
          for (const auto& ev : sc.timeline) event().emit(e, ev);
          e << YAML::EndSeq;
        });
  s.key("run", {"section", "", "its keys' defaults", "`run`"}, "how the loop runs",
        [](const ConfigNode& n, Scenario& sc, const double&) { run().parse(n, sc.run, sc.time.duration); },
        [](YAML::Emitter& e, const Scenario& sc) {
          e << YAML::Key << "run" << YAML::Value;
          run().emit(e, sc.run);
        });
  s.key("network", {"section", "", "every link perfect", "`network`"}, "modelled delay and loss (docs/networked.md)",
        [](const ConfigNode& n, Scenario& sc, const double&) {
          network().parse(n, sc.network, NetworkContext{sc.time.duration});
        },
        [](YAML::Emitter& e, const Scenario& sc) {
          if (sc.network.empty()) return;
          e << YAML::Key << "network" << YAML::Value;
          network().emit(e, sc.network);
        });
  s.key("signals", {"section", "", "x1, u1, … without units", "`signals`"}, "names and units of x, u, y, d, w (plots, tables, run.json)",
        [](const ConfigNode& n, Scenario& sc, const double&) { signals().parse(n, sc.signals, sc); },
        [](YAML::Emitter& e, const Scenario& sc) {
          if (sc.signals.empty()) return;
          e << YAML::Key << "signals" << YAML::Value;
          signals().emit(e, sc.signals);
        });
  s.key("derived", {"section", "", "", "what the loader computes"},
        "written into resolved scenarios (steps, eigenvalues, gains, certificates) and checked when read: every value "
        "must be what the loader computes (the design certificates excepted)",
        [](const ConfigNode& n, Scenario& sc, const double&) { check_derived(n, sc); },
        [](YAML::Emitter& e, const Scenario& sc) {
          e << YAML::Key << "derived" << YAML::Value;
          emit_derived(e, sc);
        });
  s.key("certificate", {"section", "", "", "any"}, "written by dobcsim-design into gains files; informational, ignored when read",
        [](const ConfigNode&, Scenario&, const double&) {}, [](YAML::Emitter&, const Scenario&) {});
  s.check([](const MapReader& top, Scenario& sc, const double&) {
    const auto& ctl = top.required("controllers");
    if (!sc.run.quality.max_latency_p99) sc.run.quality.max_latency_p99 = sc.time.step / 2;  // run.quality's default: h/2
    check_observer_lifetimes(sc, ctl, top.optional("timeline"));
    bool any_at_start = false;
    for (const auto& c : sc.controllers) any_at_start = any_at_start || c.launch == Launch::Start;
    if (!any_at_start) ctl.fail("at least one controller must have launch: start (the plant needs one from step 0)");
    if (const auto bytes = estimated_recording_bytes(sc); bytes > kMaxRecordingBytes) {
      top.required("time").find("duration")->fail(
          "the recording of " + std::to_string(sc.time.steps) + " steps would take about " +
          format_double(std::round(static_cast<double>(bytes) / 1e8) / 10) + " GB; at most " +
          std::to_string(kMaxRecordingBytes >> 30) + " GiB (a shorter duration or a longer step)");
    }
  });
  return s;
}

}  // namespace

const Section<Scenario>& top() {
  static const Section<Scenario> section = declare_top();
  return section;
}

}  // namespace sections

std::string scenario_key_reference() {
  using namespace sections;
  const std::string parts[] = {top().markdown(),       time().markdown(),     plant().markdown(),   term().markdown(),
                               integrator().markdown(), fmu().markdown(), disturbance().markdown(), observer().markdown(), controller().markdown(),
                               controller_fmu().markdown(),
                               design().markdown(),     event().markdown(),    event_disturbance().markdown(),
                               metrics().markdown(),    run().markdown(),      quality().markdown(),  network().markdown(), link().markdown(),
                               signals().markdown(), signal().markdown()};
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : "\n") + p;
  return out;
}


std::pair<std::uint64_t, std::uint64_t> Scenario::active_steps(const std::string& n) const {
  const std::uint64_t never = time.steps + 1;
  Launch launch = Launch::Start;
  bool found = false;
  for (const auto& c : controllers) {
    if (c.name == n) launch = c.launch, found = true;
  }
  for (const auto& o : observers) {
    if (o.name == n) launch = o.launch, found = true;
  }
  if (!found) throw std::out_of_range("no controller or observer named '" + n + "'");
  if (launch == Launch::Manual) return {0, never};
  std::uint64_t first = launch == Launch::Start ? 0 : never;
  for (const auto& e : timeline) {  // sorted by step
    if (e.target != n) continue;
    if (e.kind == TimelineEvent::Kind::Start && first == never) first = e.step;
    if ((e.kind == TimelineEvent::Kind::Stop || e.kind == TimelineEvent::Kind::Kill) && first != never && e.step >= first) {
      return {first, e.step};
    }
  }
  return {first, never};
}

std::string ObserverSettings::kind_name() const {
  switch (kind) {
    case ObserverKind::Disturbance: return "disturbance";
    case ObserverKind::FullOrder: return "full_order";
    case ObserverKind::Component: break;
  }
  return component;
}

const ObserverSettings& Scenario::observer(const std::string& n) const {
  for (const auto& o : observers) {
    if (o.name == n) return o;
  }
  throw std::out_of_range("the scenario has no observer named '" + n + "'");
}

const ControllerSettings& Scenario::controller(const std::string& n) const {
  for (const auto& c : controllers) {
    if (c.name == n) return c;
  }
  throw std::out_of_range("the scenario has no controller named '" + n + "'");
}

Scenario parse_scenario(const ConfigNode& root, const std::string& source) {
  Scenario s;
  s.source = source;
  sections::top().parse(root, s, 0.0);
  return s;
}

std::uint64_t estimated_recording_bytes(const Scenario& s) {
  constexpr std::uint64_t kNumberBytes = 25;
  const auto& m = s.plant.model;
  const auto q = static_cast<std::uint64_t>(s.disturbance.W.rows()), dims = static_cast<std::uint64_t>(s.disturbance.V.rows());
  const std::uint64_t numbers = 2 + static_cast<std::uint64_t>(m.states() + m.outputs() + 2 * m.inputs()) + dims + q +
                                s.observers.size() * (dims + q);
  std::uint64_t name = 0;
  for (const auto& c : s.controllers) name = std::max<std::uint64_t>(name, c.name.size() + 10);  // " (held)", a comma
  return (s.time.steps + 1) * (numbers * kNumberBytes + name + 1);
}

Scenario load_scenario(const std::string& path, const IncludePath& include_path) {
  return parse_scenario(ConfigNode::load_file(path, include_path), path);
}

void write_scenario(const Scenario& s, std::ostream& out) {
  YAML::Emitter e;
  sections::top().emit(e, s);
  if (!e.good()) throw std::runtime_error("writing the resolved scenario failed: " + e.GetLastError());
  out << "# Resolved scenario written by dobcsim: includes merged, defaults filled in, gains computed.\n"
      << "# Loading this file reproduces the run exactly. The 'derived' section is what the loader computes; it is\n"
      << "# checked when the file is read (remove it before editing the rest).\n"
      << e.c_str() << "\n";
}

void write_gains(const Scenario& s, std::ostream& out) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "controllers" << YAML::Value << YAML::BeginMap;
  for (const auto& c : s.controllers) {
    if (c.law == ControllerLaw::Robust || c.law == ControllerLaw::Component || c.law == ControllerLaw::Fmu) continue;
    e << YAML::Key << c.name << YAML::Value << YAML::BeginMap;
    kvm(e, "K", c.K());
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  e << YAML::Key << "observers" << YAML::Value << YAML::BeginMap;
  for (const auto& o : s.observers) {
    if (o.kind == ObserverKind::Component) continue;
    e << YAML::Key << o.name << YAML::Value << YAML::BeginMap;
    kvm(e, "L", o.L());
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  e << YAML::Key << "certificate" << YAML::Value << YAML::BeginMap;
  for (const auto& c : s.controllers) {
    if (!c.designed) continue;
    e << YAML::Key << ("controller_" + c.name) << YAML::Value << YAML::BeginMap;
    emit_certificate(e, *c.designed);
    e << YAML::EndMap;
  }
  for (const auto& o : s.observers) {
    if (!o.designed) continue;
    e << YAML::Key << ("observer_" + o.name) << YAML::Value << YAML::BeginMap;
    emit_certificate(e, *o.designed);
    e << YAML::EndMap;
  }
  e << YAML::EndMap << YAML::EndMap;
  out << "# Gains written by dobcsim from scenario '" << s.name << "'. Include this file from a scenario to use them;\n"
      << "# the certificate section is informational (ignored when read).\n"
      << e.c_str() << "\n";
}

}  // namespace dobcsim::config
