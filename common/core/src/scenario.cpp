#include "dobcsim/config/scenario.h"

#include "section.h"

#include "dobcsim/config/readers.h"
#include "network_config.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <ostream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace dobcsim::config {
namespace {

// The flat sections, declared once (section.h): parsing, the resolved scenario and the docs' key reference.
const Section<RunSettings>& run_section() {
  static const Section<RunSettings> section = [] {
    Section<RunSettings> r("run", "how the loop is run and supervised; only `mode` and `bumpless_time` change results");
    r.choice("mode", &RunSettings::mode, {{"lockstep", RunMode::Lockstep}, {"realtime", RunMode::Realtime}},
             "lockstep: deterministic; realtime: the plant is paced by the wall clock at 1/h")
        .number("bumpless_time", &RunSettings::bumpless_time, "s",
                "after the plant changes controller, the jump in u is blended out over this time (0: abrupt)",
                Bound::at_least(0.0), Bound::T())
        .number("start_timeout", &RunSettings::start_timeout, "s", "wall clock for every component to start and match",
                Bound::above(0.0), Bound::at_most(3600.0))
        .number("stall_timeout", &RunSettings::stall_timeout, "s", "wall clock without a recorded step before the run is stopped",
                Bound::above(0.0), Bound::at_most(3600.0))
        .number("resend_period", &RunSettings::resend_period, "s",
                "wall clock before a waiting component re-sends its latest sample", Bound::at_least(1e-4), Bound::at_most(10.0))
        .number("divergence_limit", &RunSettings::divergence_limit, "state units",
                "the run stops, failed, \"the loop diverged …\", once some \\|x_i\\| exceeds this", Bound::above(0.0),
                Bound::at_most(1e300))
        .choice("security", &RunSettings::security, {{"on", true}, {"off", false}},
                "DDS Security: a CA per run, least-privilege grants (docs/security.md)")
        .integer("priority", &RunSettings::priority,
                 "realtime: SCHED_FIFO priority of every component (0: the default scheduler; refused → a note, not an error)",
                 0, 99)
        .choice("lock_memory", &RunSettings::lock_memory, {{"on", true}, {"off", false}},
                "realtime: mlockall every component's memory (no page faults on the step path)");
    return r;
  }();
  return section;
}

const Section<MetricsSettings>& metrics_section() {
  static const Section<MetricsSettings> section = [] {
    Section<MetricsSettings> r("metrics", "the windows of metrics.json");
    r.number("window_start", &MetricsSettings::window_start, "s", "peak and RMS of each state and input over [window_start, T]",
             Bound::at_least(0.0), Bound::T())
        .number("estimate_window", &MetricsSettings::estimate_window, "s", "max \\|d − d̂\\| over [T − estimate_window, T]",
                Bound::above(0.0), Bound::T());
    return r;
  }();
  return section;
}

const Section<sim::IntegratorOptions>& integrator_section() {
  static const Section<sim::IntegratorOptions> section = [] {
    Section<sim::IntegratorOptions> r("plant.integrator", "CVODE, which integrates the plant over each sample interval");
    r.choice("method", &sim::IntegratorOptions::method, {{"bdf", sim::IntegrationMethod::Bdf}, {"adams", sim::IntegrationMethod::Adams}},
             "bdf: BDF + dense Newton (stiff-safe); adams: Adams + fixed point (non-stiff, cheaper)")
        .number("rtol", &sim::IntegratorOptions::rtol, "1", "relative tolerance", Bound::above(0.0), Bound::at_most(0.1))
        .number("atol", &sim::IntegratorOptions::atol, "state units", "absolute tolerance", Bound::above(0.0), Bound::at_most(1.0))
        .integer("max_steps", &sim::IntegratorOptions::max_steps, "internal steps allowed per sample interval", 1, 100000000);
    return r;
  }();
  return section;
}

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

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& M) { return Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues(); }
bool hurwitz(const Eigen::MatrixXd& M) { return eigenvalues(M).real().maxCoeff() < 0.0; }

void check_name(const ConfigNode& node, const std::string& name) {
  static const std::regex ok("^[A-Za-z][A-Za-z0-9_-]{0,62}$");
  for (const char* reserved : {"plant", "disturbance", "runner"}) {
    if (name == reserved) node.fail("name '" + name + "' is reserved for the " + reserved + "; choose another");
  }
  if (!std::regex_match(name, ok)) {
    node.fail("name '" + name + "' is not valid; expected a letter then letters, digits, '_' or '-' (at most 63)");
  }
}

TimeSettings parse_time(const ConfigNode& node) {
  MapReader r(node, {"step", "duration"});
  TimeSettings t;
  t.step = as_double_in(r.required("step"), 0.0, 3600.0, true);
  t.duration = as_double_in(r.required("duration"), 0.0, 1e7, true);
  const double n = std::round(t.duration / t.step);
  if (std::abs(n * t.step - t.duration) > 1e-9 * t.duration || n < 1) {
    r.required("duration").fail("duration " + format_double(t.duration) + " s is not a whole number of steps of " +
                                format_double(t.step) + " s");
  }
  if (n > static_cast<double>(kMaxSteps)) {
    r.required("duration").fail("duration " + format_double(t.duration) + " s at step " + format_double(t.step) + " s is " +
                                format_double(n) + " steps; a run may have at most " + std::to_string(kMaxSteps) +
                                " (10^8) steps");
  }
  t.steps = static_cast<std::uint64_t>(n);
  r.finish();
  return t;
}

