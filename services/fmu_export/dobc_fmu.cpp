// The paper's DOBC as an FMI 2.0 co-simulation FMU (docs/fmi.md, "The paper's DOBC as an FMU"): the disturbance
// observer (13), discretised exactly for a zero-order hold at the step h, and the law (7) u = −d̂ + K x, with
// dobcsim's own code for both (estimation::DisturbanceObserver, control::ControlLaw, compiled into this library),
// so that the FMU computes what dobcsim's built-in observer and law compute, to the bit.
//
// The FMI 2.0 declarations are tests/fmi/fmus/include/fmi2_decl.h, the project's own, written from the standard's
// text. Only the fmi2* functions are exported (a version script); every one of the standard's is defined, the
// Model Exchange ones and those of capabilities the FMU does not declare returning fmi2Error.
//
// Semantics at a communication point t_k (after initialization, or after doStep(t_{k−1}, h)):
//   set x = x_k  →  get u, d_hat, w_hat:  ŵ_k = v_k − L x_k,  d̂_k = V ŵ_k,  u_k = −d̂_k + K x_k
//   doStep(t_k, h): v_{k+1} = Φ v_k + Γ [x_k; u_k (or u_applied); f01(x_k, t_k)], Φ = e^{Mh}, Γ its ZOH integral.
// v_0 = ŵ0 + L x_{k0}, from the x set before the first doStep (recomputed whenever x changes before it). Outputs are
// computed when they are read, from the inputs then set (direct feedthrough of x); doStep takes exactly the step
// h the parameters give (Φ, Γ are computed for it at exitInitializationMode) from the time the FMU is at.
#include "dobc_fmu_config.h"

#include "fmi2_decl.h"

#include "dobcsim/control/control_law.h"
#include "dobcsim/estimation/disturbance_observer.h"

#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {
using namespace dobcsim;
using fmu_export::Block;
using fmu_export::Causality;

enum class Mode { Instantiated, Initialization, Step, Terminated, Failed };

struct Dobc {
  std::string name;
  fmi2CallbackFunctions callbacks{};
  bool logging = false;
  fmu_export::Resource resource;
  std::vector<Block> blocks;
  std::vector<double> real;  // every Real variable, by value reference
  bool use_u_applied = false;
  Mode mode = Mode::Instantiated;
  double start_time = 0.0;
  double time = 0.0;

  std::optional<estimation::DisturbanceObserver> dob;
  std::optional<control::ControlLaw> law;
  double h = 0.0;
  bool started = false;  // v is v_k (false: before the first doStep, v_0 = ŵ0 + L x for the x set now)
  Eigen::VectorXd v, v_next, w_hat0, x, u_in, w, d_hat, u;
  bool outputs_valid = false;

  void log(fmi2Status status, const char* category, const std::string& message) const {
    if (callbacks.logger == nullptr) return;
    if (status == fmi2OK && !logging) return;
    callbacks.logger(callbacks.componentEnvironment, name.c_str(), status, category, "%s", message.c_str());
  }
  fmi2Status fail(const std::string& message, bool fatal = false) {
    log(fatal ? fmi2Fatal : fmi2Error, fatal ? "logStatusFatal" : "logStatusError", message);
    mode = Mode::Failed;
    return fatal ? fmi2Fatal : fmi2Error;
  }
  // An error that leaves the instance usable (a call in the wrong state, an unknown value reference).
  fmi2Status refuse(const std::string& message) const {
    log(fmi2Error, "logStatusError", message);
    return fmi2Error;
  }

