// An FMU as the plant (sdk/fmu_plant.h has the equations and the event handling).
#include "dobcsim/sdk/fmu_plant.h"

#include "dobcsim/sdk/plant.h"

#include "dobcsim/config/readers.h"
#include "dobcsim/fmi/fmu.hpp"
#include "dobcsim/sim/integrator.h"

#include "dobcsim/linalg/linalg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace dobcsim::sdk {
namespace {

using config::ConfigError;
using config::FmuSettings;

bool integer_type(fmi::VarType t) {
  switch (t) {
    case fmi::VarType::Int8: case fmi::VarType::UInt8: case fmi::VarType::Int16: case fmi::VarType::UInt16:
    case fmi::VarType::Int32: case fmi::VarType::UInt32: case fmi::VarType::Int64: case fmi::VarType::Enumeration:
      return true;
    default: return false;
  }
}

std::string shape_text(const fmi::Binding& b) {
  if (b.is_scalar()) return "a scalar";
  std::string s;
  for (auto d : b.shape()) s += (s.empty() ? "" : "×") + std::to_string(d);
  return "an array of " + s;
}

std::span<double> span(Eigen::VectorXd& v) { return {v.data(), static_cast<std::size_t>(v.size())}; }

// The values v of the parameter p (key: its scenario key) into its FMU variable b, as b's type: real, integer
// (whole numbers of magnitude at most 9·10^15; unsigned: not negative) or Boolean (v ≠ 0).
void set_parameter_values(fmi::Instance& inst, const fmi::Binding& b, const FmuSettings::Parameter& p,
                          const std::string& key, const std::vector<double>& v) {
  try {
    if (b.type() == fmi::VarType::Float64 || b.type() == fmi::VarType::Float32) {
      inst.set_float64(b, v);
    } else if (b.type() == fmi::VarType::UInt64 || integer_type(b.type())) {
      std::vector<std::int64_t> iv;
      for (double e : v) {
        if (e != std::floor(e) || std::abs(e) > 9.0e15) {
          throw ConfigError(p.where, key, "the FMU's '" + p.name + "' is an integer; " + config::format_double(e) + " is not one");
        }
        iv.push_back(static_cast<std::int64_t>(e));
      }
      if (b.type() == fmi::VarType::UInt64) {
        std::vector<std::uint64_t> uv;
        for (auto e : iv) {
          if (e < 0) throw ConfigError(p.where, key, "the FMU's '" + p.name + "' is unsigned; " + std::to_string(e) + " is negative");
          uv.push_back(static_cast<std::uint64_t>(e));
        }
        inst.set_uint64(b, uv);
      } else {
        inst.set_int64(b, iv);
      }
    } else if (b.type() == fmi::VarType::Boolean) {
      const auto flags = std::make_unique<bool[]>(v.size());  // std::vector<bool> is not contiguous
      for (std::size_t i = 0; i < v.size(); ++i) flags[i] = v[i] != 0.0;
      inst.set_boolean(b, {flags.get(), v.size()});
    } else {
      throw ConfigError(p.where, key, "the FMU's '" + p.name + "' is not a number (it cannot be set from the scenario)");
    }
  } catch (const fmi::UsageError& e) {  // e.g. a calculated output, or a variable not settable before initialization
    throw ConfigError(p.where, key, e.what());
  }
}

// The FMU instance as the plant's vectors: opened and instantiated (not yet initialized), the scenario's parameters
// set, then its inputs fed from u and d, and x (plant.fmu.state) and y (plant.fmu.output) read as the concatenated
// values of the variables named.
class PlantInstance {
 public:
  PlantInstance(const FmuSettings& settings, Eigen::Index n, Eigen::Index m, Eigen::Index p)
      : settings_(settings), m_(m), fmu_(open(settings_)), inst_(instantiate()) {
    set_parameters();
    bind_all(n, p);
  }

  fmi::Instance& instance() const { return inst_; }
  bool model_exchange() const { return fmu_.kind() == fmi::Kind::ModelExchange; }
  const std::string& file_name() const { return fmu_.file_name(); }
  bool has_output() const { return !output_.empty(); }