model::NonlinearTerm parse_term(const ConfigNode& node, int q, int n) {
  MapReader r(node, {"kind", "component", "state", "amplitude", "omega", "phase", "limit", "period", "seed"});
  model::NonlinearTerm term;
  const auto& kind_node = r.required("kind");
  const auto kind = model::term_kind_from_string(as_string(kind_node));
  if (!kind) kind_node.fail("unknown term kind " + kind_node.brief() + " (expected one of: " + model::term_kind_names() + ")");
  term.kind = *kind;
  if (q == 0) node.fail("a nonlinear term needs a column of its F matrix to enter through; F has no columns");
  term.component = static_cast<int>(as_int(r.required("component"), 1, q)) - 1;
  term.state = static_cast<int>(as_int(r.required("state"), 1, n)) - 1;
  if (const auto* a = r.optional("amplitude")) term.amplitude = as_double(*a);
  const bool timed = term.kind == model::TermKind::SinTimeState;
  if (const auto* w = r.optional("omega")) {
    if (!timed) w->fail("only sin_time_state terms take omega");
    term.omega = as_double(*w);
  } else if (timed) {
    r.required("omega");
  }
  if (const auto* p = r.optional("phase")) {
    if (!timed) p->fail("only sin_time_state terms take phase");
    term.phase = as_double(*p);
  }
  if (const auto* l = r.optional("limit")) {
    if (term.kind != model::TermKind::Saturation) l->fail("only saturation terms take limit");
    term.limit = as_double_in(*l, 0.0, 1e300, true);
  } else if (term.kind == model::TermKind::Saturation) {
    r.required("limit");
  }
  const bool random = term.kind == model::TermKind::RandomTimeState;
  if (const auto* d = r.optional("period")) {
    if (!random) d->fail("only random_time_state terms take period");
    term.period = as_double_in(*d, 0.0, 1e300, true);
  } else if (random) {
    r.required("period");
  }
  if (const auto* sd = r.optional("seed")) {
    if (!random) sd->fail("only random_time_state terms take seed");
    term.seed = static_cast<std::uint64_t>(as_int(*sd, 0, std::numeric_limits<std::int64_t>::max()));
  } else if (random) {
    r.required("seed");
  }
  r.finish();
  return term;
}

// One nonlinear channel: F (rows × q), f (q terms), U (q × n) with Assumption 1 checked by sampling.
void parse_nonlinearity(const MapReader& r, const char* F_key, const char* f_key, const char* U_key, Eigen::Index rows,
                        Eigen::Index n, Eigen::MatrixXd& F, model::NonlinearFunction& f, Eigen::MatrixXd& U) {
  F = Eigen::MatrixXd::Zero(rows, 0);
  if (const auto* node = r.optional(F_key)) F = as_matrix(*node, rows, -1);
  const auto q = F.cols();
  std::vector<model::NonlinearTerm> terms;
  if (const auto* node = r.optional(f_key)) {
    if (!node->is_sequence()) node->fail("expected a list of terms, found " + node->brief());
    if (r.optional(F_key) == nullptr) node->fail(std::string("needs ") + F_key + ", the matrix it enters through");
    for (const auto& item : node->items()) terms.push_back(parse_term(item, static_cast<int>(q), static_cast<int>(n)));
  }
  f = model::NonlinearFunction(static_cast<int>(q), std::move(terms));
  U = Eigen::MatrixXd::Zero(q, n);
  if (const auto* node = r.optional(U_key)) {
    U = as_matrix(*node, q, n);
  } else if (!f.empty()) {
    r.required(U_key);
  }
  if (const auto v = model::lipschitz_violation(f, U)) {
    std::ostringstream os;
    os.precision(6);
    os << "does not bound " << f_key << " as Assumption 1 requires: at t = " << v->t << ", ‖f(x1) − f(x2)‖ = " << v->lhs
       << " > ‖" << U_key << "(x1 − x2)‖ = " << v->rhs;
    (r.optional(U_key) ? *r.optional(U_key) : r.node()).fail(os.str());
  }
}

std::string parse_component_ref(const ConfigNode& node);

// `cpu: N` of a component's section: the CPU the runner pins its process to (whether this machine has it is
// checked by the runner, which may run elsewhere than where the scenario was written); absent: -1, not pinned.
std::int32_t parse_cpu(MapReader& r) {
  const auto* c = r.optional("cpu");
  return c != nullptr ? static_cast<std::int32_t>(as_int(*c, 0, kMaxCpu)) : -1;
}

PlantSettings parse_plant(const ConfigNode& node) {
  MapReader r(node, {"component", "params", "A0", "B0", "F01", "f01", "U1", "C0", "D0", "F02", "f02", "U2", "x0", "integrator", "cpu"});
  PlantSettings p;
  p.where = node.where();
  p.cpu = parse_cpu(r);
  if (const auto* comp = r.optional("component")) {
    p.component = parse_component_ref(*comp);
    if (p.component.rfind("python:", 0) == 0) comp->fail("a Python plant is not supported; write it in C++ (docs/sdk.md)");
  }
  if (const auto* prm = r.optional("params")) {
    if (p.component.empty()) prm->fail("params apply to a plant with component:; model (1) takes its keys directly");
    if (!prm->is_map() && !prm->is_null()) prm->fail("params must be a map, found " + prm->brief());
    p.params = *prm;
  }
  auto& m = p.model;
  const auto& a0 = r.required("A0");
  m.A0 = as_matrix(a0);
  const auto n = m.A0.rows();
  if (m.A0.cols() != n || n == 0) a0.fail("must be square and non-empty, is " + std::to_string(n) + "×" + std::to_string(m.A0.cols()));
  m.B0 = as_matrix(r.required("B0"), n, -1);
  if (m.B0.cols() == 0) r.required("B0").fail("has no columns: the plant has no input");
  const auto inputs = m.B0.cols();
  parse_nonlinearity(r, "F01", "f01", "U1", n, n, m.F01, m.f01, m.U1);
  m.C0 = Eigen::MatrixXd::Identity(n, n);
  if (const auto* c = r.optional("C0")) m.C0 = as_matrix(*c, -1, n);
  const auto p_out = m.C0.rows();
  m.D0 = Eigen::MatrixXd::Zero(p_out, inputs);
  if (const auto* d = r.optional("D0")) m.D0 = as_matrix(*d, p_out, inputs);
  parse_nonlinearity(r, "F02", "f02", "U2", p_out, n, m.F02, m.f02, m.U2);
  p.x0 = as_vector(r.required("x0"), n);
  if (const auto* integ = r.optional("integrator")) integrator_section().parse(*integ, p.integrator, 0.0);
  r.finish();
  try {
    m.validate();
  } catch (const std::invalid_argument& e) {
    node.fail(e.what());
  }
  return p;
}

