// The sections time, plant (with its nonlinear terms and integrator) and disturbance, declared once (section.h).
#include "scenario_sections.h"

#include <filesystem>

#include <cmath>
#include <limits>
#include <sstream>

namespace dobcsim::config::sections {
namespace {

using Ctx = double;

const Eigen::Index kNoDimension = -1;

// The shapes named in the reference: n states, m inputs, p outputs, q1/q2 columns of F01/F02.
void add_nonlinearity(Section<PlantSettings>& s, const std::string& F, const std::string& f, const std::string& U,
                      bool output) {
  // F: rows × q, f: q terms, U: q × n; the state channel (F01) has n rows, the output channel (F02) p.
  using M = model::PlantModel;
  const auto Fm = output ? &M::F02 : &M::F01;
  const auto fm = output ? &M::f02 : &M::f01;
  const auto Um = output ? &M::U2 : &M::U1;
  const std::string q = output ? "q2" : "q1";
  const std::string rows = output ? "p" : "n";
  s.key(F, {"matrix", "", "none (" + rows + " × 0)", rows + " × " + q},
        std::string("the matrix ") + f + " enters " + (output ? "y" : "ẋ") + " through",
        [Fm, output](const ConfigNode& n, PlantSettings& p, const Ctx&) {
          p.model.*Fm = as_matrix(n, output ? p.model.C0.rows() : p.model.A0.rows(), kNoDimension);
        },
        [F, Fm](YAML::Emitter& e, const PlantSettings& p) {
          if ((p.model.*Fm).cols() > 0) kvm(e, F, p.model.*Fm);
        })
      .otherwise([Fm, output](const MapReader&, PlantSettings& p, const Ctx&) {
        p.model.*Fm = Eigen::MatrixXd::Zero(output ? p.model.C0.rows() : p.model.A0.rows(), 0);
      });
  s.key(f, {"list of terms", "", "none", q + " terms (`" + s.name() + "." + f + "[]`)"},
        "terms, each adding to one component of " + f + "(x, t)",
        [F, Fm, fm](const ConfigNode& n, PlantSettings& p, const Ctx&) {
          if (!n.is_sequence()) n.fail("expected a list of terms, found " + n.brief());
          const auto cols = static_cast<int>((p.model.*Fm).cols());
          if (cols == 0 && !n.items().empty()) n.fail("needs " + F + ", the matrix it enters through (with a column per component)");
          std::vector<model::NonlinearTerm> terms;
          for (const auto& item : n.items()) {
            model::NonlinearTerm t;
            term().parse(item, t, TermShape{cols, static_cast<int>(p.model.A0.rows())});
            terms.push_back(t);
          }
          p.model.*fm = model::NonlinearFunction(cols, std::move(terms));
        },
        [f, Fm, fm](YAML::Emitter& e, const PlantSettings& p) {
          if ((p.model.*Fm).cols() == 0) return;
          e << YAML::Key << f << YAML::Value << YAML::BeginSeq;
          for (const auto& t : (p.model.*fm).terms()) {
            e << YAML::Flow;
            term().emit(e, t);
          }
          e << YAML::EndSeq;
        })
      .otherwise([Fm, fm](const MapReader&, PlantSettings& p, const Ctx&) {
        p.model.*fm = model::NonlinearFunction(static_cast<int>((p.model.*Fm).cols()), {});
      });
  s.key(U, {"matrix", "", "0 (required with terms)", q + " × n"},
        "Lipschitz weight: ‖" + f + "(x1) − " + f + "(x2)‖ ≤ ‖" + U + " (x1 − x2)‖ (Assumption 1, checked by sampling)",
        [Fm, Um](const ConfigNode& n, PlantSettings& p, const Ctx&) {
          p.model.*Um = as_matrix(n, (p.model.*Fm).cols(), p.model.A0.rows());
        },
        [U, Fm, Um](YAML::Emitter& e, const PlantSettings& p) {
          if ((p.model.*Fm).cols() > 0) kvm(e, U, p.model.*Um);
        })
      .otherwise([U, Fm, fm, Um](const MapReader& r, PlantSettings& p, const Ctx&) {
        p.model.*Um = Eigen::MatrixXd::Zero((p.model.*Fm).cols(), p.model.A0.rows());
        if (!(p.model.*fm).empty()) r.required(U);
      });
  s.check([f, U, fm, Um](const MapReader& r, PlantSettings& p, const Ctx&) {
    if (const auto v = model::lipschitz_violation(p.model.*fm, p.model.*Um)) {
      std::ostringstream os;
      os.precision(6);
      os << "does not bound " << f << " as Assumption 1 requires: at t = " << v->t << ", ‖f(x1) − f(x2)‖ = " << v->lhs
         << " > ‖" << U << "(x1 − x2)‖ = " << v->rhs;
      (r.optional(U) ? *r.optional(U) : r.node()).fail(os.str());
    }
  });
}

Section<PlantSettings> declare_plant() {
  Section<PlantSettings> s("plant", "model (1): ẋ = A0 x + F01 f01(x,t) + B0 (u + d), y = C0 x + F02 f02(x,t) + D0 d");
  s.key("component", {"name", "", "model (1)", "a name, a path"},
        std::string(kComponentDoc) + "; the keys below are then its nominal model (observers, designs)",
        [](const ConfigNode& n, PlantSettings& p, const Ctx&) {
          p.component = parse_component_ref(n);
          if (p.component.rfind("python:", 0) == 0) n.fail("a Python plant is not supported; write it in C++ (docs/sdk.md)");
        },
        [](YAML::Emitter& e, const PlantSettings& p) {
          if (!p.component.empty()) kv(e, "component", p.component);
        });
  params_key(s, "params apply to a plant with component:; model (1) takes its keys directly");
  s.key("A0", {"matrix", "", "", "n × n, n ≥ 1"}, "state matrix",
        [](const ConfigNode& n, PlantSettings& p, const Ctx&) {
          p.model.A0 = as_matrix(n);
          const auto rows = p.model.A0.rows();
          if (p.model.A0.cols() != rows || rows == 0) {
            n.fail("must be square and non-empty, is " + std::to_string(rows) + "×" + std::to_string(p.model.A0.cols()));
          }
        },
        [](YAML::Emitter& e, const PlantSettings& p) { kvm(e, "A0", p.model.A0); })
      .required();
  s.key("B0", {"matrix", "", "", "n × m, m ≥ 1"}, "input matrix: d enters with u",
        [](const ConfigNode& n, PlantSettings& p, const Ctx&) {
          p.model.B0 = as_matrix(n, p.model.A0.rows(), kNoDimension);
          if (p.model.B0.cols() == 0) n.fail("has no columns: the plant has no input");
        },
        [](YAML::Emitter& e, const PlantSettings& p) { kvm(e, "B0", p.model.B0); })
      .required();
  // F01 has n rows; F02 has C0's rows, so it is declared after C0 (keys are read in declaration order).
  add_nonlinearity(s, "F01", "f01", "U1", false);
  s.key("C0", {"matrix", "", "identity", "p × n"}, "output matrix",
        [](const ConfigNode& n, PlantSettings& p, const Ctx&) { p.model.C0 = as_matrix(n, kNoDimension, p.model.A0.rows()); },
        [](YAML::Emitter& e, const PlantSettings& p) { kvm(e, "C0", p.model.C0); })
      .otherwise([](const MapReader&, PlantSettings& p, const Ctx&) {
        p.model.C0 = Eigen::MatrixXd::Identity(p.model.A0.rows(), p.model.A0.rows());
      });
  s.key("D0", {"matrix", "", "0", "p × m"}, "feedthrough of d to y",
        [](const ConfigNode& n, PlantSettings& p, const Ctx&) { p.model.D0 = as_matrix(n, p.model.C0.rows(), p.model.B0.cols()); },
        [](YAML::Emitter& e, const PlantSettings& p) { kvm(e, "D0", p.model.D0); })
      .otherwise([](const MapReader&, PlantSettings& p, const Ctx&) {
        p.model.D0 = Eigen::MatrixXd::Zero(p.model.C0.rows(), p.model.B0.cols());
      });
  add_nonlinearity(s, "F02", "f02", "U2", true);
  s.key("x0", {"vector", "state units", "", "n entries"}, "x(0)",
        [](const ConfigNode& n, PlantSettings& p, const Ctx&) { p.x0 = as_vector(n, p.model.A0.rows()); },
        [](YAML::Emitter& e, const PlantSettings& p) { kvv(e, "x0", p.x0); })
      .required();
  s.key("integrator", {"section", "", "its keys' defaults", "`plant.integrator`"}, "how the plant is integrated (CVODE or ARKODE)",
        [](const ConfigNode& n, PlantSettings& p, const Ctx&) { integrator().parse(n, p.integrator, 0.0); },
        [](YAML::Emitter& e, const PlantSettings& p) {
          e << YAML::Key << "integrator" << YAML::Value;
          integrator().emit(e, p.integrator);
        });
  s.key("fmu", {"section", "", "none: model (1) runs", "`plant.fmu`"},
        "an FMU (FMI 2.0 or 3.0) as the plant that runs; the keys above stay the nominal model (docs/fmi.md)",
        [](const ConfigNode& n, PlantSettings& p, const Ctx&) {
          if (!p.component.empty()) n.fail("a plant is either a component or an FMU, not both (it has component: " + p.component + ")");
          FmuSettings f;
          f.where = n.where();
          fmu().parse(n, f, 0.0);
          if (static_cast<Eigen::Index>(f.state.size()) > p.model.A0.rows()) {
            n.fail("state names " + std::to_string(f.state.size()) + " FMU variables for the plant's " +
                   std::to_string(p.model.A0.rows()) + " states");
          }
          p.fmu = std::move(f);
        },
        [](YAML::Emitter& e, const PlantSettings& p) {
          if (!p.fmu) return;
          e << YAML::Key << "fmu" << YAML::Value;
          fmu().emit(e, *p.fmu);
        });
  cpu_key(s);
  s.check([](const MapReader& r, PlantSettings& p, const Ctx&) {
    try {
      p.model.validate();
    } catch (const std::invalid_argument& e) {
      r.node().fail(e.what());
    }
  });
  return s;
}

using TermSection = Section<model::NonlinearTerm, TermShape>;

// A term's key that only some kinds take: refused for the others, required for them where `needed`.
void kind_specific(TermSection& s, const std::string& key, double model::NonlinearTerm::*field, model::TermKind kind,
                   const std::string& kind_name, KeyDoc doc, std::string description, bool positive) {
  doc.default_text = "required (" + kind_name + ")";
  s.key(key, std::move(doc), std::move(description) + " (" + kind_name + " only)",
        [=](const ConfigNode& n, model::NonlinearTerm& t, const TermShape&) {
          if (t.kind != kind) n.fail("only " + kind_name + " terms take " + key);
          t.*field = positive ? as_double_in(n, 0.0, 1e300, true) : as_double(n);
        },
        [=](YAML::Emitter& e, const model::NonlinearTerm& t) {
          if (t.kind == kind) kvd(e, key, t.*field);
        })
      .otherwise([=](const MapReader& r, model::NonlinearTerm& t, const TermShape&) {
        if (t.kind == kind) r.required(key);
      });
}

TermSection declare_term() {
  using model::TermKind;
  TermSection s("plant.f01[], plant.f02[]",
                "a term adds amplitude × g(x_state, t) to component `component` of f (indices 1-based)");
  s.key("kind", {"choice", "", "", model::term_kind_names()},
        "sin_time_state: a sin(ωt+φ) x_j; state: a x_j; sin_state: a sin x_j; tanh_state: a tanh x_j; saturation: "
        "a clamp(x_j, ±limit); random_time_state: a F(t) x_j, F piecewise constant on [mΔ, (m+1)Δ), each level uniform "
        "on [−1, 1] and a pure function of (seed, m) (the paper's \\|F(t)\\| ≤ 1 as a seeded realisation, docs/sweeps.md)",
        [](const ConfigNode& n, model::NonlinearTerm& t, const TermShape& shape) {
          const auto kind = model::term_kind_from_string(as_string(n));
          if (!kind) n.fail("unknown term kind " + n.brief() + " (expected one of: " + model::term_kind_names() + ")");
          t.kind = *kind;
          if (shape.q == 0) n.fail("a nonlinear term needs a column of its F matrix to enter through; F has no columns");
        },
        [](YAML::Emitter& e, const model::NonlinearTerm& t) { kv(e, "kind", std::string(model::to_string(t.kind))); })
      .required();
  s.key("component", {"integer", "", "", "1 ≤ v ≤ q"}, "the component of f it adds to",
        [](const ConfigNode& n, model::NonlinearTerm& t, const TermShape& shape) {
          t.component = static_cast<int>(as_int(n, 1, shape.q)) - 1;
        },
        [](YAML::Emitter& e, const model::NonlinearTerm& t) { kv(e, "component", t.component + 1); })
      .required();
  s.key("state", {"integer", "", "", "1 ≤ v ≤ n"}, "the state x_j it depends on",
        [](const ConfigNode& n, model::NonlinearTerm& t, const TermShape& shape) {
          t.state = static_cast<int>(as_int(n, 1, shape.n)) - 1;
        },
        [](YAML::Emitter& e, const model::NonlinearTerm& t) { kv(e, "state", t.state + 1); })
      .required();
  s.key("amplitude", {"number", "", format_double(model::NonlinearTerm{}.amplitude), "finite"}, "a",
        [](const ConfigNode& n, model::NonlinearTerm& t, const TermShape&) { t.amplitude = as_double(n); },
        [](YAML::Emitter& e, const model::NonlinearTerm& t) { kvd(e, "amplitude", t.amplitude); });
  kind_specific(s, "omega", &model::NonlinearTerm::omega, TermKind::SinTimeState, "sin_time_state", {"number", "rad/s", "", "finite"},
                "ω", false);
  s.key("phase", {"number", "rad", "0", "finite"}, "φ (sin_time_state only)",
        [](const ConfigNode& n, model::NonlinearTerm& t, const TermShape&) {
          if (t.kind != TermKind::SinTimeState) n.fail("only sin_time_state terms take phase");
          t.phase = as_double(n);
        },
        [](YAML::Emitter& e, const model::NonlinearTerm& t) {
          if (t.kind == TermKind::SinTimeState) kvd(e, "phase", t.phase);
        });
  kind_specific(s, "limit", &model::NonlinearTerm::limit, TermKind::Saturation, "saturation", {"number", "state units", "", "0 < v"},
                "the clamp's level", true);
  kind_specific(s, "period", &model::NonlinearTerm::period, TermKind::RandomTimeState, "random_time_state",
                {"number", "s", "", "0 < v"}, "Δ, how long each level of F(t) holds", true);
  s.key("seed", {"integer", "", "required (random_time_state)", "0 ≤ v < 2^63"},
        "the realisation of F(t) (random_time_state only)",
        [](const ConfigNode& n, model::NonlinearTerm& t, const TermShape&) {
          if (t.kind != TermKind::RandomTimeState) n.fail("only random_time_state terms take seed");
          t.seed = static_cast<std::uint64_t>(as_int(n, 0, std::numeric_limits<std::int64_t>::max()));
        },
        [](YAML::Emitter& e, const model::NonlinearTerm& t) {
          if (t.kind == TermKind::RandomTimeState) kv(e, "seed", t.seed);
        })
      .otherwise([](const MapReader& r, model::NonlinearTerm& t, const TermShape&) {
        if (t.kind == TermKind::RandomTimeState) r.required("seed");
      });
  return s;
}

Section<DisturbanceSettings, Scenario> declare_disturbance() {
  using D = DisturbanceSettings;
  Section<D, Scenario> s("disturbance", "the exosystem (2): ẇ = W w, d = V w");
  s.key("component", {"name", "", "the exosystem", "a name, a path"},
        std::string(kComponentDoc) + "; W, V, w0 are then the model the observers use",
        [](const ConfigNode& n, D& d, const Scenario&) {
          d.component = parse_component_ref(n);
          if (d.component.rfind("python:", 0) == 0) n.fail("a Python disturbance is not supported; write it in C++ (docs/sdk.md)");
        },
        [](YAML::Emitter& e, const D& d) {
          if (!d.component.empty()) kv(e, "component", d.component);
        });
  params_key(s, "params apply to a disturbance with component:; the exosystem takes W, V, w0 directly");
  s.key("W", {"matrix", "1/s", "", "q × q, q ≥ 1"}, "the exosystem's matrix",
        [](const ConfigNode& n, D& d, const Scenario&) {
          d.W = as_matrix(n);
          if (d.W.rows() != d.W.cols() || d.W.rows() == 0) n.fail("must be square and non-empty");
        },
        [](YAML::Emitter& e, const D& d) { kvm(e, "W", d.W); })
      .required();
  s.key("V", {"matrix", "", "", "m × q"}, "d = V w",
        [](const ConfigNode& n, D& d, const Scenario& sc) {
          d.V = as_matrix(n);
          require_shape(n, d.V, sc.plant.model.inputs(), d.W.rows(), "(columns of B0: d enters with u) × (rows of W)");
        },
        [](YAML::Emitter& e, const D& d) { kvm(e, "V", d.V); })
      .required();
  s.key("w0", {"vector", "", "", "q entries"}, "w(0)",
        [](const ConfigNode& n, D& d, const Scenario&) { d.w0 = as_vector(n, d.W.rows()); },
        [](YAML::Emitter& e, const D& d) { kvv(e, "w0", d.w0); })
      .required();
  s.key("batch", {"integer", "", std::to_string(D{}.batch), "1 ≤ v ≤ 1000"}, "samples per dobcsim/disturbance message",
        [](const ConfigNode& n, D& d, const Scenario&) { d.batch = static_cast<int>(as_int(n, 1, 1000)); },
        [](YAML::Emitter& e, const D& d) { kv(e, "batch", d.batch); });
  s.key("lookahead", {"integer", "samples", std::to_string(D{}.lookahead), "batch ≤ v ≤ 100000"},
        "how far the generator may be ahead of the plant; it learns the plant's step from its 5 Hz heartbeat, so this "
        "caps steps/s at ≈ 5 × lookahead",
        [](const ConfigNode& n, D& d, const Scenario&) { d.lookahead = static_cast<int>(as_int(n, d.batch, 100000)); },
        [](YAML::Emitter& e, const D& d) { kv(e, "lookahead", d.lookahead); });
  cpu_key(s);
  s.check([](const MapReader& r, D& d, const Scenario&) {
    if (d.lookahead < d.batch) {
      r.node().fail("lookahead (" + std::to_string(d.lookahead) + ") must be at least batch (" + std::to_string(d.batch) + ")");
    }
  });
  return s;
}

}  // namespace

const Section<TimeSettings>& time() {
  static const Section<TimeSettings> section = [] {
    Section<TimeSettings> s("time", "the sample interval and the run's length; a run has N = T/h steps, samples k = 0..N");
    s.number("step", &TimeSettings::step, "s", "h, the sample interval (the plant's zero-order hold)", Bound::above(0.0),
             Bound::at_most(3600.0))
        .required()
        .number("duration", &TimeSettings::duration, "s",
                "T, a whole number of steps; at most 10^8 steps and a recording of at most 4 GiB (checked at load)",
                Bound::above(0.0), Bound::at_most(1e7))
        .required()
        .check([](const MapReader& r, TimeSettings& t, const double&) {
          const double n = std::round(t.duration / t.step);
          if (std::abs(n * t.step - t.duration) > 1e-9 * t.duration || n < 1) {
            r.required("duration").fail("duration " + format_double(t.duration) + " s is not a whole number of steps of " +
                                        format_double(t.step) + " s");
          }
          if (n > static_cast<double>(kMaxSteps)) {
            r.required("duration").fail("duration " + format_double(t.duration) + " s at step " + format_double(t.step) +
                                        " s is " + format_double(n) + " steps; a run may have at most " +
                                        std::to_string(kMaxSteps) + " (10^8) steps");
          }
          t.steps = static_cast<std::uint64_t>(n);
        });
    return s;
  }();
  return section;
}

const Section<PlantSettings>& plant() {
  static const Section<PlantSettings> section = declare_plant();
  return section;
}

const Section<model::NonlinearTerm, TermShape>& term() {
  static const TermSection section = declare_term();
  return section;
}

const Section<sim::IntegratorOptions>& integrator() {
  static const Section<sim::IntegratorOptions> section = [] {
    Section<sim::IntegratorOptions> r("plant.integrator", "the SUNDIALS integrator of the plant over each sample interval");
    r.choice("method", &sim::IntegratorOptions::method,
             {{"bdf", sim::IntegrationMethod::Bdf}, {"adams", sim::IntegrationMethod::Adams}, {"dopri5", sim::IntegrationMethod::Dopri5}},
             "bdf: CVODE BDF + dense Newton (stiff-safe); adams: CVODE Adams + fixed point (non-stiff); dopri5: ARKODE "
             "explicit Dormand-Prince 5(4), adaptive (non-stiff; restarts at full order at each sample: the cheapest)")
        .number("rtol", &sim::IntegratorOptions::rtol, "1", "relative tolerance", Bound::above(0.0), Bound::at_most(0.1))
        .number("atol", &sim::IntegratorOptions::atol, "state units", "absolute tolerance", Bound::above(0.0), Bound::at_most(1.0))
        .integer("max_steps", &sim::IntegratorOptions::max_steps, "internal steps allowed per sample interval", 1, 100000000);
    return r;
  }();
  return section;
}

const Section<DisturbanceSettings, Scenario>& disturbance() {
  static const Section<DisturbanceSettings, Scenario> section = declare_disturbance();
  return section;
}

namespace {
// One FMU variable name: what modelDescription.xml calls it (FMI 2 arrays as `x[1]` … are named by their stem, `x`).
std::string fmu_name(const ConfigNode& n) {
  const std::string v = as_string(n);
  if (v.empty() || v.size() > 1024) n.fail("expected the name of an FMU variable, found '" + v + "'");
  return v;
}
std::vector<std::string> fmu_names(const ConfigNode& n) {
  std::vector<std::string> out;
  if (!n.is_sequence()) return {fmu_name(n)};
  if (n.items().empty()) n.fail("expected an FMU variable's name or a list of them");
  for (const auto& item : n.items()) out.push_back(fmu_name(item));
  return out;
}
// `parameters:` of plant.fmu and controllers.NAME.fmu: FMU variable → number, vector or matrix, in the order written.
void parse_fmu_parameters(const ConfigNode& n, std::vector<FmuSettings::Parameter>& out) {
  using P = FmuSettings::Parameter;
  if (n.is_null()) return;
  if (!n.is_map()) n.fail("expected a map of FMU variable names to values, found " + n.brief());
  for (const auto& [name, v] : n.entries()) {
    P p;
    p.name = name;
    p.where = v.where();
    if (v.is_scalar()) {
      p.value = Eigen::MatrixXd::Constant(1, 1, as_entry(v));
    } else if (v.is_sequence() && !v.items().empty() && v.items().front().is_scalar()) {
      p.value = as_vector(v);
      p.shape = P::Shape::Vector;
    } else {
      p.value = as_matrix(v);
      p.shape = P::Shape::Matrix;
    }
    out.push_back(std::move(p));
  }
}
void emit_fmu_parameters(YAML::Emitter& e, const std::vector<FmuSettings::Parameter>& parameters) {
  using P = FmuSettings::Parameter;
  if (parameters.empty()) return;
  e << YAML::Key << "parameters" << YAML::Value << YAML::BeginMap;
  for (const auto& p : parameters) {
    if (p.shape == P::Shape::Scalar) {
      kvd(e, p.name, p.value(0, 0));
    } else if (p.shape == P::Shape::Vector) {
      kvv(e, p.name, p.value.col(0));
    } else {
      kvm(e, p.name, p.value);
    }
  }
  e << YAML::EndMap;
}
// `path:` of an FMU section: made absolute, relative to the file that says it; the file must exist.
std::string parse_fmu_path(const ConfigNode& n) {
  const std::string v = as_string(n);
  if (v.empty()) n.fail("expected the path of a .fmu file");
  const std::filesystem::path base = n.where().file ? std::filesystem::path(*n.where().file).parent_path() : std::filesystem::path();
  const auto file = std::filesystem::path(v).is_absolute() ? std::filesystem::path(v)
                                                           : std::filesystem::absolute(base / v).lexically_normal();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) n.fail("no FMU file " + file.string());
  return file.string();
}
void emit_names(YAML::Emitter& e, const std::string& key, const std::vector<std::string>& names) {
  if (names.empty()) return;
  e << YAML::Key << key << YAML::Value;
  if (names.size() == 1) {
    e << names.front();
    return;
  }
  e << YAML::Flow << YAML::BeginSeq;
  for (const auto& v : names) e << v;
  e << YAML::EndSeq;
}
}  // namespace