  // The FMU inputs from u and d.
  void set_inputs(const Eigen::VectorXd& u, const Eigen::VectorXd& d) const {
    for (const auto& in : inputs_) {
      for (Eigen::Index i = 0; i < m_; ++i) {
        const double ui = u[i], di = d[i];
        buffer_[static_cast<std::size_t>(i)] = in.source == FmuSettings::Input::Source::U ? ui : in.source == FmuSettings::Input::Source::D ? di : ui + di;
      }
      inst_.set_float64(in.binding, {buffer_.data(), in.binding.size()});
    }
  }

  void read_state(Eigen::Ref<Eigen::VectorXd> x) const { read(state_, x); }
  void read_output(Eigen::Ref<Eigen::VectorXd> y) const { read(output_, y); }

 private:
  static fmi::Fmu open(const FmuSettings& f) {
    std::optional<fmi::Kind> kind;
    if (f.interface == FmuSettings::Interface::ModelExchange) kind = fmi::Kind::ModelExchange;
    if (f.interface == FmuSettings::Interface::CoSimulation) kind = fmi::Kind::CoSimulation;
    try {
      return fmi::Fmu::open(f.path, kind);
    } catch (const fmi::UsageError& e) {  // e.g. the interface asked for is not offered
      throw ConfigError(f.where, "plant.fmu", e.what());
    } catch (const fmi::PackageError& e) {  // not an FMU, no binary for this platform, a missing function …
      throw PlantSetupError(e.what());
    }
  }

  fmi::Instance instantiate() const {
    try {
      return fmu_.instantiate(instance_options());
    } catch (const fmi::FmuError& e) {  // NULL: the FMU refused, e.g. the token of its modelDescription.xml
      throw PlantSetupError(e.what());
    }
  }

  fmi::InstanceOptions instance_options() const {
    fmi::InstanceOptions o;
    o.name = "plant";
    const std::string file = fmu_.file_name();
    const bool all = settings_.logging;
    o.log = [file, all](fmi::Status status, std::string_view category, std::string_view message) {
      if (status == fmi::Status::Ok && !all) return;
      std::fprintf(stderr, "plant: FMU %s %s [%.*s]: %.*s\n", file.c_str(), fmi::to_string(status),
                   static_cast<int>(category.size()), category.data(), static_cast<int>(message.size()), message.data());
    };
    o.logging_on = true;  // so that an FMU's own error text reaches its error (the sink filters status Ok)
    return o;
  }

  fmi::Binding bind(const std::string& name, const config::SourceLocation& where, const std::string& key) const {
    try {
      return inst_.bind(name);
    } catch (const fmi::UsageError& e) {
      throw ConfigError(where, key, e.what());
    }
  }

  // Parameters by name, FMI 3 structural parameters first (in Configuration Mode), then the rest.
  void set_parameters() {
    std::vector<const FmuSettings::Parameter*> structural, rest;
    for (const auto& p : settings_.parameters) {
      const auto b = bind(p.name, p.where, "plant.fmu.parameters." + p.name);
      (b.causality() == fmi::Causality::StructuralParameter ? structural : rest).push_back(&p);
    }
    if (!structural.empty()) {
      inst_.enter_configuration_mode();
      for (const auto* p : structural) set_parameter(*p);
      inst_.exit_configuration_mode();
    }
    for (const auto* p : rest) set_parameter(*p);
  }

  void set_parameter(const FmuSettings::Parameter& p) {
    const std::string key = "plant.fmu.parameters." + p.name;
    const auto b = bind(p.name, p.where, key);
    const auto count = static_cast<std::size_t>(p.value.size());
    if (count != b.size()) {
      throw ConfigError(p.where, key, "the FMU's '" + p.name + "' is " + shape_text(b) + " (" + std::to_string(b.size()) +
                                          " values); the scenario gives " + std::to_string(count));
    }
    if (b.shape().size() == 2 && p.shape == FmuSettings::Parameter::Shape::Matrix &&
        (static_cast<std::uint64_t>(p.value.rows()) != b.shape()[0] || static_cast<std::uint64_t>(p.value.cols()) != b.shape()[1])) {
      throw ConfigError(p.where, key, "the FMU's '" + p.name + "' is " + shape_text(b) + "; the scenario gives a " +
                                          std::to_string(p.value.rows()) + "×" + std::to_string(p.value.cols()) + " matrix");
    }
    // Row-major, as FMI serialises arrays.
    std::vector<double> v;
    for (Eigen::Index r = 0; r < p.value.rows(); ++r) {
      for (Eigen::Index c = 0; c < p.value.cols(); ++c) v.push_back(p.value(r, c));
    }
    set_parameter_values(inst_, b, p, key, v);
  }