  const Block* block_of(fmi2ValueReference vr) const {
    for (const auto& b : blocks) {
      if (vr >= b.first_vr && vr < b.first_vr + static_cast<fmi2ValueReference>(b.size())) return &b;
    }
    return nullptr;
  }
  Eigen::MatrixXd matrix(const std::string& n) const {
    const auto& b = fmu_export::block(blocks, n);
    Eigen::MatrixXd out(b.rows, b.cols);
    for (int i = 0; i < b.rows; ++i) {
      for (int j = 0; j < b.cols; ++j) out(i, j) = real[b.first_vr + static_cast<std::size_t>(i * b.cols + j)];
    }
    return out;
  }
  void read_vector(const char* n, Eigen::VectorXd& out) const {
    const auto& b = fmu_export::block(blocks, n);
    out.resize(b.size());
    for (int i = 0; i < b.size(); ++i) out[i] = real[b.first_vr + static_cast<std::size_t>(i)];
  }
  void write_vector(const char* n, const Eigen::VectorXd& v) {
    const auto& b = fmu_export::block(blocks, n);
    for (int i = 0; i < b.size(); ++i) real[b.first_vr + static_cast<std::size_t>(i)] = v[i];
  }

  void reset_values() {
    real = resource.start;
    use_u_applied = resource.use_u_applied;
    dob.reset();
    law.reset();
    started = false;
    outputs_valid = false;
    time = start_time = 0.0;
  }

  // Φ, Γ for h, and the law, from the parameters (exitInitializationMode).
  void build() {
    const auto& s = resource.sizes;
    model::PlantModel plant;
    plant.A0 = matrix("A0");
    plant.B0 = matrix("B0");
    plant.F01 = matrix("F01");
    plant.f01 = model::NonlinearFunction(s.q1, resource.terms);
    plant.f01.check_state_dimension(s.n);
    h = real[fmu_export::block(blocks, "h").first_vr];
    if (!(h > 0.0) || !std::isfinite(h)) throw std::invalid_argument("h must be a finite number > 0");
    for (const char* n : {"K", "L", "w_hat0", "A0", "B0", "F01", "W", "V"}) model::require_finite(matrix(n), n);
    dob.emplace(plant, matrix("W"), matrix("V"), matrix("L"), h, estimation::Discretization::ZeroOrderHold);
    law.emplace(control::LawKind::Dobc, matrix("K"));
    read_vector("w_hat0", w_hat0);
    started = false;
    outputs_valid = false;
  }

  // The outputs at the current point from the inputs set now: the built-in observer's and law's arithmetic
  // (common/sdk/src/observers.cpp, PaperDisturbanceObserver::update_into; control::ControlLaw::evaluate).
  void compute_outputs() {
    if (outputs_valid) return;
    read_vector("x", x);
    if (!started) v = dob->initial_v(x, w_hat0);  // v_0 such that ŵ_0 = ŵ0 for the x of the first point
    w = v;
    w.noalias() -= dob->L() * x;  // ŵ_k = v_k − L x_k
    d_hat.resize(dob->V().rows());
    d_hat.noalias() = dob->V() * w;  // d̂_k = V ŵ_k
    law->evaluate(x, d_hat, u);      // u_k = −d̂_k + K x_k
    write_vector("w_hat", w);
    write_vector("d_hat", d_hat);
    write_vector("u", u);
    outputs_valid = true;
  }

  fmi2Status do_step(double t, double step) {
    if (mode != Mode::Step) return refuse("fmi2DoStep: not after fmi2ExitInitializationMode");
    const double tol = 1e-9 * std::max(1.0, std::abs(t));
    if (std::abs(step - h) > 1e-9 * h) {
      return refuse("fmi2DoStep: communicationStepSize " + fmu_export::hex(step) + " (" + std::to_string(step) +
                    " s), but the observer is discretised for h = " + std::to_string(h) +
                    " s (parameter h); step with h, or set h before initialization");
    }
    if (std::abs(t - time) > tol) {
      return refuse("fmi2DoStep: currentCommunicationPoint " + std::to_string(t) + " s, the FMU is at " + std::to_string(time) +
                    " s");
    }
    compute_outputs();  // u_k from x_k (and v_0 if this is the first step)
    started = true;
    if (use_u_applied) {
      read_vector("u_applied", u_in);
    } else {
      u_in = u;
    }
    dob->next_v(t, v, x, u_in, v_next);  // v_{k+1} = Φ v_k + Γ [x_k; u_k; f01(x_k, t_k)]
    v.swap(v_next);
    time = t + step;
    outputs_valid = false;
    return fmi2OK;
  }
};

Dobc* self(fmi2Component c) { return static_cast<Dobc*>(c); }