DisturbanceSettings parse_disturbance(const ConfigNode& node, Eigen::Index inputs) {
  MapReader r(node, {"component", "params", "W", "V", "w0", "lookahead", "batch", "cpu"});
  DisturbanceSettings d;
  d.where = node.where();
  d.cpu = parse_cpu(r);
  if (const auto* comp = r.optional("component")) {
    d.component = parse_component_ref(*comp);
    if (d.component.rfind("python:", 0) == 0) comp->fail("a Python disturbance is not supported; write it in C++ (docs/sdk.md)");
  }
  if (const auto* prm = r.optional("params")) {
    if (d.component.empty()) prm->fail("params apply to a disturbance with component:; the exosystem takes W, V, w0 directly");
    if (!prm->is_map() && !prm->is_null()) prm->fail("params must be a map, found " + prm->brief());
    d.params = *prm;
  }
  const auto& w_node = r.required("W");
  d.W = as_matrix(w_node);
  if (d.W.rows() != d.W.cols() || d.W.rows() == 0) w_node.fail("must be square and non-empty");
  const auto q = d.W.rows();
  d.V = as_matrix(r.required("V"));
  require_shape(r.required("V"), d.V, inputs, q, "(columns of B0: d enters with u) × (rows of W)");
  d.w0 = as_vector(r.required("w0"), q);
  if (const auto* b = r.optional("batch")) d.batch = static_cast<int>(as_int(*b, 1, 1000));
  if (const auto* l = r.optional("lookahead")) d.lookahead = static_cast<int>(as_int(*l, d.batch, 100000));
  if (d.lookahead < d.batch) node.fail("lookahead (" + std::to_string(d.lookahead) + ") must be at least batch (" + std::to_string(d.batch) + ")");
  r.finish();
  return d;
}

design::DesignOptions parse_design(const ConfigNode& node) {
  MapReader r(node, {"alpha", "margin", "lambda_min", "lambda_max", "lambda_grid"});
  design::DesignOptions o;
  if (const auto* v = r.optional("alpha")) o.alpha = as_double_in(*v, 0.0, 1e4);
  if (const auto* v = r.optional("margin")) o.margin = as_double_in(*v, 0.0, 1.0, true);
  if (const auto* v = r.optional("lambda_min")) o.lambda_min = as_double_in(*v, 0.0, 1e6, true);
  if (const auto* v = r.optional("lambda_max")) o.lambda_max = as_double_in(*v, o.lambda_min, 1e6);
  if (const auto* v = r.optional("lambda_grid")) o.lambda_grid = static_cast<int>(as_int(*v, 1, 1000));
  r.finish();
  return o;
}

ObserverSettings parse_observer(const std::string& name, const ConfigNode& node, const Scenario& s) {
  check_name(node, name);
  MapReader r(node, {"kind", "component", "params", "launch", "L", "design", "w_hat0", "x_hat0", "discretization", "cpu"});
  ObserverSettings o;
  o.name = name;
  o.where = node.where();
  o.cpu = parse_cpu(r);
  if (const auto* l = r.optional("launch")) {
    o.launch = as_choice(*l, {"start", "timeline"}) == "start" ? Launch::Start : Launch::Timeline;
  }
  if (const auto* comp = r.optional("component")) {
    for (const char* k : {"kind", "L", "design", "w_hat0", "x_hat0", "discretization"}) {
      if (const auto* bad = r.optional(k)) {
        bad->fail(std::string("'") + k + "' belongs to the built-in observers; a component takes its parameters in params: {...}");
      }
    }
    o.kind = ObserverKind::Component;
    o.component = parse_component_ref(*comp);
    if (const auto* p = r.optional("params")) {
      if (!p->is_map() && !p->is_null()) p->fail("params must be a map, found " + p->brief());
      o.params = *p;
    }
    r.finish();
    return o;
  }
  if (const auto* p = r.optional("params")) p->fail("params apply to component: observers; a built-in kind takes its keys directly");
  const auto& plant = s.plant.model;
  const auto& W = s.disturbance.W;
  const auto& Vd = s.disturbance.V;
  if (const auto* k = r.optional("kind")) {
    o.kind = as_choice(*k, {"disturbance", "full_order"}) == "disturbance" ? ObserverKind::Disturbance : ObserverKind::FullOrder;
  }
  const bool full = o.kind == ObserverKind::FullOrder;
  const auto n = plant.states(), q = W.rows(), p = plant.outputs();
  if (full) {
    // Assumption 2: (A, C) of the composite system (3) and (W, B0 V) observable.
    const auto aug = design::augment(plant, W, Vd);
    double margin = 0;
    if (!design::observable(aug.A, aug.C, &margin)) {
      (r.optional("kind") ? *r.optional("kind") : node)
          .fail("Assumption 2 fails: (A, C) of the composite system (3) is not observable with plant.C0 and plant.D0 (PBH "
                "margin " + format_double(margin) + "): the outputs cannot reveal x and w; measure more states");
    }
    if (!design::observable(W, plant.B0 * Vd, &margin)) node.fail("Assumption 2 fails: (W, B0 V) is not observable");
  }
  const auto* l_node = r.optional("L");
  const auto* d_node = r.optional("design");
  if ((l_node == nullptr) == (d_node == nullptr)) node.fail("give either L (numbers) or design: {alpha: ...} (an LMI design), not both or neither");
  if (d_node != nullptr) {
    DesignedGain d;
    d.options = parse_design(*d_node);
    try {
      auto g = full ? design::design_full_order_observer(plant, W, Vd, d.options)
                    : design::design_disturbance_observer(plant, W, Vd, d.options);
      o.L = g.gain;
      d.certificate = g.certificate;
    } catch (const design::DesignError& e) {
      d_node->fail(e.what());
    }
    o.designed = d;
  } else {
    o.L = as_matrix(*l_node);
    if (full) {
      require_shape(*l_node, o.L, n + q, p, "(states + rows of W) × outputs");
    } else {
      require_shape(*l_node, o.L, q, n, "rows of W × states");
    }
  }
  const auto& gain_node = l_node ? *l_node : *d_node;
  o.w_hat0 = Eigen::VectorXd::Zero(q);
  if (const auto* w = r.optional("w_hat0")) o.w_hat0 = as_vector(*w, q);
  o.x_hat0 = Eigen::VectorXd::Zero(full ? n : 0);
  if (const auto* x = r.optional("x_hat0")) {
    if (!full) x->fail("only a full_order observer estimates x; x_hat0 does not apply");
    o.x_hat0 = as_vector(*x, n);
  }
  if (const auto* d = r.optional("discretization")) {
    if (full) d->fail("a full_order observer is always discretised exactly (zero-order hold)");
    o.discretization = as_choice(*d, {"zoh", "euler"}) == "zoh" ? estimation::Discretization::ZeroOrderHold
                                                                : estimation::Discretization::ForwardEuler;
  }
  r.finish();
  // The linear error dynamics must decay, or the estimate never converges: (14) for the disturbance observer,
  // A − L C for the full-order one.
  const Eigen::MatrixXd M = full ? Eigen::MatrixXd(design::augment(plant, W, Vd).A - o.L * design::augment(plant, W, Vd).C)
                                 : Eigen::MatrixXd(W + o.L * plant.B0 * Vd);
  if (!hurwitz(M)) {
    gain_node.fail(std::string(full ? "A − L C" : "W + L B0 V") + " is not Hurwitz (eigenvalues " +
                   format_eigenvalues(eigenvalues(M)) + "): the estimation error would not decay");
  }
  return o;
}