const Section<FmuSettings>& fmu() {
  static const Section<FmuSettings> section = [] {
    using F = FmuSettings;
    Section<F> s("plant.fmu", "an FMU as the plant that runs: the truth the nominal model (A0, B0, …) is tried on");
    s.key("path", {"path", "", "", "a .fmu file"}, "the FMU, relative to this file (unpacked into a temporary folder per run)",
          [](const ConfigNode& n, F& f, const double&) { f.path = parse_fmu_path(n); },
          [](YAML::Emitter& e, const F& f) { kv(e, "path", f.path); })
        .required();
    s.key("interface", {"choice", "", "model-exchange where offered", "model-exchange \\| co-simulation"},
          "model-exchange: the plant's integrator (plant.integrator) integrates the FMU's derivatives and handles its "
          "state events; co-simulation: the FMU steps itself (doStep, `substeps` per sample)",
          [](const ConfigNode& n, F& f, const double&) {
            f.interface = as_choice(n, {"model-exchange", "co-simulation"}) == "model-exchange" ? F::Interface::ModelExchange
                                                                                                : F::Interface::CoSimulation;
          },
          [](YAML::Emitter& e, const F& f) {
            if (f.interface != F::Interface::Auto) {
              kv(e, "interface", std::string(f.interface == F::Interface::ModelExchange ? "model-exchange" : "co-simulation"));
            }
          });
    s.key("parameters", {"map", "", "{}", "FMU variable → number, vector or matrix"},
          "values set by name before the FMU's initialization (FMI 3 structural parameters first, in configuration "
          "mode): parameters, start values of states and inputs; vectors and matrices row-major",
          [](const ConfigNode& n, F& f, const double&) { parse_fmu_parameters(n, f.parameters); },
          [](YAML::Emitter& e, const F& f) { emit_fmu_parameters(e, f.parameters); });
    s.key("inputs", {"map", "", "{u: u+d}", "FMU input → u \\| d \\| u+d"},
          "what drives each FMU input (m entries each): the control u, the disturbance d, or u + d as model (1) has it",
          [](const ConfigNode& n, F& f, const double&) {
            if (n.is_map() && n.entries().empty()) return;  // {}: an FMU with no input (the loop's u is not applied)
            if (!n.is_map()) n.fail("expected a map of FMU inputs to u, d or u+d ({} for none), found " + n.brief());
            for (const auto& [name, v] : n.entries()) {
              const std::string src = as_choice(v, {"u", "d", "u+d"});
              f.inputs.push_back({name, src == "u" ? F::Input::Source::U : src == "d" ? F::Input::Source::D : F::Input::Source::UPlusD,
                                  v.where()});
            }
          },
          [](YAML::Emitter& e, const F& f) {
            e << YAML::Key << "inputs" << YAML::Value << YAML::Flow << YAML::BeginMap;
            for (const auto& in : f.inputs) {
              kv(e, in.name, std::string(in.source == F::Input::Source::U ? "u" : in.source == F::Input::Source::D ? "d" : "u+d"));
            }
            e << YAML::EndMap;
          })
        .otherwise([](const MapReader& r, F& f, const double&) { f.inputs.push_back({"u", F::Input::Source::UPlusD, r.node().where()}); });
    s.key("state", {"name or list", "", "", "FMU variables, n entries in all"},
          "the FMU variables whose values, in order, are the loop's state x (what state feedback and the observers get)",
          [](const ConfigNode& n, F& f, const double&) {
            f.state = fmu_names(n);
            f.where_state = n.where();
          },
          [](YAML::Emitter& e, const F& f) { emit_names(e, "state", f.state); })
        .required();
    s.key("output", {"name or list", "", "y = C0 x + F02 f02 + D0 d", "FMU variables, p entries in all"},
          "the FMU variables that are the plant's output y; without it, y comes from the nominal model's output map",
          [](const ConfigNode& n, F& f, const double&) {
            f.output = fmu_names(n);
            f.where_output = n.where();
          },
          [](YAML::Emitter& e, const F& f) { emit_names(e, "output", f.output); });
    s.integer("substeps", &F::substeps, "co-simulation: doStep calls per sample interval", 1, 1000000);
    s.key("logging", {"bool", "", "false", "true \\| false"}, "the FMU's debug logging (its messages go to the plant's log)",
          [](const ConfigNode& n, F& f, const double&) { f.logging = as_bool(n); },
          [](YAML::Emitter& e, const F& f) {
            if (f.logging) kv(e, "logging", true);
          });
    return s;
  }();
  return section;
}