// Every entry point: no exception crosses into the importer.
template <class F>
fmi2Status guarded(fmi2Component c, const char* function, F&& f) {
  if (c == nullptr) return fmi2Error;
  auto* d = self(c);
  if (d->mode == Mode::Failed) return d->refuse(std::string(function) + ": the instance failed before; only fmi2FreeInstance");
  try {
    return f(*d);
  } catch (const std::exception& e) {
    return d->fail(std::string(function) + ": " + e.what());
  } catch (...) {
    return d->fail(std::string(function) + ": unknown error");
  }
}

std::string uri_to_path(const char* uri) {
  std::string s = uri == nullptr ? "" : uri;
  if (s.rfind("file://", 0) == 0) {
    s = s.substr(7);
    if (!s.empty() && s[0] != '/') s = s.substr(s.find('/'));  // file://host/path
  } else if (s.rfind("file:", 0) == 0) {
    s = s.substr(5);
  }
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size()) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  if (!out.empty() && out.back() != '/') out += '/';
  return out;
}

fmi2Status unsupported(fmi2Component c, const char* function, const char* why) {
  if (c == nullptr) return fmi2Error;
  return self(c)->refuse(std::string(function) + ": " + why);
}
constexpr const char* kNotMe = "this FMU is co-simulation only (no ModelExchange in its modelDescription.xml)";
}  // namespace

extern "C" {

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t, const fmi2String[]) {
  if (c == nullptr) return fmi2Error;
  self(c)->logging = loggingOn != fmi2False;
  return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID, fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions* functions, fmi2Boolean, fmi2Boolean loggingOn) {
  const auto say = [&](const std::string& message) {
    if (functions != nullptr && functions->logger != nullptr) {
      functions->logger(functions->componentEnvironment, instanceName ? instanceName : "", fmi2Error, "logStatusError", "%s",
                        message.c_str());
    }
  };
  try {
    if (fmuType != fmi2CoSimulation) {
      say("fmi2Instantiate: this FMU is co-simulation only");
      return nullptr;
    }
    auto d = std::make_unique<Dobc>();
    d->name = instanceName ? instanceName : "";
    if (functions != nullptr) d->callbacks = *functions;
    d->logging = loggingOn != fmi2False;
    const std::string file = uri_to_path(fmuResourceLocation) + fmu_export::kResourceFile;
    std::ifstream in(file);
    if (!in) {
      say("fmi2Instantiate: cannot read " + file + " (fmuResourceLocation " +
          (fmuResourceLocation ? fmuResourceLocation : "NULL") + ")");
      return nullptr;
    }
    try {
      d->resource = fmu_export::read_resource(in);
    } catch (const std::exception& e) {
      say("fmi2Instantiate: " + file + ": " + e.what());
      return nullptr;
    }
    if (fmuGUID == nullptr || d->resource.guid != fmuGUID) {
      say("fmi2Instantiate: GUID " + std::string(fmuGUID ? fmuGUID : "NULL") + " is not this FMU's (" + d->resource.guid + ")");
      return nullptr;
    }
    d->blocks = fmu_export::real_blocks(d->resource.sizes);
    d->reset_values();
    d->log(fmi2OK, "logEvents", "instantiated: n = " + std::to_string(d->resource.sizes.n) + ", m = " +
                                    std::to_string(d->resource.sizes.m) + ", q = " + std::to_string(d->resource.sizes.q));
    return d.release();
  } catch (const std::exception& e) {
    say(std::string("fmi2Instantiate: ") + e.what());
    return nullptr;
  }
}