  // The inputs (m values each), the variables of x (n values in all) and, when plant.fmu.output names any, of y (p).
  void bind_all(Eigen::Index n, Eigen::Index p) {
    for (const auto& in : settings_.inputs) {
      auto b = bind(in.name, in.where, "plant.fmu.inputs." + in.name);
      if (b.causality() != fmi::Causality::Input) {
        throw ConfigError(in.where, "plant.fmu.inputs." + in.name, "the FMU's '" + in.name + "' is not an input (its causality is " +
                                                                       std::string(fmi::to_string(b.causality())) + ")");
      }
      if (static_cast<Eigen::Index>(b.size()) != m_) {
        throw ConfigError(in.where, "plant.fmu.inputs." + in.name, "the FMU's input '" + in.name + "' has " + std::to_string(b.size()) +
                                                                       " values; u and d have the plant's m = " + std::to_string(m_));
      }
      if (b.type() != fmi::VarType::Float64 && b.type() != fmi::VarType::Float32) {
        throw ConfigError(in.where, "plant.fmu.inputs." + in.name, "the FMU's input '" + in.name + "' is not a real number");
      }
      inputs_.push_back({std::move(b), in.source});
    }
    const auto gather = [&](const std::vector<std::string>& names, const config::SourceLocation& where, const char* key,
                            Eigen::Index want, const char* what) {
      std::vector<fmi::Binding> out;
      Eigen::Index total = 0;
      for (const auto& name : names) {
        auto b = bind(name, where, key);
        if (b.type() != fmi::VarType::Float64 && b.type() != fmi::VarType::Float32) {
          throw ConfigError(where, key, "the FMU's '" + name + "' is not a real number");
        }
        total += static_cast<Eigen::Index>(b.size());
        out.push_back(std::move(b));
      }
      if (total != want) {
        throw ConfigError(where, key, "the FMU variables named give " + std::to_string(total) + " values; " + what + " has " +
                                          std::to_string(want) + " (the plant section's size)");
      }
      return out;
    };
    state_ = gather(settings_.state, settings_.where_state, "plant.fmu.state", n, "x");
    if (!settings_.output.empty()) output_ = gather(settings_.output, settings_.where_output, "plant.fmu.output", p, "y");
    for (const auto& b : state_) width_ = std::max(width_, b.size());
    for (const auto& b : output_) width_ = std::max(width_, b.size());
    for (const auto& b : inputs_) width_ = std::max(width_, b.binding.size());
    buffer_.resize(width_);
  }

  // The values of `bindings`, concatenated, into out.
  void read(const std::vector<fmi::Binding>& bindings, Eigen::Ref<Eigen::VectorXd> out) const {
    Eigen::Index at = 0;
    for (const auto& b : bindings) {
      inst_.get_float64(b, {buffer_.data(), b.size()});
      for (std::size_t i = 0; i < b.size(); ++i) out[at++] = buffer_[i];
    }
  }

  struct Input {
    fmi::Binding binding;
    FmuSettings::Input::Source source;
  };