const Section<ControllerFmuSettings>& controller_fmu() {
  static const Section<ControllerFmuSettings> section = [] {
    using F = ControllerFmuSettings;
    Section<F> s("controllers.NAME.fmu",
                 "a co-simulation FMU (FMI 2.0 or 3.0) as the control law: at sample k, doStep(t_{k−1}, h) if it has "
                 "stepped before, then x_k into its `state` inputs and u_k from its `output` variables (docs/fmi.md)");
    s.key("path", {"path", "", "", "a .fmu file"}, "the FMU, relative to this file (unpacked into a temporary folder per run)",
          [](const ConfigNode& n, F& f, const double&) { f.path = parse_fmu_path(n); },
          [](YAML::Emitter& e, const F& f) { kv(e, "path", f.path); })
        .required();
    s.key("parameters", {"map", "", "{}", "FMU variable → number, vector or matrix"},
          "values set by name before the FMU's initialization (FMI 3 structural parameters first, in configuration "
          "mode); vectors and matrices row-major",
          [](const ConfigNode& n, F& f, const double&) { parse_fmu_parameters(n, f.parameters); },
          [](YAML::Emitter& e, const F& f) { emit_fmu_parameters(e, f.parameters); });
    s.key("state", {"name or list", "", "x", "FMU inputs, n entries in all"},
          "the FMU inputs that take the measured state x_k, in order",
          [](const ConfigNode& n, F& f, const double&) {
            f.state = fmu_names(n);
            f.where_state = n.where();
          },
          [](YAML::Emitter& e, const F& f) { emit_names(e, "state", f.state); })
        .otherwise([](const MapReader& r, F& f, const double&) { f.where_state = r.node().where(); });
    s.key("output", {"name or list", "", "u", "FMU outputs, m entries in all"}, "the FMU variables whose values, in order, are u_k",
          [](const ConfigNode& n, F& f, const double&) {
            f.output = fmu_names(n);
            f.where_output = n.where();
          },
          [](YAML::Emitter& e, const F& f) { emit_names(e, "output", f.output); })
        .otherwise([](const MapReader& r, F& f, const double&) { f.where_output = r.node().where(); });
    s.key("logging", {"bool", "", "false", "true \\| false"}, "the FMU's debug logging (its messages go to the controller's log)",
          [](const ConfigNode& n, F& f, const double&) { f.logging = as_bool(n); },
          [](YAML::Emitter& e, const F& f) {
            if (f.logging) kv(e, "logging", true);
          });
    return s;
  }();
  return section;
}

}  // namespace dobcsim::config::sections