// Every controller that reads an observer must run only while that observer does (it would wait for estimates
// forever), and an observer with launch: timeline must be started by the timeline.
void check_observer_lifetimes(const Scenario& s, const ConfigNode& controllers, const ConfigNode* timeline) {
  const auto steps = [&](std::uint64_t k) { return k > s.time.steps ? std::string("the end") : "step " + std::to_string(k); };
  for (const auto& o : s.observers) {
    if (o.launch == Launch::Timeline && s.active_steps(o.name).first > s.time.steps) {
      (timeline ? *timeline : controllers).fail("observer '" + o.name + "' has launch: timeline and no start event");
    }
  }
  for (const auto& c : s.controllers) {
    if (c.observer.empty()) continue;
    const auto [c0, c1] = s.active_steps(c.name);
    const auto [o0, o1] = s.active_steps(c.observer);
    if (c0 > s.time.steps) continue;  // never runs
    if (c.launch == Launch::Manual ? o0 != 0 || o1 <= s.time.steps : c0 < o0 || c1 > o1) {
      const auto& at = *controllers.find(c.name);
      at.fail("controller '" + c.name + "' runs from " + steps(c0) + " to " + steps(c1) + " but its observer '" + c.observer +
              "' only from " + steps(o0) + " to " + steps(o1) + ": a controller must run within its observer's lifetime" +
              (c.launch == Launch::Manual ? " (a manual controller may come at any step: its observer must run throughout)" : ""));
    }
  }
}

std::vector<TimelineEvent> parse_timeline(const ConfigNode& node, const Scenario& s) {
  if (!node.is_sequence()) node.fail("expected a list of events, found " + node.brief());
  std::vector<TimelineEvent> out;
  const Eigen::Index q = s.disturbance.W.rows();
  for (const auto& item : node.items()) {
    MapReader r(item, {"at", "start", "stop", "kill", "disturbance"});
    TimelineEvent e;
    const auto& at = r.required("at");
    e.at = as_double_in(at, 0.0, s.time.duration);
    e.step = static_cast<std::uint64_t>(std::llround(e.at / s.time.step));
    if (e.step == 0 || e.step >= s.time.steps) at.fail("value " + at.brief() + " must fall inside the run, after t = 0 and before T");
    int kinds = 0;
    for (const auto& [key, kind] : {std::pair{"start", TimelineEvent::Kind::Start}, std::pair{"stop", TimelineEvent::Kind::Stop},
                                    std::pair{"kill", TimelineEvent::Kind::Kill}}) {
      if (const auto* t = r.optional(key)) {
        ++kinds;
        e.kind = kind;
        e.target = as_string(*t);
        bool known = false;
        for (const auto& c : s.controllers) {
          if (c.name != e.target) continue;
          known = true;
          if (kind == TimelineEvent::Kind::Start && c.launch != Launch::Timeline) {
            t->fail("controller '" + e.target + "' does not have launch: timeline, so the runner starts it at the start");
          }
        }
        for (const auto& o : s.observers) {
          if (o.name != e.target) continue;
          known = true;
          if (kind == TimelineEvent::Kind::Start && o.launch != Launch::Timeline) {
            t->fail("observer '" + e.target + "' does not have launch: timeline, so the runner starts it at the start");
          }
          if (kind == TimelineEvent::Kind::Kill) {
            t->fail("an observer leaves with stop: (its last record rows would be lost to a kill); --fault kill: tests a crash");
          }
        }
        if (!known) t->fail("no controller or observer named '" + e.target + "' (the timeline starts, stops and kills them)");
      }
    }
    if (const auto* d = r.optional("disturbance")) {
      ++kinds;
      e.kind = TimelineEvent::Kind::Disturbance;
      if (!s.disturbance.component.empty()) {
        d->fail("the timeline changes the built-in exosystem; disturbance component '" + s.disturbance.component +
                "' makes its own changes (its params)");
      }
      MapReader dr(*d, {"W", "V", "w0"});
      e.W = as_matrix(dr.required("W"));
      require_shape(dr.required("W"), e.W, q, q, "the exosystem keeps its size through a run (the recording's columns)");
      e.V = as_matrix(dr.required("V"));
      require_shape(dr.required("V"), e.V, s.plant.model.inputs(), e.W.rows(), "(columns of B0) × (rows of W)");
      if (const auto* w = dr.optional("w0")) e.w0 = as_vector(*w, q);
      dr.finish();
    }
    if (kinds != 1) item.fail("an event has `at` and exactly one of start, stop, kill, disturbance");
    r.finish();
    out.push_back(std::move(e));
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.step < b.step; });
  return out;
}