void fmi2FreeInstance(fmi2Component c) { delete self(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean, fmi2Real, fmi2Real startTime, fmi2Boolean, fmi2Real) {
  return guarded(c, "fmi2SetupExperiment", [&](Dobc& d) {
    if (d.mode != Mode::Instantiated) return d.refuse("fmi2SetupExperiment: only after fmi2Instantiate");
    d.start_time = d.time = startTime;
    return fmi2OK;
  });
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
  return guarded(c, "fmi2EnterInitializationMode", [&](Dobc& d) {
    if (d.mode != Mode::Instantiated) return d.refuse("fmi2EnterInitializationMode: only after fmi2Instantiate");
    d.mode = Mode::Initialization;
    return fmi2OK;
  });
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  return guarded(c, "fmi2ExitInitializationMode", [&](Dobc& d) {
    if (d.mode != Mode::Initialization) return d.refuse("fmi2ExitInitializationMode: not in initialization mode");
    try {
      d.build();
    } catch (const std::exception& e) {
      return d.fail(std::string("fmi2ExitInitializationMode: the parameters do not make an observer and a law: ") + e.what());
    }
    d.time = d.start_time;
    d.mode = Mode::Step;
    return fmi2OK;
  });
}

fmi2Status fmi2Terminate(fmi2Component c) {
  return guarded(c, "fmi2Terminate", [&](Dobc& d) {
    if (d.mode != Mode::Step) return d.refuse("fmi2Terminate: not initialized");
    d.mode = Mode::Terminated;
    return fmi2OK;
  });
}

fmi2Status fmi2Reset(fmi2Component c) {
  if (c == nullptr) return fmi2Error;
  auto& d = *self(c);
  d.reset_values();
  d.mode = Mode::Instantiated;
  return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
  return guarded(c, "fmi2GetReal", [&](Dobc& d) {
    for (size_t i = 0; i < nvr; ++i) {
      const Block* b = d.block_of(vr[i]);
      if (b == nullptr) return d.refuse("fmi2GetReal: no Real variable has value reference " + std::to_string(vr[i]));
      if (b->causality == Causality::Output) {
        if (d.mode != Mode::Step && d.mode != Mode::Terminated) {
          return d.refuse("fmi2GetReal: the outputs are computed from the observer, after fmi2ExitInitializationMode");
        }
        d.compute_outputs();
      }
      value[i] = b->causality == Causality::Independent ? d.time : d.real[vr[i]];
    }
    return fmi2OK;
  });
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
  return guarded(c, "fmi2SetReal", [&](Dobc& d) {
    for (size_t i = 0; i < nvr; ++i) {
      const Block* b = d.block_of(vr[i]);
      if (b == nullptr) return d.refuse("fmi2SetReal: no Real variable has value reference " + std::to_string(vr[i]));
      if (b->causality == Causality::Output || b->causality == Causality::Independent) {
        return d.refuse("fmi2SetReal: " + b->name + " cannot be set");
      }
      if (b->causality == Causality::Parameter && d.mode != Mode::Instantiated && d.mode != Mode::Initialization) {
        return d.refuse("fmi2SetReal: the parameter " + b->name + " is fixed after initialization");
      }
      if (b->causality == Causality::Input && d.mode == Mode::Terminated) return d.refuse("fmi2SetReal: terminated");
      d.real[vr[i]] = value[i];
      if (b->causality == Causality::Input && b->name == "x") d.outputs_valid = false;
    }
    return fmi2OK;
  });
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
  return guarded(c, "fmi2GetBoolean", [&](Dobc& d) {
    for (size_t i = 0; i < nvr; ++i) {
      if (vr[i] != fmu_export::use_u_applied_vr(d.resource.sizes)) {
        return d.refuse("fmi2GetBoolean: no Boolean variable has value reference " + std::to_string(vr[i]));
      }
      value[i] = d.use_u_applied ? fmi2True : fmi2False;
    }
    return fmi2OK;
  });
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
  return guarded(c, "fmi2SetBoolean", [&](Dobc& d) {
    for (size_t i = 0; i < nvr; ++i) {
      if (vr[i] != fmu_export::use_u_applied_vr(d.resource.sizes)) {
        return d.refuse("fmi2SetBoolean: no Boolean variable has value reference " + std::to_string(vr[i]));
      }
      if (d.mode != Mode::Instantiated && d.mode != Mode::Initialization) {
        return d.refuse("fmi2SetBoolean: the parameter use_u_applied is fixed after initialization");
      }
      d.use_u_applied = value[i] != fmi2False;
    }
    return fmi2OK;
  });
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference[], size_t nvr, fmi2Integer[]) {
  return nvr == 0 ? fmi2OK : unsupported(c, "fmi2GetInteger", "this FMU has no Integer variables");
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2Integer[]) {
  return nvr == 0 ? fmi2OK : unsupported(c, "fmi2SetInteger", "this FMU has no Integer variables");
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference[], size_t nvr, fmi2String[]) {
  return nvr == 0 ? fmi2OK : unsupported(c, "fmi2GetString", "this FMU has no String variables");
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2String[]) {
  return nvr == 0 ? fmi2OK : unsupported(c, "fmi2SetString", "this FMU has no String variables");
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate*) { return unsupported(c, "fmi2GetFMUstate", "canGetAndSetFMUstate is false"); }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate) { return unsupported(c, "fmi2SetFMUstate", "canGetAndSetFMUstate is false"); }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate*) { return unsupported(c, "fmi2FreeFMUstate", "canGetAndSetFMUstate is false"); }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate, size_t*) {
  return unsupported(c, "fmi2SerializedFMUstateSize", "canSerializeFMUstate is false");
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate, fmi2Byte[], size_t) {
  return unsupported(c, "fmi2SerializeFMUstate", "canSerializeFMUstate is false");
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte[], size_t, fmi2FMUstate*) {
  return unsupported(c, "fmi2DeSerializeFMUstate", "canSerializeFMUstate is false");
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2ValueReference[], size_t,
                                        const fmi2Real[], fmi2Real[]) {
  return unsupported(c, "fmi2GetDirectionalDerivative", "providesDirectionalDerivative is false");
}