  FmuSettings settings_;
  Eigen::Index m_;
  fmi::Fmu fmu_;
  mutable fmi::Instance inst_;  // an FMU is stateful: reading an output sets its inputs first
  std::vector<Input> inputs_;
  std::vector<fmi::Binding> state_, output_;
  std::size_t width_ = 1;
  mutable std::vector<double> buffer_;
};

// The interval being stepped: u held (switched inside it at an input switch), d = V w the disturbance the FMU gets,
// the exosystem segment (ẇ = W w) and its state w.
struct Interval {
  Eigen::VectorXd u;
  mutable Eigen::VectorXd d;
  sim::ExosystemSegment segment;
  Eigen::VectorXd w;
};

// Model exchange (sdk/fmu_plant.h): the plant's integrator over z = [x_c; w], the FMU's event indicators its root
// functions, the FMU's event iteration at a state event, a time event or when completedIntegratorStep asks for it.
// Neither copied nor moved: the integrator's functions hold `this`.
class ModelExchange {
 public:
  // After initialization (the FMU in Event Mode): its event iteration, then Continuous-Time Mode and x_c read.
  ModelExchange(const PlantInstance& fmu, Interval& interval, Eigen::Index q, const sim::IntegratorOptions& options)
      : fmu_(fmu), inst_(fmu.instance()), interval_(interval), q_(q), options_(options) {
    inst_.handle_event();  // ME is in Event Mode after initialization
    inst_.enter_continuous_time_mode();
    nx_ = static_cast<Eigen::Index>(inst_.number_of_continuous_states());
    nz_ = static_cast<Eigen::Index>(inst_.number_of_event_indicators());
    xc_.resize(nx_);
    z_.resize(nx_ + q_);
    derivatives_.resize(nx_);
    indicators_.resize(nz_);
    inst_.get_continuous_states(span(xc_));
  }
  ModelExchange(const ModelExchange&) = delete;
  ModelExchange& operator=(const ModelExchange&) = delete;

  // Model exchange over [a, b] with u held: z = [x_c; w], d = V w.
  void integrate(double a, double b) {
    if (!integrator_) {
      integrator_ = sim::make_integrator(
          nx_ + q_,
          [this](double t, const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::VectorXd> zdot) {
            evaluate(t, z);
            inst_.get_derivatives(span(derivatives_));
            zdot.head(nx_) = derivatives_;
            zdot.tail(q_).noalias() = interval_.segment.W * z.tail(q_);
          },
          options_);
      if (nz_ > 0) {
        integrator_->set_roots(static_cast<int>(nz_), [this](double t, const Eigen::Ref<const Eigen::VectorXd>& z,
                                                             Eigen::Ref<Eigen::VectorXd> e) {
          evaluate(t, z);
          inst_.get_event_indicators(span(indicators_));
          e = indicators_;
        });
      }
    }
    z_.head(nx_) = xc_;
    z_.tail(q_) = interval_.w;
    integrator_->reset(a, z_);
    double t = a;
    while (t < b) {
      const double target = next_time_event_ && *next_time_event_ > t && *next_time_event_ < b ? *next_time_event_ : b;
      const auto z = integrator_->advance_to(target);
      t = integrator_->time();
      z_ = z;
      evaluate(t, z_);
      xc_ = z_.head(nx_);
      interval_.w = z_.tail(q_);
      bool event = !integrator_->roots_found().empty() || (next_time_event_ && t >= *next_time_event_);
      const auto step = inst_.completed_integrator_step();
      if (step.terminate) throw std::runtime_error(fmu_.file_name() + " asked to terminate the simulation at t = " + config::format_double(t) + " s");
      event = event || step.enter_event_mode;
      if (!event) continue;
      const auto update = inst_.handle_event();
      inst_.enter_continuous_time_mode();
      if (update.terminate) throw std::runtime_error(fmu_.file_name() + " asked to terminate the simulation at t = " + config::format_double(t) + " s");
      next_time_event_ = update.next_event_time;
      if (update.continuous_states_changed) inst_.get_continuous_states(span(xc_));
      z_.head(nx_) = xc_;
      if (t < b) integrator_->reset(t, z_);
    }
  }

 private:
  // The FMU at (t, z): its time, continuous states and inputs (u held, d = V w).
  void evaluate(double t, const Eigen::Ref<const Eigen::VectorXd>& z) const {
    inst_.set_time(t);
    if (nx_ > 0) {
      scratch_ = z.head(nx_);
      inst_.set_continuous_states({scratch_.data(), static_cast<std::size_t>(nx_)});
    }
    interval_.d.noalias() = interval_.segment.V * z.tail(q_);
    fmu_.set_inputs(interval_.u, interval_.d);
  }