// The observer a controller names must exist.
std::string parse_observer_ref(const ConfigNode& o, const Scenario& s) {
  const std::string name = as_string(o);
  bool found = false;
  for (const auto& obs : s.observers) found = found || obs.name == name;
  if (!found) o.fail("no observer named '" + name + "' in this scenario");
  return name;
}

// observer: NAME, or [NAME, STANDBY, ...]: standbys run from the start, each named once.
void parse_observer_refs(const ConfigNode& o, const Scenario& s, ControllerSettings& c) {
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

// component: NAME (an executable on the component path), a path to one, or python:FILE (a Python law or observer).
std::string parse_component_ref(const ConfigNode& node) {
  static const std::regex word("^[A-Za-z0-9_][A-Za-z0-9_.+-]{0,127}$");
  static const std::string python = "python:";
  const std::string given = as_string(node);
  const bool is_python = given.rfind(python, 0) == 0;
  const std::string v = is_python ? given.substr(python.size()) : given;
  if (is_python) {
    if (v.size() < 4 || v.substr(v.size() - 3) != ".py") node.fail("expected python:FILE.py (a Python file that defines class Law or Observer), found '" + given + "'");
    const std::filesystem::path base = node.where().file ? std::filesystem::path(*node.where().file).parent_path() : std::filesystem::path();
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
  const std::filesystem::path base = node.where().file ? std::filesystem::path(*node.where().file).parent_path() : std::filesystem::path();
  return std::filesystem::absolute(base / v).lexically_normal().string();
}

ControllerSettings parse_controller(const std::string& name, const ConfigNode& node, const Scenario& s) {
  check_name(node, name);
  MapReader r(node, {"law", "component", "params", "K", "design", "observer", "strength", "launch", "epsilon", "Q", "D", "E", "cpu"});
  ControllerSettings c;
  c.name = name;
  c.where = node.where();
  c.cpu = parse_cpu(r);
  const auto& plant = s.plant.model;
  const auto n = plant.states();
  const auto m = plant.inputs();
  if (const auto* st = r.optional("strength")) c.strength = static_cast<int>(as_int(*st, 0, std::numeric_limits<int>::max()));
  if (const auto* l = r.optional("launch")) {
    const auto v = as_choice(*l, {"start", "timeline", "manual"});
    c.launch = v == "start" ? Launch::Start : v == "timeline" ? Launch::Timeline : Launch::Manual;
  }
  if (const auto* comp = r.optional("component")) {
    if (const auto* bad = r.optional("law")) bad->fail("give either law (built in) or component (your own), not both");
    for (const char* k : {"K", "design", "epsilon", "Q", "D", "E"}) {
      if (const auto* bad = r.optional(k)) {
        bad->fail(std::string("'") + k + "' belongs to the built-in laws; a component takes its parameters in params: {...}");
      }
    }
    c.law = ControllerLaw::Component;
    c.component = parse_component_ref(*comp);
    if (const auto* o = r.optional("observer")) parse_observer_refs(*o, s, c);
    if (const auto* p = r.optional("params")) {
      if (!p->is_map() && !p->is_null()) p->fail("params must be a map, found " + p->brief());
      c.params = *p;
    }
    r.finish();
    return c;
  }
  if (const auto* p = r.optional("params")) p->fail("params apply to component: controllers; a built-in law takes its keys directly");
  const std::string law = as_choice(r.required("law"), {"dobc", "robust", "state_feedback"});
  c.law = law == "dobc" ? ControllerLaw::Dobc : law == "robust" ? ControllerLaw::Robust : ControllerLaw::StateFeedback;
  if (c.law == ControllerLaw::Robust) {
    for (const char* k : {"K", "design", "observer"}) {
      if (const auto* bad = r.optional(k)) bad->fail(std::string("a robust controller computes its gain; '") + k + "' does not apply");
    }
    control::RobustDesign design;
    const auto& eps_node = r.required("epsilon");
    design.epsilon = as_double_in(eps_node, 0.0, 1e6, true);
    design.Q = Eigen::MatrixXd::Identity(n, n);
    if (const auto* q = r.optional("Q")) design.Q = as_matrix(*q, n, n);
    design.D = as_matrix(r.required("D"), n, -1);
    design.E = as_matrix(r.required("E"), -1, n);
    try {
      c.robust_result = control::petersen_hollot_gain(plant.A0, plant.B0, design);
    } catch (const control::RiccatiError& e) {
      const auto range = control::petersen_hollot_epsilon_range(plant.A0, plant.B0, design);
      std::ostringstream os;
      os << e.what() << "; expected an ε for which a stabilising P > 0 exists: "
         << (range.found ? "on this plant that is about " + format_double(range.lo) + " ≤ ε < " + format_double(range.hi)
                         : std::string("none was found in [1e-6, 1e3]"));
      eps_node.fail(os.str());
    } catch (const std::invalid_argument& e) {
      node.fail(e.what());
    }
    c.K = c.robust_result->K;
    c.robust = design;
  } else {
    for (const char* k : {"epsilon", "Q", "D", "E"}) {
      if (const auto* bad = r.optional(k)) bad->fail(std::string("'") + k + "' applies only to law: robust");
    }
    const auto* given = r.optional("K");
    const auto* d_node = r.optional("design");
    if ((given == nullptr) == (d_node == nullptr)) node.fail("give either K (numbers) or design: {alpha: ...} (LMI (16)), not both or neither");
    const auto& k_node = given ? *given : *d_node;
    if (d_node != nullptr) {
      DesignedGain d;
      d.options = parse_design(*d_node);
      try {
        auto g = design::design_state_feedback(plant, d.options);
        c.K = g.gain;
        d.certificate = g.certificate;
      } catch (const design::DesignError& e) {
        d_node->fail(e.what());
      }
      c.designed = d;
    } else {
      c.K = as_matrix(k_node);
      require_shape(k_node, c.K, m, n, "columns of B0 × states");
    }
    if (!hurwitz(plant.A0 + plant.B0 * c.K)) {
      k_node.fail("A0 + B0 K is not Hurwitz (eigenvalues " + format_eigenvalues(eigenvalues(plant.A0 + plant.B0 * c.K)) +
                  "): this gain does not stabilise the nominal plant");
    }
    if (c.law == ControllerLaw::Dobc) {
      if (const auto* o = r.optional("observer")) {
        parse_observer_refs(*o, s, c);
      } else if (s.observers.size() == 1) {
        c.observer = s.observers.front().name;
      } else {
        node.fail(s.observers.empty() ? "a dobc controller needs an observer, and the scenario has none"
                                      : "a dobc controller must name its observer (the scenario has several)");
      }
    } else if (const auto* o = r.optional("observer")) {
      o->fail("only a dobc controller uses an observer");
    }
  }
  r.finish();
  return c;
}

void emit_matrix(YAML::Emitter& e, const Eigen::MatrixXd& m) {
  if (m.rows() == 0 || m.cols() == 0) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "zeros" << YAML::Value << YAML::Flow << YAML::BeginSeq
      << m.rows() << m.cols() << YAML::EndSeq << YAML::EndMap;
    return;
  }
  e << YAML::BeginSeq;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    e << YAML::Flow << YAML::BeginSeq;
    for (Eigen::Index c = 0; c < m.cols(); ++c) e << format_double(m(r, c));
    e << YAML::EndSeq;
  }
  e << YAML::EndSeq;
}