fmi2Status fmi2EnterEventMode(fmi2Component c) { return unsupported(c, "fmi2EnterEventMode", kNotMe); }
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo*) { return unsupported(c, "fmi2NewDiscreteStates", kNotMe); }
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { return unsupported(c, "fmi2EnterContinuousTimeMode", kNotMe); }
fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean, fmi2Boolean*, fmi2Boolean*) {
  return unsupported(c, "fmi2CompletedIntegratorStep", kNotMe);
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real) { return unsupported(c, "fmi2SetTime", kNotMe); }
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real[], size_t) { return unsupported(c, "fmi2SetContinuousStates", kNotMe); }
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real[], size_t) { return unsupported(c, "fmi2GetDerivatives", kNotMe); }
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real[], size_t) { return unsupported(c, "fmi2GetEventIndicators", kNotMe); }
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real[], size_t) { return unsupported(c, "fmi2GetContinuousStates", kNotMe); }
fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real[], size_t) {
  return unsupported(c, "fmi2GetNominalsOfContinuousStates", kNotMe);
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[], const fmi2Real[]) {
  return unsupported(c, "fmi2SetRealInputDerivatives", "canInterpolateInputs is false");
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[], fmi2Real[]) {
  return unsupported(c, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder is 0");
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize, fmi2Boolean) {
  return guarded(c, "fmi2DoStep", [&](Dobc& d) { return d.do_step(currentCommunicationPoint, communicationStepSize); });
}
fmi2Status fmi2CancelStep(fmi2Component c) { return unsupported(c, "fmi2CancelStep", "doStep never returns fmi2Pending"); }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind, fmi2Status*) {
  return unsupported(c, "fmi2GetStatus", "doStep never returns fmi2Pending or fmi2Discard");
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
  if (c == nullptr || value == nullptr) return fmi2Error;
  if (s == fmi2LastSuccessfulTime) {
    *value = self(c)->time;
    return fmi2OK;
  }
  return unsupported(c, "fmi2GetRealStatus", "only fmi2LastSuccessfulTime");
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind, fmi2Integer*) {
  return unsupported(c, "fmi2GetIntegerStatus", "no integer status");
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value) {
  if (c == nullptr || value == nullptr) return fmi2Error;
  if (s == fmi2Terminated) {
    *value = fmi2False;
    return fmi2OK;
  }
  return unsupported(c, "fmi2GetBooleanStatus", "only fmi2Terminated");
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind, fmi2String*) {
  return unsupported(c, "fmi2GetStringStatus", "no string status");
}

}  // extern "C"