  const PlantInstance& fmu_;
  fmi::Instance& inst_;
  Interval& interval_;
  Eigen::Index q_;
  sim::IntegratorOptions options_;
  Eigen::Index nx_ = 0, nz_ = 0;
  std::unique_ptr<sim::Integrator> integrator_;
  Eigen::VectorXd xc_, z_, derivatives_, indicators_;
  mutable Eigen::VectorXd scratch_;
  std::optional<double> next_time_event_;
};

// The plant: model exchange (ModelExchange) or co-simulation (co_simulate) over each interval, split at the input
// switches; y from the FMU's output variables, or the nominal output map without them.
class FmuPlant final : public sim::PlantSimulator {
 public:
  explicit FmuPlant(const config::Scenario& s)
      : nominal_(s.plant.model),
        n_(s.plant.model.states()),
        m_(s.plant.model.inputs()),
        p_(s.plant.model.outputs()),
        q_(s.disturbance.W.rows()),
        substeps_(s.plant.fmu->substeps),
        fmu_(*s.plant.fmu, n_, m_, p_) {
    fmi::Instance& inst = fmu_.instance();
    const bool me = fmu_.model_exchange();
    inst.enter_initialization(0.0, me ? std::nullopt : std::optional<double>(s.plant.integrator.rtol), s.time.duration);
    inst.exit_initialization();
    if (me) me_.emplace(fmu_, interval_, q_, s.plant.integrator);
    interval_.u.setZero(m_);
    interval_.d.setZero(m_);
    interval_.w.setZero(q_);
    x0_.resize(n_);
    fmu_.read_state(x0_);
  }

  Eigen::Index states() const override { return n_; }
  Eigen::Index inputs() const override { return m_; }
  Eigen::Index outputs() const override { return p_; }
  Eigen::VectorXd initial_state() const override { return x0_; }
  const Eigen::VectorXd& last_w() const override { return interval_.w; }

  void advance(double t0, double t1, Eigen::Ref<Eigen::VectorXd> x, const Eigen::Ref<const Eigen::VectorXd>& u,
               const std::vector<sim::InputSwitch>& switches, const sim::ExosystemSegment& segment) override {
    if (x.size() != n_ || u.size() != m_) throw std::invalid_argument("FMU plant step: x or u has the wrong size");
    if (segment.W.rows() != q_ || segment.w.size() != q_ || segment.V.rows() != m_) {
      throw std::invalid_argument("FMU plant step: the disturbance segment's W, V, w do not fit the plant");
    }
    interval_.segment = segment;
    interval_.w = segment.w;
    double a = t0;
    interval_.u = u;
    try {
      for (std::size_t i = 0; i <= switches.size(); ++i) {
        const double b = i < switches.size() ? switches[i].t : t1;
        if (b > a) {
          if (me_) me_->integrate(a, b);
          else co_simulate(a, b, t0);
        }
        if (i < switches.size()) interval_.u = switches[i].u;
        a = std::max(a, b);
      }
      fmu_.read_state(x);
    } catch (const std::exception& e) {  // name the sample interval (the plant service adds nothing to it)
      throw std::runtime_error(std::string(e.what()) + " (the sample interval [" + config::format_double(t0) + ", " +
                               config::format_double(t1) + "] s)");
    }
  }

  void output_into(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& d,
                   Eigen::Ref<Eigen::VectorXd> y) const override {
    if (!fmu_.has_output()) {
      nominal_.output(t, x, d, y);
      return;
    }
    interval_.d = d;  // the inputs at t_k: the input held over the last interval, the disturbance d_k
    fmu_.set_inputs(interval_.u, interval_.d);
    fmu_.read_output(y);
  }

 private:
  // Co-simulation over [a, b] (t_k = t0): `substeps` doSteps, inputs at each one's midpoint, w exact.
  void co_simulate(double a, double b, double t0) {
    const sim::ExosystemSegment& segment = interval_.segment;
    const auto substeps = std::max<std::int64_t>(1, substeps_);
    const double h = (b - a) / static_cast<double>(substeps);
    for (std::int64_t i = 0; i < substeps; ++i) {
      const double ts = a + h * static_cast<double>(i);
      const double mid = ts + h / 2;
      interval_.d.noalias() = segment.V * (linalg::expm(segment.W * (mid - t0)) * segment.w);
      fmu_.set_inputs(interval_.u, interval_.d);
      const auto r = fmu_.instance().do_step(ts, h);
      if (r.terminate || r.early_return) {
        throw std::runtime_error(fmu_.file_name() + " ended its doStep from t = " + config::format_double(ts) + " s early (" +
                                 (r.terminate ? "it asked to terminate" : "early return") + ")");
      }
    }
    interval_.w = linalg::expm(segment.W * (b - t0)) * segment.w;
  }