// A ConfigNode as it was written (scalars keep their text): user components' params go through unchanged.
void emit_node(YAML::Emitter& e, const ConfigNode& n) {
  switch (n.kind()) {
    case ConfigNode::Kind::Null: e << YAML::Null; break;
    case ConfigNode::Kind::Scalar: e << n.text(); break;
    case ConfigNode::Kind::Sequence:
      e << YAML::Flow << YAML::BeginSeq;
      for (const auto& item : n.items()) emit_node(e, item);
      e << YAML::EndSeq;
      break;
    case ConfigNode::Kind::Map:
      e << YAML::BeginMap;
      for (const auto& [k, v] : n.entries()) {
        e << YAML::Key << k << YAML::Value;
        emit_node(e, v);
      }
      e << YAML::EndMap;
      break;
  }
}

void emit_vector(YAML::Emitter& e, const Eigen::VectorXd& v) {
  e << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < v.size(); ++i) e << format_double(v[i]);
  e << YAML::EndSeq;
}

void emit_terms(YAML::Emitter& e, const model::NonlinearFunction& f) {
  e << YAML::BeginSeq;
  for (const auto& t : f.terms()) {
    e << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "kind" << YAML::Value << std::string(model::to_string(t.kind));
    e << YAML::Key << "component" << YAML::Value << t.component + 1;
    e << YAML::Key << "state" << YAML::Value << t.state + 1;
    e << YAML::Key << "amplitude" << YAML::Value << format_double(t.amplitude);
    if (t.kind == model::TermKind::SinTimeState) {
      e << YAML::Key << "omega" << YAML::Value << format_double(t.omega);
      e << YAML::Key << "phase" << YAML::Value << format_double(t.phase);
    }
    if (t.kind == model::TermKind::Saturation) e << YAML::Key << "limit" << YAML::Value << format_double(t.limit);
    if (t.kind == model::TermKind::RandomTimeState) {
      e << YAML::Key << "period" << YAML::Value << format_double(t.period);
      e << YAML::Key << "seed" << YAML::Value << t.seed;
    }
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
}

template <class T>
void kv(YAML::Emitter& e, const char* key, const T& value) {
  e << YAML::Key << key << YAML::Value << value;
}
void kvd(YAML::Emitter& e, const char* key, double value) { kv(e, key, format_double(value)); }
void emit_cpu(YAML::Emitter& e, std::int32_t cpu) {
  if (cpu >= 0) kv(e, "cpu", cpu);
}
// observer: NAME, or the list with its standbys.
void emit_observers(YAML::Emitter& e, const ControllerSettings& c) {
  if (c.observer.empty()) return;
  if (c.standby_observers.empty()) {
    kv(e, "observer", c.observer);
    return;
  }
  e << YAML::Key << "observer" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& o : c.observers()) e << o;
  e << YAML::EndSeq;
}