  model::PlantModel nominal_;
  Eigen::Index n_, m_, p_, q_;
  std::int64_t substeps_;
  PlantInstance fmu_;
  Interval interval_;
  std::optional<ModelExchange> me_;  // empty: co-simulation
  Eigen::VectorXd x0_;
};

}  // namespace

std::unique_ptr<sim::PlantSimulator> make_fmu_plant(const config::Scenario& scenario) {
  if (!scenario.plant.fmu) throw std::invalid_argument("the scenario's plant has no fmu section");
  return std::make_unique<FmuPlant>(scenario);
}

namespace {

// The entries of `names` (FMU variables) as n signals, or nothing when their sizes cannot be told from the
// description alone: scalars are one entry each; a single variable is all n entries (an array: name[1] … name[n]).
std::vector<config::SignalName> signals_of(const fmi::ModelDescription& md, const std::vector<std::string>& names, Eigen::Index n) {
  std::vector<const fmi::Variable*> vars;
  for (const auto& name : names) {
    const auto it = std::find_if(md.variables.begin(), md.variables.end(), [&](const fmi::Variable& v) { return v.name == name; });
    if (it == md.variables.end()) return {};  // the plant's own binding says what is wrong
    vars.push_back(&*it);
  }
  std::vector<config::SignalName> out;
  const auto clip = [](std::string t) { return t.size() > 40 ? t.substr(0, 40) : t; };  // signals' limit: 40 bytes
  if (vars.size() == 1 && !vars[0]->dimensions.empty()) {
    for (Eigen::Index i = 0; i < n; ++i) out.push_back({clip(vars[0]->name + "[" + std::to_string(i + 1) + "]"), clip(vars[0]->unit)});
    return out;
  }
  for (const auto* v : vars) {
    if (!v->dimensions.empty()) return {};
    out.push_back({clip(v->name), clip(v->unit)});
  }
  if (static_cast<Eigen::Index>(out.size()) != n) return {};
  for (auto& e : out) {
    if (e.name.find('|') != std::string::npos || e.unit.find('|') != std::string::npos) return {};
  }
  return out;
}

}  // namespace

std::string complete_signals_from_fmu(config::Scenario& scenario) {
  if (!scenario.plant.fmu) return {};
  const auto& f = *scenario.plant.fmu;
  auto& sig = scenario.signals;
  const bool want_x = sig.x.empty(), want_y = sig.y.empty() && !f.output.empty();
  if (!want_x && !want_y) return {};
  const std::filesystem::path path(f.path);
  fmi::TempDir dir("dobcsim-fmu-units-");
  fmi::extract_zip(path, dir.path(), fmi::Limits{}, path.filename().string());
  std::ifstream in(dir.path() / "modelDescription.xml", std::ios::binary);
  if (!in) return {};  // the plant's check reports a package without one
  std::ostringstream text;
  text << in.rdbuf();
  const auto md = fmi::parse_model_description(text.str(), path.filename().string() + ": modelDescription.xml");
  std::string taken;
  if (want_x) {
    sig.x = signals_of(md, f.state, scenario.plant.model.states());
    if (!sig.x.empty()) taken = "x";
  }
  if (want_y) {
    sig.y = signals_of(md, f.output, scenario.plant.model.outputs());
    if (!sig.y.empty()) taken += taken.empty() ? "y" : " and y";
  }
  if (taken.empty()) return {};
  std::string units;
  for (const auto& e : sig.x) units += (units.empty() ? "" : ", ") + e.name + (e.unit.empty() ? "" : " [" + e.unit + "]");
  return "the names and units of " + taken + " are the FMU's (" + path.filename().string() + ": " + units + ")";
}

}  // namespace dobcsim::sdk