// A declared section as a map of all its keys.
template <class S>
void emit_section(YAML::Emitter& e, const Section<S>& section, const S& values) {
  e << YAML::BeginMap;
  for (const auto& [key, value] : section.emit(values)) {
    if (const auto* d = std::get_if<double>(&value)) kvd(e, key.c_str(), *d);
    if (const auto* i = std::get_if<std::int64_t>(&value)) kv(e, key.c_str(), *i);
    if (const auto* t = std::get_if<std::string>(&value)) kv(e, key.c_str(), *t);
  }
  e << YAML::EndMap;
}
void kvm(YAML::Emitter& e, const char* key, const Eigen::MatrixXd& m) {
  e << YAML::Key << key << YAML::Value;
  emit_matrix(e, m);
}

}  // namespace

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
    e << YAML::Key << ("controller_" + c.name) << YAML::Value << YAML::BeginMap;
    kvm(e, "K", c.K);
    kv(e, "eig_A0_plus_B0K", format_eigenvalues(eigenvalues(m.A0 + m.B0 * c.K)));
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
      kv(e, "eig_W_plus_LB0V", format_eigenvalues(eigenvalues(s.disturbance.W + o.L * m.B0 * s.disturbance.V)));
    } else {
      const auto aug = design::augment(m, s.disturbance.W, s.disturbance.V);
      kv(e, "eig_A_minus_LC", format_eigenvalues(eigenvalues(aug.A - o.L * aug.C)));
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

std::string scenario_key_reference() {
  return integrator_section().markdown() + "\n" + metrics_section().markdown() + "\n" + run_section().markdown();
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
  MapReader top(root, {"name", "description", "time", "plant", "disturbance", "observers", "controllers", "timeline",
                       "metrics", "run", "network", "derived", "certificate"});
  Scenario s;
  s.source = source;
  const auto& name_node = top.required("name");
  s.name = as_string(name_node);
  check_name(name_node, s.name);
  if (const auto* d = top.optional("description")) s.description = as_string(*d);
  s.time = parse_time(top.required("time"));
  s.plant = parse_plant(top.required("plant"));
  s.disturbance = parse_disturbance(top.required("disturbance"), s.plant.model.inputs());
  if (const auto* obs = top.optional("observers")) {
    if (!obs->is_map()) obs->fail("expected a map of observer name → settings, found " + obs->brief());
    for (const auto& [name, node] : obs->entries()) s.observers.push_back(parse_observer(name, node, s));
  }
  const auto& ctl = top.required("controllers");
  if (!ctl.is_map() || ctl.entries().empty()) ctl.fail("expected a map of controller name → settings with at least one entry");
  for (const auto& [name, node] : ctl.entries()) {
    for (const auto& o : s.observers) {
      if (o.name == name) node.fail("name '" + name + "' is used by an observer too; component names must be unique");
    }
    s.controllers.push_back(parse_controller(name, node, s));
  }
  if (const auto* m = top.optional("metrics")) metrics_section().parse(*m, s.metrics, s.time.duration);
  if (const auto* run = top.optional("run")) run_section().parse(*run, s.run, s.time.duration);
  if (const auto* net = top.optional("network")) s.network = parse_network(*net, s.time.duration, s.run.mode == RunMode::Realtime);
  if (const auto* tl = top.optional("timeline")) s.timeline = parse_timeline(*tl, s);
  check_observer_lifetimes(s, ctl, top.optional("timeline"));
  bool any_at_start = false;
  for (const auto& c : s.controllers) any_at_start = any_at_start || c.launch == Launch::Start;
  if (!any_at_start) ctl.fail("at least one controller must have launch: start (the plant needs one from step 0)");
  if (const auto* d = top.optional("derived")) check_derived(*d, s);
  top.finish();
  if (const auto bytes = estimated_recording_bytes(s); bytes > kMaxRecordingBytes) {
    top.required("time").find("duration")->fail(
        "the recording of " + std::to_string(s.time.steps) + " steps would take about " +
        format_double(std::round(static_cast<double>(bytes) / 1e8) / 10) + " GB; at most " +
        std::to_string(kMaxRecordingBytes >> 30) + " GiB (a shorter duration or a longer step)");
  }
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

Scenario load_scenario(const std::string& path) { return parse_scenario(ConfigNode::load_file(path), path); }

void write_scenario(const Scenario& s, std::ostream& out) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  kv(e, "name", s.name);
  if (!s.description.empty()) kv(e, "description", s.description);
  e << YAML::Key << "time" << YAML::Value << YAML::BeginMap;
  kvd(e, "step", s.time.step);
  kvd(e, "duration", s.time.duration);
  e << YAML::EndMap;

  const auto& m = s.plant.model;
  e << YAML::Key << "plant" << YAML::Value << YAML::BeginMap;
  if (!s.plant.component.empty()) {
    kv(e, "component", s.plant.component);
    if (s.plant.params) {
      e << YAML::Key << "params" << YAML::Value;
      emit_node(e, *s.plant.params);
    }
  }
  kvm(e, "A0", m.A0);
  kvm(e, "B0", m.B0);
  if (m.F01.cols() > 0) {
    kvm(e, "F01", m.F01);
    e << YAML::Key << "f01" << YAML::Value;
    emit_terms(e, m.f01);
    kvm(e, "U1", m.U1);
  }
  kvm(e, "C0", m.C0);
  kvm(e, "D0", m.D0);
  if (m.F02.cols() > 0) {
    kvm(e, "F02", m.F02);
    e << YAML::Key << "f02" << YAML::Value;
    emit_terms(e, m.f02);
    kvm(e, "U2", m.U2);
  }
  e << YAML::Key << "x0" << YAML::Value;
  emit_vector(e, s.plant.x0);
  e << YAML::Key << "integrator" << YAML::Value;
  emit_section(e, integrator_section(), s.plant.integrator);
  emit_cpu(e, s.plant.cpu);
  e << YAML::EndMap;

  e << YAML::Key << "disturbance" << YAML::Value << YAML::BeginMap;
  if (!s.disturbance.component.empty()) {
    kv(e, "component", s.disturbance.component);
    if (s.disturbance.params) {
      e << YAML::Key << "params" << YAML::Value;
      emit_node(e, *s.disturbance.params);
    }
  }
  kvm(e, "W", s.disturbance.W);
  kvm(e, "V", s.disturbance.V);
  e << YAML::Key << "w0" << YAML::Value;
  emit_vector(e, s.disturbance.w0);
  kv(e, "lookahead", s.disturbance.lookahead);
  kv(e, "batch", s.disturbance.batch);
  emit_cpu(e, s.disturbance.cpu);
  e << YAML::EndMap;

  if (!s.observers.empty()) {
    e << YAML::Key << "observers" << YAML::Value << YAML::BeginMap;
    for (const auto& o : s.observers) {
      const bool full = o.kind == ObserverKind::FullOrder;
      e << YAML::Key << o.name << YAML::Value << YAML::BeginMap;
      if (o.launch != Launch::Start) kv(e, "launch", std::string("timeline"));
      emit_cpu(e, o.cpu);
      if (o.kind == ObserverKind::Component) {
        kv(e, "component", o.component);
        if (o.params) {
          e << YAML::Key << "params" << YAML::Value;
          emit_node(e, *o.params);
        }
        e << YAML::EndMap;
        continue;
      }
      kv(e, "kind", std::string(full ? "full_order" : "disturbance"));
      kvm(e, "L", o.L);
      e << YAML::Key << "w_hat0" << YAML::Value;
      emit_vector(e, o.w_hat0);
      if (full) {
        e << YAML::Key << "x_hat0" << YAML::Value;
        emit_vector(e, o.x_hat0);
      } else {
        kv(e, "discretization",
           std::string(o.discretization == estimation::Discretization::ZeroOrderHold ? "zoh" : "euler"));
      }
      e << YAML::EndMap;
    }
    e << YAML::EndMap;
  }

  e << YAML::Key << "controllers" << YAML::Value << YAML::BeginMap;
  for (const auto& c : s.controllers) {
    e << YAML::Key << c.name << YAML::Value << YAML::BeginMap;
    if (c.law == ControllerLaw::Component) {
      kv(e, "component", c.component);
    } else {
      kv(e, "law", to_string(c.law));
    }
    kv(e, "strength", c.strength);
    if (c.launch != Launch::Start) kv(e, "launch", std::string(c.launch == Launch::Timeline ? "timeline" : "manual"));
    emit_cpu(e, c.cpu);
    if (c.law == ControllerLaw::Component) {
      emit_observers(e, c);
      if (c.params) {
        e << YAML::Key << "params" << YAML::Value;
        emit_node(e, *c.params);
      }
    } else if (c.robust) {
      kvd(e, "epsilon", c.robust->epsilon);
      kvm(e, "Q", c.robust->Q);
      kvm(e, "D", c.robust->D);
      kvm(e, "E", c.robust->E);
    } else {
      kvm(e, "K", c.K);
      emit_observers(e, c);
    }
    e << YAML::EndMap;
  }
  e << YAML::EndMap;

  e << YAML::Key << "metrics" << YAML::Value;
  emit_section(e, metrics_section(), s.metrics);
  if (!s.timeline.empty()) {
    e << YAML::Key << "timeline" << YAML::Value << YAML::BeginSeq;
    for (const auto& ev : s.timeline) {
      e << YAML::BeginMap;
      kvd(e, "at", ev.at);
      switch (ev.kind) {
        case TimelineEvent::Kind::Start: kv(e, "start", ev.target); break;
        case TimelineEvent::Kind::Stop: kv(e, "stop", ev.target); break;
        case TimelineEvent::Kind::Kill: kv(e, "kill", ev.target); break;
        case TimelineEvent::Kind::Disturbance:
          e << YAML::Key << "disturbance" << YAML::Value << YAML::BeginMap;
          kvm(e, "W", ev.W);
          kvm(e, "V", ev.V);
          if (ev.w0) {
            e << YAML::Key << "w0" << YAML::Value;
            emit_vector(e, *ev.w0);
          }
          e << YAML::EndMap;
          break;
      }
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::Key << "run" << YAML::Value;
  emit_section(e, run_section(), s.run);
  if (!s.network.empty()) emit_network(e, s.network);

  // What load_scenario computed; checked when this file is read back (check_derived).
  e << YAML::Key << "derived" << YAML::Value;
  emit_derived(e, s);
  e << YAML::EndMap;
  if (!e.good()) throw std::runtime_error("writing the resolved scenario failed: " + e.GetLastError());
  out << "# Resolved scenario written by dobcsim: includes merged, defaults filled in, gains computed.\n"
      << "# Loading this file reproduces the run exactly. The 'derived' section is what the loader computes; it is\n"
      << "# checked when the file is read (remove it before editing the rest).\n"
      << e.c_str() << "\n";
}

}  // namespace dobcsim::config

namespace dobcsim::config {

void write_gains(const Scenario& s, std::ostream& out) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "controllers" << YAML::Value << YAML::BeginMap;
  for (const auto& c : s.controllers) {
    if (c.law == ControllerLaw::Robust || c.law == ControllerLaw::Component) continue;
    e << YAML::Key << c.name << YAML::Value << YAML::BeginMap;
    kvm(e, "K", c.K);
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  e << YAML::Key << "observers" << YAML::Value << YAML::BeginMap;
  for (const auto& o : s.observers) {
    if (o.kind == ObserverKind::Component) continue;
    e << YAML::Key << o.name << YAML::Value << YAML::BeginMap;
    kvm(e, "L", o.L);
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
