// Instance: one FMU instance driven through the FMI 2.0 / 3.0 state machine (fmu.hpp).
//
// Every FMI call on an instance goes through InstanceCall's checks: call(), or its before() and after() by hand
// where the raw status is needed first (fmi2DoStep's Discard with fmi2Terminated asks the FMU's status functions,
// which are queries, before after() maps the status). Instantiation and freeing are outside them: the first has no
// instance yet, the second must run whatever state it is in. The checks
// - refuse to call an instance that failed (Error/Fatal) or an FMU that returned Fatal anywhere;
// - make this instance's log context the thread's current one (for FMUs that log with a NULL environment);
// - map the returned status: Warning to the log sink, Discard/Error/Fatal to FmuError (Error/Fatal also mark
//   the instance Failed; Fatal marks the whole FMU), quoting what the FMU logged during the call;
// - rethrow an exception the log sink threw inside the C callback, once the call has returned.
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <iostream>
#include <limits>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "dobcsim/fmi/fmu.hpp"
#include "loaded.hpp"
#include "util.hpp"

namespace dobcsim::fmi {

namespace fs = std::filesystem;

const char* to_string(InstanceState state) {
  switch (state) {
    case InstanceState::Instantiated: return "Instantiated";
    case InstanceState::Configuration: return "Configuration Mode";
    case InstanceState::Initialization: return "Initialization Mode";
    case InstanceState::Event: return "Event Mode";
    case InstanceState::ContinuousTime: return "Continuous-Time Mode";
    case InstanceState::Step: return "Step Mode";
    case InstanceState::Terminated: return "Terminated";
    case InstanceState::Failed: return "Failed";
  }
  return "?";
}

namespace detail {

// What the C callbacks reach through the instance environment pointer. Heap-allocated, so its address stays the
// same when the Instance is moved.
struct LogContext {
  LogSink sink;
  std::string fmu;
  std::exception_ptr pending;   // the first exception the sink threw inside a callback
  std::string last_error;       // the last message with status Discard or worse (kept across calls)
  std::string during_call;      // the most severe (latest of equal severity) message logged during the current call
  Status during_call_status = Status::Ok;
  bool logged_during_call = false;

  void deliver(Status status, const char* category, const char* message) noexcept {
    try {
      const std::string_view cat = category != nullptr ? category : "";
      const std::string_view msg = message != nullptr ? message : "";
      if (!logged_during_call || static_cast<int>(status) >= static_cast<int>(during_call_status)) {
        during_call.assign(msg);
        during_call_status = status;
        logged_during_call = true;
      }
      if (static_cast<int>(status) >= static_cast<int>(Status::Discard)) last_error.assign(msg);
      if (sink) sink(status, cat, msg);
    } catch (...) {
      if (!pending) pending = std::current_exception();
    }
  }
};

namespace {

thread_local LogContext* t_current = nullptr;  // the context of the FMI call in progress on this thread

Status map_status(int raw, bool fmi2) {
  switch (raw) {
    case 0: return Status::Ok;
    case 1: return Status::Warning;
    case 2: return Status::Discard;
    case 3: return Status::Error;
    case 4: return Status::Fatal;
    case 5:
      if (fmi2) return Status::Pending;
      [[fallthrough]];
    default: return Status::Error;
  }
}

void log_without_context(const char* category, const char* message) noexcept {
  // A message from an FMU that gave no environment pointer outside any call of ours: not lost, but printed.
  std::fprintf(stderr, "FMU log [%s]: %s\n", category != nullptr ? category : "", message != nullptr ? message : "");
}

}  // namespace

extern "C" {

static void fmi3_log_message(fmi3InstanceEnvironment environment, fmi3Status status, fmi3String category,
                             fmi3String message) {
  auto* ctx = environment != nullptr ? static_cast<LogContext*>(environment) : t_current;
  if (ctx == nullptr) {
    log_without_context(category, message);
    return;
  }
  ctx->deliver(map_status(status, false), category, message);
}

__attribute__((format(printf, 5, 6))) static void fmi2_logger(fmi2ComponentEnvironment environment,
                                                              fmi2String /*instanceName*/, fmi2Status status,
                                                              fmi2String category, fmi2String message, ...) {
  char small[1024];
  std::string large;
  const char* text = "";
  if (message != nullptr) {
    va_list args;
    va_start(args, message);
    va_list copy;
    va_copy(copy, args);
    const int n = std::vsnprintf(small, sizeof small, message, args);
    va_end(args);
    text = small;
    if (n >= static_cast<int>(sizeof small)) {
      try {
        large.resize(static_cast<std::size_t>(n) + 1);
        std::vsnprintf(large.data(), large.size(), message, copy);
        text = large.c_str();
      } catch (...) {
        // out of memory: the message stays cut at 1023 characters
      }
    } else if (n < 0) {
      text = message;  // not a valid format: pass it on as it is
    }
    va_end(copy);
  }
  auto* ctx = environment != nullptr ? static_cast<LogContext*>(environment) : t_current;
  if (ctx == nullptr) {
    log_without_context(category, text);
    return;
  }
  ctx->deliver(map_status(status, true), category, text);
}

static void* fmi2_allocate(std::size_t count, std::size_t size) { return std::calloc(count, size); }
static void fmi2_free(void* pointer) { std::free(pointer); }

}  // extern "C"

namespace {

// canBeInstantiatedOnlyOncePerProcess, process-wide.
std::mutex g_once_mutex;
std::set<std::string> g_once_instantiated;

std::string file_uri(const fs::path& path) {
  std::string out = "file://";
  for (unsigned char c : path.string()) {
    const bool unreserved = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                            c == '.' || c == '_' || c == '~' || c == '/';
    if (unreserved) {
      out += static_cast<char>(c);
    } else {
      static const char hex[] = "0123456789ABCDEF";
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

template <typename To, typename From>
bool in_range(From value) {
  if constexpr (std::is_signed_v<From> == std::is_signed_v<To>) {
    return value >= std::numeric_limits<To>::min() && value <= std::numeric_limits<To>::max();
  } else if constexpr (std::is_signed_v<From>) {  // signed -> unsigned
    return value >= 0 && static_cast<std::make_unsigned_t<From>>(value) <= std::numeric_limits<To>::max();
  } else {  // unsigned -> signed
    return value <= static_cast<std::make_unsigned_t<To>>(std::numeric_limits<To>::max());
  }
}

}  // namespace

// The call wrapper (the top of this file): where the instance is in the FMI state machine, and every FMI call of it,
// checked before and its status mapped after.
struct InstanceCall {
  std::shared_ptr<LoadedFmu> fmu;
  std::unique_ptr<LogContext> log;
  void* component = nullptr;
  InstanceState state = InstanceState::Instantiated;
  InstanceState after_configuration = InstanceState::Instantiated;
  std::optional<double> time;
  std::optional<double> step_end;  // during do_step: t + h, for messages
  std::string failure;  // what made the instance fail

  [[nodiscard]] bool fmi2() const { return fmu->md.version == FmiVersion::Fmi2; }
  [[nodiscard]] int major() const { return fmi2() ? 2 : 3; }
  [[nodiscard]] const std::string& file() const { return fmu->file_name; }
  [[nodiscard]] bool me() const { return fmu->kind == Kind::ModelExchange; }

  [[noreturn]] void usage(const std::string& message) const { throw UsageError(file(), file() + ": " + message); }

  void require_kind(Kind kind, const char* what) const {
    if (fmu->kind != kind) {
      usage(std::string(what) + " is for " + to_string(kind) + "; this instance is " + to_string(fmu->kind));
    }
  }
  void require_state(std::initializer_list<InstanceState> allowed, const char* what) const {
    for (InstanceState s : allowed) {
      if (state == s) return;
    }
    std::string list;
    for (InstanceState s : allowed) list += std::string(list.empty() ? "" : " or ") + to_string(s);
    usage(std::string(what) + " is not allowed in " + to_string(state) + " (allowed in " + list + ")" +
          (state == InstanceState::Failed ? ": the instance failed earlier: " + failure : std::string()));
  }

  std::string at_time() const {
    if (!time) return std::string();
    return " at t = " + format_double(*time) + " s" +
           (step_end ? " (communication step to t = " + format_double(*step_end) + " s)" : std::string());
  }

  // Checks before any FMI call.
  void before(const char* function) {
    if (fmu->fatal) {
      throw FmuError(file(), function, Status::Fatal, time,
                     file() + ": " + function + " not called: an earlier call of this FMU returned " +
                         status_name(Status::Fatal, major()) + " (no function of it may be called again)");
    }
    if (state == InstanceState::Failed) {
      throw FmuError(file(), function, Status::Error, time,
                     file() + ": " + function + " not called: the instance failed earlier (" + failure +
                         "); it can only be freed");
    }
    log->during_call.clear();
    log->logged_during_call = false;
    log->during_call_status = Status::Ok;
  }

  // Looks at the status of a call that has returned, then rethrows what the sink threw during it.
  void after(const char* function, int raw) {
    const Status status = map_status(raw, fmi2());
    std::string sink_error;
    std::exception_ptr pending = std::exchange(log->pending, nullptr);
    if (status == Status::Ok || status == Status::Warning) {
      if (pending) std::rethrow_exception(pending);
      if (status == Status::Warning && log->sink) {
        log->sink(Status::Warning, "dobcsim",
                  std::string(function) + " returned " + status_name(status, major()) + at_time() +
                      (log->logged_during_call ? ": " + log->during_call : std::string()));
      }
      return;
    }
    if (pending) {
      try {
        std::rethrow_exception(pending);
      } catch (const std::exception& e) {
        sink_error = e.what();
      } catch (...) {
        sink_error = "an exception of unknown type";
      }
    }
    std::string message = file() + ": " + function + " returned " +
                          (raw >= 0 && raw <= (fmi2() ? 5 : 4) ? status_name(status, major())
                                                               : "an invalid status " + std::to_string(raw)) +
                          at_time();
    if (log->logged_during_call && !log->during_call.empty()) message += ": " + log->during_call;
    if (!sink_error.empty()) message += " (the log sink also threw: " + sink_error + ")";
    if (status == Status::Error || status == Status::Fatal || status == Status::Pending) {
      state = InstanceState::Failed;
      failure = message;
    }
    if (status == Status::Fatal) fmu->fatal = true;
    throw FmuError(file(), function, status, time, message);
  }

  template <typename F, typename... Args>
  void call(const char* function, F* f, Args... args) {
    before(function);
    LogContext* const previous = std::exchange(t_current, log.get());
    const int raw = f(component, args...);
    t_current = previous;
    after(function, raw);
  }
};

// Variables set and read by value reference: a Binding checked against this instance, the standard's rules for
// setting a variable in the current state, FMI 3.0's typed functions with conversion and range check.
struct InstanceValues : InstanceCall {
  std::uint64_t generation = 0;  // counts exit_configuration_mode calls: bindings of array variables go stale

  // What Binding::owner_ holds: the instance that made it.
  [[nodiscard]] const void* identity() const { return this; }

  void check_binding(const Binding& b, std::size_t count, const char* what) const {
    if (b.owner_ != identity()) usage(std::string(what) + "(" + b.name() + "): the binding was made by another instance");
    if (b.array_variable_ && b.generation_ != generation) {
      usage(std::string(what) + "(" + b.name() +
            "): the binding is stale: structural parameters changed since bind(); bind it again");
    }
    if (count != b.size()) {
      usage(std::string(what) + "(" + b.name() + "): " + std::to_string(count) + " values given, the variable has " +
            std::to_string(b.size()) + " (shape " + shape_text(b) + ")");
    }
  }
  static std::string shape_text(const Binding& b) {
    if (b.shape().empty()) return "scalar";
    std::string out = "[";
    for (std::size_t i = 0; i < b.shape().size(); ++i) out += (i ? "," : "") + std::to_string(b.shape()[i]);
    return out + "]";
  }

  // The standard's rules for setting a variable in the current state.
  void check_settable(const Binding& b) const {
    for (const Variable* v : b.variables()) {
      const std::string who = "cannot set " + detail::quote(v->name) + " (causality " + to_string(v->causality) +
                              ", variability " + to_string(v->variability) + ")";
      if (v->variability == Variability::Constant) usage(who + ": it is a constant");
      if (v->causality == Causality::Independent) {
        usage(who + ": the independent variable is set by set_time / do_step / enter_initialization");
      }
      const bool input = v->causality == Causality::Input;
      const bool structural = v->causality == Causality::StructuralParameter;
      const bool tunable_parameter = v->causality == Causality::Parameter && v->variability == Variability::Tunable;
      switch (state) {
        case InstanceState::Instantiated:
          if (structural) usage(who + ": structural parameters are set in Configuration Mode (enter_configuration_mode)");
          if (!input && v->initial != Initial::Exact && v->initial != Initial::Approx) {
            usage(who + ": only variables with initial exact or approx, and inputs, can be set before initialization");
          }
          break;
        case InstanceState::Configuration:
          if (!structural) usage(who + ": only structural parameters can be set in Configuration Mode");
          if (after_configuration != InstanceState::Instantiated && v->variability != Variability::Tunable) {
            usage(who + ": only tunable structural parameters can be set in Reconfiguration Mode");
          }
          break;
        case InstanceState::Initialization:
          if (structural) usage(who + ": structural parameters are set in Configuration Mode only");
          if (!input && v->initial != Initial::Exact) {
            usage(who + ": only variables with initial exact, and inputs, can be set in Initialization Mode");
          }
          break;
        case InstanceState::Event:
        case InstanceState::Step:
          if (!input && !tunable_parameter) {
            usage(who + ": only inputs and tunable parameters can be set after initialization");
          }
          break;
        case InstanceState::ContinuousTime:
          if (!input || v->variability != Variability::Continuous) {
            usage(who + ": only continuous inputs can be set in Continuous-Time Mode (tunable parameters and "
                        "discrete inputs in Event Mode)");
          }
          break;
        case InstanceState::Terminated:
        case InstanceState::Failed:
          require_state({InstanceState::Instantiated, InstanceState::Initialization, InstanceState::Event,
                         InstanceState::ContinuousTime, InstanceState::Step},
                        "setting a variable");
          break;
      }
    }
  }
  void check_gettable() const {
    if (state == InstanceState::Configuration) usage("variables cannot be read in Configuration Mode");
  }

  [[noreturn]] void wrong_type(const Binding& b, const char* what) const {
    const char* hint = is_float(b.type()) ? "set_float64/get_float64"
                       : b.type() == VarType::UInt64 ? "set_uint64/get_uint64 (or *_int64)"
                       : is_integer(b.type())        ? "set_int64/get_int64"
                       : b.type() == VarType::Boolean ? "set_boolean/get_boolean"
                       : b.type() == VarType::String  ? "set_string/get_string"
                                                      : "none: the loader does not support this type";
    usage(std::string(what) + "(" + b.name() + "): the variable is " + to_string(b.type()) + "; use " + hint);
  }

  [[nodiscard]] std::size_t nvr(const Binding& b) const { return b.value_references().size(); }
  [[nodiscard]] const fmi3ValueReference* vrs(const Binding& b) const { return b.value_references().data(); }

  // FMI 3.0 typed set/get with conversion and range check.
  template <typename T, typename Src>
  void set3(const Binding& b, fmi3SetTYPE<T>* f, const char* function, std::span<const Src> values) {
    std::vector<T> converted(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      if constexpr (std::is_integral_v<T> && std::is_integral_v<Src>) {
        if (!in_range<T>(values[i])) {
          usage("set(" + b.name() + "): value " + std::to_string(values[i]) + " at element " + std::to_string(i) +
                " is out of range for " + to_string(b.type()) + " [" +
                std::to_string(std::numeric_limits<T>::min()) + ", " + std::to_string(std::numeric_limits<T>::max()) +
                "]");
        }
      }
      converted[i] = static_cast<T>(values[i]);
    }
    if (values.empty()) return;
    call(function, f, vrs(b), nvr(b), converted.data(), converted.size());
  }
  template <typename T, typename Dst>
  void get3(const Binding& b, fmi3GetTYPE<T>* f, const char* function, std::span<Dst> values) {
    std::vector<T> raw(values.size());
    if (values.empty()) return;
    call(function, f, vrs(b), nvr(b), raw.data(), raw.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      if constexpr (std::is_integral_v<T> && std::is_integral_v<Dst>) {
        if (!in_range<Dst>(raw[i])) {
          usage("get(" + b.name() + "): the value " + std::to_string(raw[i]) + " at element " + std::to_string(i) +
                " does not fit the requested type (use get_uint64 / get_int64)");
        }
      }
      values[i] = static_cast<Dst>(raw[i]);
    }
  }

  template <typename Src>
  void set_integers(const Binding& b, std::span<const Src> values, const char* what) {
    check_binding(b, values.size(), what);
    if (!is_integer(b.type())) wrong_type(b, what);
    check_settable(b);
    if (fmi2()) {
      std::vector<fmi2Integer> v(values.size());
      for (std::size_t i = 0; i < values.size(); ++i) {
        if (!in_range<fmi2Integer>(values[i])) {
          usage(std::string(what) + "(" + b.name() + "): value " + std::to_string(values[i]) +
                " is out of range for an FMI 2.0 Integer");
        }
        v[i] = static_cast<fmi2Integer>(values[i]);
      }
      if (!v.empty()) call("fmi2SetInteger", fmu->f2.setInteger, vrs(b), nvr(b), v.data());
      return;
    }
    const auto& f = fmu->f3;
    switch (b.type()) {
      case VarType::Int8: set3<fmi3Int8>(b, f.setInt8, "fmi3SetInt8", values); break;
      case VarType::UInt8: set3<fmi3UInt8>(b, f.setUInt8, "fmi3SetUInt8", values); break;
      case VarType::Int16: set3<fmi3Int16>(b, f.setInt16, "fmi3SetInt16", values); break;
      case VarType::UInt16: set3<fmi3UInt16>(b, f.setUInt16, "fmi3SetUInt16", values); break;
      case VarType::Int32: set3<fmi3Int32>(b, f.setInt32, "fmi3SetInt32", values); break;
      case VarType::UInt32: set3<fmi3UInt32>(b, f.setUInt32, "fmi3SetUInt32", values); break;
      case VarType::UInt64: set3<fmi3UInt64>(b, f.setUInt64, "fmi3SetUInt64", values); break;
      default: set3<fmi3Int64>(b, f.setInt64, "fmi3SetInt64", values); break;  // Int64, Enumeration
    }
  }

  template <typename Dst>
  void get_integers(const Binding& b, std::span<Dst> values, const char* what) {
    check_binding(b, values.size(), what);
    if (!is_integer(b.type())) wrong_type(b, what);
    check_gettable();
    if (fmi2()) {
      std::vector<fmi2Integer> v(values.size());
      if (!v.empty()) call("fmi2GetInteger", fmu->f2.getInteger, vrs(b), nvr(b), v.data());
      for (std::size_t i = 0; i < values.size(); ++i) {
        if (!in_range<Dst>(v[i])) {
          usage(std::string(what) + "(" + b.name() + "): the value " + std::to_string(v[i]) +
                " does not fit the requested type");
        }
        values[i] = static_cast<Dst>(v[i]);
      }
      return;
    }
    const auto& f = fmu->f3;
    switch (b.type()) {
      case VarType::Int8: get3<fmi3Int8>(b, f.getInt8, "fmi3GetInt8", values); break;
      case VarType::UInt8: get3<fmi3UInt8>(b, f.getUInt8, "fmi3GetUInt8", values); break;
      case VarType::Int16: get3<fmi3Int16>(b, f.getInt16, "fmi3GetInt16", values); break;
      case VarType::UInt16: get3<fmi3UInt16>(b, f.getUInt16, "fmi3GetUInt16", values); break;
      case VarType::Int32: get3<fmi3Int32>(b, f.getInt32, "fmi3GetInt32", values); break;
      case VarType::UInt32: get3<fmi3UInt32>(b, f.getUInt32, "fmi3GetUInt32", values); break;
      case VarType::UInt64: get3<fmi3UInt64>(b, f.getUInt64, "fmi3GetUInt64", values); break;
      default: get3<fmi3Int64>(b, f.getInt64, "fmi3GetInt64", values); break;
    }
  }

  // The value of a UInt64 variable (a structural parameter or constant sizing an array), read from the instance.
  std::uint64_t read_size(ValueReference vr) {
    if (state == InstanceState::Configuration) {
      usage("array sizes cannot be read in Configuration Mode: bind arrays after exit_configuration_mode()");
    }
    fmi3UInt64 value = 0;
    call("fmi3GetUInt64", fmu->f3.getUInt64, &vr, std::size_t{1}, &value, std::size_t{1});
    return value;
  }
};

// One FMU instance: its C handle (freed by the destructor, terminated first if initialized), what it was
// instantiated with, its numbers of continuous states and event indicators, and the event iteration.
struct InstanceCore : InstanceValues {
  InstanceOptions options;
  std::unique_ptr<fmi2CallbackFunctions> callbacks2;  // kept alive and unmoved: FMI 2.0 FMUs may keep the pointer
  std::string name;
  std::string resource;    // FMI 2.0: file:// URI; FMI 3.0: path with a trailing slash
  std::string once_key;    // non-empty when registered for canBeInstantiatedOnlyOncePerProcess
  std::size_t n_states = 0;
  std::size_t n_indicators = 0;

  // --- counts ----------------------------------------------------------------------------------------------------
  void refresh_counts() {
    if (fmi2() || !me()) return;
    std::size_t n = 0;
    call("fmi3GetNumberOfContinuousStates", fmu->f3.getNumberOfContinuousStates, &n);
    n_states = n;
    call("fmi3GetNumberOfEventIndicators", fmu->f3.getNumberOfEventIndicators, &n);
    n_indicators = n;
  }

  // --- events --------------------------------------------------------------------------------------------------
  EventUpdate update_discrete_states() {
    EventUpdate result;
    constexpr int kMaxIterations = 1000;
    for (;;) {
      if (result.iterations == kMaxIterations) {
        throw FmuError(file(), fmi2() ? "fmi2NewDiscreteStates" : "fmi3UpdateDiscreteStates", Status::Error, time,
                       file() + ": the event iteration" + at_time() + " did not converge: new discrete states were "
                       "still needed after " + std::to_string(kMaxIterations) + " updates");
      }
      ++result.iterations;
      bool again = false;
      if (fmi2()) {
        fmi2EventInfo info{};
        call("fmi2NewDiscreteStates", fmu->f2.newDiscreteStates, &info);
        again = info.newDiscreteStatesNeeded != fmi2False;
        result.terminate = result.terminate || info.terminateSimulation != fmi2False;
        result.nominals_changed = result.nominals_changed || info.nominalsOfContinuousStatesChanged != fmi2False;
        result.continuous_states_changed =
            result.continuous_states_changed || info.valuesOfContinuousStatesChanged != fmi2False;
        result.next_event_time =
            info.nextEventTimeDefined != fmi2False ? std::optional<double>(info.nextEventTime) : std::nullopt;
      } else {
        fmi3Boolean need = false, terminate = false, nominals = false, values = false, defined = false;
        fmi3Float64 next = 0.0;
        call("fmi3UpdateDiscreteStates", fmu->f3.updateDiscreteStates, &need, &terminate, &nominals, &values,
             &defined, &next);
        again = need;
        result.terminate = result.terminate || terminate;
        result.nominals_changed = result.nominals_changed || nominals;
        result.continuous_states_changed = result.continuous_states_changed || values;
        result.next_event_time = defined ? std::optional<double>(next) : std::nullopt;
      }
      if (!again || result.terminate) break;
    }
    return result;
  }

  void free_instance() noexcept {
    if (component != nullptr && !fmu->fatal) {
      LogContext* const previous = std::exchange(t_current, log.get());
      if (fmi2()) fmu->f2.freeInstance(component);
      else fmu->f3.freeInstance(component);
      t_current = previous;
    }
    component = nullptr;
    if (!once_key.empty()) {
      const std::lock_guard<std::mutex> lock(g_once_mutex);
      g_once_instantiated.erase(once_key);
      once_key.clear();
    }
  }

  ~InstanceCore() {
    try {
      const bool initialized = state == InstanceState::Event || state == InstanceState::ContinuousTime ||
                               state == InstanceState::Step;
      if (component != nullptr && initialized && !fmu->fatal) {
        try {
          if (fmi2()) call("fmi2Terminate", fmu->f2.terminate);
          else call("fmi3Terminate", fmu->f3.terminate);
        } catch (const std::exception& e) {
          if (log->sink) log->sink(Status::Error, "dobcsim", std::string("while freeing the instance: ") + e.what());
          else std::cerr << "dobcsim::fmi: while freeing the instance: " << e.what() << '\n';
        }
      }
    } catch (...) {
      // the sink threw while reporting: nothing more can be done in a destructor
    }
    free_instance();
  }
};

}  // namespace detail

using detail::InstanceCore;

// ---------------------------------------------------------------------------------------------------------------
// Instantiation

Instance Fmu::instantiate(InstanceOptions options) const {
  detail::LoadedFmu& f = *loaded_;
  const ModelDescription& md = f.md;
  auto core = std::make_unique<InstanceCore>();
  InstanceCore& c = *core;
  c.fmu = loaded_;
  c.options = options;
  c.log = std::make_unique<detail::LogContext>();
  c.log->sink = std::move(options.log);
  c.log->fmu = f.file_name;
  c.name = options.name.empty() ? f.model_identifier : options.name;
  c.n_states = md.number_of_continuous_states;
  c.n_indicators = md.number_of_event_indicators;
  if (f.fatal) c.usage("not instantiated: an earlier call of this FMU returned Fatal");

  const fs::path resources = f.dir.path() / "resources";
  std::error_code ec;
  fs::create_directories(resources, ec);  // an FMU without resources still gets a valid (empty) folder
  const InterfaceInfo& info = f.kind == Kind::ModelExchange ? static_cast<const InterfaceInfo&>(*md.model_exchange)
                                                            : static_cast<const InterfaceInfo&>(*md.co_simulation);
  if (info.can_be_instantiated_only_once_per_process) {
    const std::string key = f.model_identifier + "\n" + md.token;
    const std::lock_guard<std::mutex> lock(detail::g_once_mutex);
    if (!detail::g_once_instantiated.insert(key).second) {
      c.usage("not instantiated: the FMU has canBeInstantiatedOnlyOncePerProcess=\"true\" and an instance of it "
              "exists in this process");
    }
    c.once_key = key;
  }
  if (options.event_mode_used && (f.kind != Kind::CoSimulation || md.version == FmiVersion::Fmi2 ||
                                  !md.co_simulation->has_event_mode)) {
    c.usage("event_mode_used needs an FMI 3.0 Co-Simulation FMU with hasEventMode=\"true\"");
  }
  if (options.early_return_allowed && (f.kind != Kind::CoSimulation || md.version == FmiVersion::Fmi2)) {
    c.usage("early_return_allowed is for FMI 3.0 Co-Simulation");
  }

  const char* function = nullptr;
  detail::LogContext* const previous = std::exchange(detail::t_current, c.log.get());
  if (md.version == FmiVersion::Fmi2) {
    c.resource = detail::file_uri(resources) + "/";
    c.callbacks2 = std::make_unique<fmi2CallbackFunctions>();
    c.callbacks2->logger = detail::fmi2_logger;
    c.callbacks2->allocateMemory = detail::fmi2_allocate;
    c.callbacks2->freeMemory = detail::fmi2_free;
    c.callbacks2->stepFinished = nullptr;
    c.callbacks2->componentEnvironment = c.log.get();
    function = "fmi2Instantiate";
    c.component = f.f2.instantiate(c.name.c_str(), f.kind == Kind::ModelExchange ? fmi2ModelExchange : fmi2CoSimulation,
                                   md.token.c_str(), c.resource.c_str(), c.callbacks2.get(),
                                   options.visible ? fmi2True : fmi2False, options.logging_on ? fmi2True : fmi2False);
  } else if (f.kind == Kind::ModelExchange) {
    c.resource = resources.string() + "/";
    function = "fmi3InstantiateModelExchange";
    c.component = f.f3.instantiateModelExchange(c.name.c_str(), md.token.c_str(), c.resource.c_str(), options.visible,
                                                options.logging_on, c.log.get(), detail::fmi3_log_message);
  } else {
    c.resource = resources.string() + "/";
    function = "fmi3InstantiateCoSimulation";
    c.component = f.f3.instantiateCoSimulation(c.name.c_str(), md.token.c_str(), c.resource.c_str(), options.visible,
                                               options.logging_on, options.event_mode_used,
                                               options.early_return_allowed, nullptr, 0, c.log.get(),
                                               detail::fmi3_log_message, nullptr);
  }
  detail::t_current = previous;
  std::exception_ptr pending = std::exchange(c.log->pending, nullptr);
  if (c.component == nullptr) {
    const std::string& why = c.log->last_error.empty() ? c.log->during_call : c.log->last_error;
    throw FmuError(f.file_name, function, Status::Error, std::nullopt,
                   f.file_name + ": " + function + " returned NULL: the FMU refused to instantiate (" +
                       (md.version == FmiVersion::Fmi2 ? "GUID " : "instantiation token ") + detail::quote(md.token) +
                       ", instance " + detail::quote(c.name) + "); " +
                       (why.empty() ? std::string(options.logging_on ? "it logged nothing"
                                                                     : "it logged nothing (logging_on is false)")
                                    : "its last logged error: " + detail::quote(why, 1000)));
  }
  if (pending) std::rethrow_exception(pending);
  return Instance(std::move(core));
}

// ---------------------------------------------------------------------------------------------------------------
// Instance

Instance::Instance(std::unique_ptr<InstanceCore> core) : core_(std::move(core)) {}
Instance::~Instance() = default;
Instance::Instance(Instance&&) noexcept = default;
Instance& Instance::operator=(Instance&&) noexcept = default;

const ModelDescription& Instance::description() const { return core_->fmu->md; }
Kind Instance::kind() const { return core_->fmu->kind; }
const std::string& Instance::fmu_name() const { return core_->fmu->file_name; }
InstanceState Instance::state() const { return core_->state; }
std::optional<double> Instance::time() const { return core_->time; }

namespace {

// "A[2,3]" -> {"A", {2,3}} for the bracket group at [open, close]; false if the indices are not positive integers.
bool parse_indices(std::string_view text, std::vector<std::uint64_t>& out) {
  out.clear();
  std::size_t i = 0;
  while (i <= text.size()) {
    std::size_t j = text.find(',', i);
    if (j == std::string_view::npos) j = text.size();
    std::string_view part = text.substr(i, j - i);
    while (!part.empty() && part.front() == ' ') part.remove_prefix(1);
    while (!part.empty() && part.back() == ' ') part.remove_suffix(1);
    std::uint64_t value = 0;
    const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (part.empty() || ec != std::errc() || ptr != part.data() + part.size() || value == 0) return false;
    out.push_back(value);
    i = j + 1;
  }
  return !out.empty();
}

// The name with one bracket group removed, for every bracket group of `name` holding indices.
struct Element {
  std::string base;
  std::vector<std::uint64_t> indices;
};
std::vector<Element> array_elements_of(std::string_view name) {
  std::vector<Element> out;
  for (std::size_t open = name.find('['); open != std::string_view::npos; open = name.find('[', open + 1)) {
    const std::size_t close = name.find(']', open);
    if (close == std::string_view::npos) break;
    Element e;
    if (!parse_indices(name.substr(open + 1, close - open - 1), e.indices)) continue;
    e.base = std::string(name.substr(0, open)) + std::string(name.substr(close + 1));
    out.push_back(std::move(e));
  }
  return out;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

}  // namespace

namespace {
// bind() of a name the FMU has not: close names suggested, or what there is listed.
std::string unknown_variable(const ModelDescription& md, std::string_view name) {
  std::set<std::string> candidates;
  for (const auto& v : md.variables) {
    candidates.insert(v.name);
    for (const auto& a : v.aliases) candidates.insert(a.name);
    for (const auto& e : array_elements_of(v.name)) candidates.insert(e.base);
  }
  std::vector<std::pair<std::size_t, std::string>> scored;
  const std::string wanted = lower(name);
  for (const auto& candidate : candidates) {
    const std::size_t d = detail::edit_distance(wanted, lower(candidate));
    if (d <= std::max<std::size_t>(2, name.size() / 3)) scored.emplace_back(d, candidate);
  }
  std::sort(scored.begin(), scored.end());
  std::string message = "no variable " + detail::quote(name);
  if (!scored.empty()) {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < scored.size() && i < 5; ++i) names.push_back(detail::quote(scored[i].second));
    message += " (did you mean " + detail::join(names, " or ") + "?)";
  } else {
    std::vector<std::string> inputs, outputs, parameters;
    for (const auto& candidate : candidates) {
      const Variable* v = md.find(candidate);
      std::vector<std::string>* list = nullptr;
      if (v == nullptr) {
        continue;
      } else if (v->causality == Causality::Input) {
        list = &inputs;
      } else if (v->causality == Causality::Output) {
        list = &outputs;
      } else if (v->causality == Causality::Parameter || v->causality == Causality::StructuralParameter) {
        list = &parameters;
      }
      if (list != nullptr && list->size() < 12) list->push_back(candidate);
    }
    for (const auto& e : candidates) {
      if (md.find(e) == nullptr && outputs.size() < 12) {  // assembled arrays
        bool output = false;
        for (const auto& v : md.variables) {
          for (const auto& el : array_elements_of(v.name)) output = output || (el.base == e && v.causality == Causality::Output);
        }
        if (output) outputs.push_back(e + "[..]");
      }
    }
    message += "; the FMU has " + std::to_string(md.variables.size()) + " variables, among them inputs: " +
               (inputs.empty() ? "none" : detail::join(inputs, ", ")) +
               "; outputs: " + (outputs.empty() ? "none" : detail::join(outputs, ", ")) +
               "; parameters: " + (parameters.empty() ? "none" : detail::join(parameters, ", "));
  }
  return message;
}
}  // namespace

Binding Instance::bind(std::string_view name) const {
  InstanceCore& c = *core_;
  const ModelDescription& md = c.fmu->md;
  Binding b;
  b.name_ = std::string(name);
  b.owner_ = c.identity();
  b.generation_ = c.generation;
  if (const Variable* v = md.find(name)) {
    b.type_ = v->type;
    b.causality_ = v->causality;
    b.variability_ = v->variability;
    b.unit_ = v->unit;
    b.vrs_ = {v->value_reference};
    b.variables_ = {v};
    if (!v->dimensions.empty()) {
      b.array_variable_ = true;
      std::size_t size = 1;
      for (const auto& d : v->dimensions) {
        const std::uint64_t n = d.start ? *d.start : c.read_size(*d.value_reference);
        b.shape_.push_back(n);
        size *= static_cast<std::size_t>(n);
      }
      b.size_ = size;
    }
    return b;
  }
  // An array assembled from scalars "name[i]" / "name[i,j]".
  std::vector<std::pair<std::vector<std::uint64_t>, const Variable*>> elements;
  for (const auto& v : md.variables) {
    for (auto& e : array_elements_of(v.name)) {
      if (e.base == name) elements.emplace_back(std::move(e.indices), &v);
    }
  }
  if (!elements.empty()) {
    const std::size_t rank = elements.front().first.size();
    std::vector<std::uint64_t> shape(rank, 0);
    for (const auto& [indices, v] : elements) {
      if (indices.size() != rank) {
        c.usage("bind(" + b.name_ + "): the elements have different numbers of indices (" +
                detail::quote(elements.front().second->name) + ", " + detail::quote(v->name) + ")");
      }
      if (v->type != elements.front().second->type) {
        c.usage("bind(" + b.name_ + "): the elements have different types (" +
                detail::quote(elements.front().second->name) + " is " + to_string(elements.front().second->type) +
                ", " + detail::quote(v->name) + " " + to_string(v->type) + ")");
      }
      for (std::size_t k = 0; k < rank; ++k) shape[k] = std::max(shape[k], indices[k]);
    }
    std::sort(elements.begin(), elements.end(), [](const auto& a, const auto& b2) { return a.first < b2.first; });
    std::uint64_t expected = 1;
    for (auto n : shape) expected *= n;
    // Row-major enumeration of every index tuple, to report gaps and duplicates precisely.
    std::vector<std::uint64_t> index(rank, 1);
    std::size_t at = 0;
    for (std::uint64_t k = 0; k < expected; ++k) {
      if (at >= elements.size() || elements[at].first != index) {
        std::string missing = b.name_ + "[";
        for (std::size_t i = 0; i < rank; ++i) missing += (i ? "," : "") + std::to_string(index[i]);
        missing += "]";
        c.usage("bind(" + b.name_ + "): element " + detail::quote(missing) + " is missing (" +
                std::to_string(elements.size()) + " elements found for a shape inferred as " +
                [&] {
                  std::string s = "[";
                  for (std::size_t i = 0; i < rank; ++i) s += (i ? "," : "") + std::to_string(shape[i]);
                  return s + "]";
                }() + ")");
      }
      ++at;
      if (at < elements.size() && elements[at].first == elements[at - 1].first) {
        c.usage("bind(" + b.name_ + "): two variables are the same element (" +
                detail::quote(elements[at - 1].second->name) + ", " + detail::quote(elements[at].second->name) + ")");
      }
      for (std::size_t i = rank; i-- > 0;) {
        if (++index[i] <= shape[i]) break;
        index[i] = 1;
      }
    }
    const Variable* first = elements.front().second;
    b.type_ = first->type;
    b.causality_ = first->causality;
    b.variability_ = first->variability;
    b.unit_ = first->unit;
    b.shape_ = shape;
    b.size_ = elements.size();
    for (const auto& [indices, v] : elements) {
      b.vrs_.push_back(v->value_reference);
      b.variables_.push_back(v);
    }
    return b;
  }
  c.usage(unknown_variable(md, name));
}

// --- values ----------------------------------------------------------------------------------------------------

void Instance::set_float64(const Binding& b, std::span<const double> values) {
  InstanceCore& c = *core_;
  c.check_binding(b, values.size(), "set_float64");
  if (!is_float(b.type())) c.wrong_type(b, "set_float64");
  c.check_settable(b);
  if (values.empty()) return;
  if (c.fmi2()) {
    c.call("fmi2SetReal", c.fmu->f2.setReal, c.vrs(b), c.nvr(b), values.data());
  } else if (b.type() == VarType::Float64) {
    c.call("fmi3SetFloat64", c.fmu->f3.setFloat64, c.vrs(b), c.nvr(b), values.data(), values.size());
  } else {
    c.set3<fmi3Float32>(b, c.fmu->f3.setFloat32, "fmi3SetFloat32", values);
  }
}

void Instance::get_float64(const Binding& b, std::span<double> values) {
  InstanceCore& c = *core_;
  c.check_binding(b, values.size(), "get_float64");
  if (!is_float(b.type())) c.wrong_type(b, "get_float64");
  c.check_gettable();
  if (values.empty()) return;
  if (c.fmi2()) {
    c.call("fmi2GetReal", c.fmu->f2.getReal, c.vrs(b), c.nvr(b), values.data());
  } else if (b.type() == VarType::Float64) {
    c.call("fmi3GetFloat64", c.fmu->f3.getFloat64, c.vrs(b), c.nvr(b), values.data(), values.size());
  } else {
    c.get3<fmi3Float32>(b, c.fmu->f3.getFloat32, "fmi3GetFloat32", values);
  }
}

std::vector<double> Instance::get_float64(const Binding& b) {
  std::vector<double> out(b.size());
  get_float64(b, out);
  return out;
}

void Instance::set_int64(const Binding& b, std::span<const std::int64_t> values) {
  core_->set_integers(b, values, "set_int64");
}
void Instance::get_int64(const Binding& b, std::span<std::int64_t> values) {
  core_->get_integers(b, values, "get_int64");
}
void Instance::set_uint64(const Binding& b, std::span<const std::uint64_t> values) {
  core_->set_integers(b, values, "set_uint64");
}
void Instance::get_uint64(const Binding& b, std::span<std::uint64_t> values) {
  core_->get_integers(b, values, "get_uint64");
}

void Instance::set_boolean(const Binding& b, std::span<const bool> values) {
  InstanceCore& c = *core_;
  c.check_binding(b, values.size(), "set_boolean");
  if (b.type() != VarType::Boolean) c.wrong_type(b, "set_boolean");
  c.check_settable(b);
  if (values.empty()) return;
  if (c.fmi2()) {
    std::vector<fmi2Boolean> v(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) v[i] = values[i] ? fmi2True : fmi2False;
    c.call("fmi2SetBoolean", c.fmu->f2.setBoolean, c.vrs(b), c.nvr(b), v.data());
  } else {
    c.call("fmi3SetBoolean", c.fmu->f3.setBoolean, c.vrs(b), c.nvr(b), values.data(), values.size());
  }
}

void Instance::get_boolean(const Binding& b, std::span<bool> values) {
  InstanceCore& c = *core_;
  c.check_binding(b, values.size(), "get_boolean");
  if (b.type() != VarType::Boolean) c.wrong_type(b, "get_boolean");
  c.check_gettable();
  if (values.empty()) return;
  if (c.fmi2()) {
    std::vector<fmi2Boolean> v(values.size());
    c.call("fmi2GetBoolean", c.fmu->f2.getBoolean, c.vrs(b), c.nvr(b), v.data());
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = v[i] != fmi2False;
  } else {
    c.call("fmi3GetBoolean", c.fmu->f3.getBoolean, c.vrs(b), c.nvr(b), values.data(), values.size());
  }
}

void Instance::set_string(const Binding& b, std::span<const std::string> values) {
  InstanceCore& c = *core_;
  c.check_binding(b, values.size(), "set_string");
  if (b.type() != VarType::String) c.wrong_type(b, "set_string");
  c.check_settable(b);
  if (values.empty()) return;
  std::vector<const char*> v(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) v[i] = values[i].c_str();
  if (c.fmi2()) c.call("fmi2SetString", c.fmu->f2.setString, c.vrs(b), c.nvr(b), v.data());
  else c.call("fmi3SetString", c.fmu->f3.setString, c.vrs(b), c.nvr(b), v.data(), v.size());
}

std::vector<std::string> Instance::get_string(const Binding& b) {
  InstanceCore& c = *core_;
  c.check_binding(b, b.size(), "get_string");
  if (b.type() != VarType::String) c.wrong_type(b, "get_string");
  c.check_gettable();
  std::vector<const char*> v(b.size(), nullptr);
  if (!v.empty()) {
    if (c.fmi2()) c.call("fmi2GetString", c.fmu->f2.getString, c.vrs(b), c.nvr(b), v.data());
    else c.call("fmi3GetString", c.fmu->f3.getString, c.vrs(b), c.nvr(b), v.data(), v.size());
  }
  std::vector<std::string> out;
  out.reserve(v.size());
  for (const char* s : v) out.emplace_back(s != nullptr ? s : "");  // copied at once: the FMU may reuse its buffer
  return out;
}

// --- life cycle ----------------------------------------------------------------------------------------------

void Instance::set_debug_logging(bool on, std::span<const std::string> categories) {
  InstanceCore& c = *core_;
  std::vector<const char*> names;
  for (const auto& s : categories) names.push_back(s.c_str());
  if (c.fmi2()) {
    c.call("fmi2SetDebugLogging", c.fmu->f2.setDebugLogging, on ? fmi2True : fmi2False, names.size(), names.data());
  } else {
    c.call("fmi3SetDebugLogging", c.fmu->f3.setDebugLogging, on, names.size(), names.data());
  }
}

void Instance::enter_configuration_mode() {
  InstanceCore& c = *core_;
  if (c.fmi2()) c.usage("enter_configuration_mode: FMI 2.0 has no Configuration Mode (no structural parameters)");
  bool any = false, tunable = false;
  for (const auto& v : c.fmu->md.variables) {
    if (v.causality != Causality::StructuralParameter) continue;
    any = true;
    tunable = tunable || v.variability == Variability::Tunable;
  }
  if (!any) c.usage("enter_configuration_mode: the FMU has no structural parameters (the standard forbids the call)");
  const bool reconfiguration = c.state == InstanceState::Event || c.state == InstanceState::Step;
  if (reconfiguration && !tunable) {
    c.usage("enter_configuration_mode: Reconfiguration Mode needs tunable structural parameters; this FMU has none");
  }
  c.require_state({InstanceState::Instantiated, InstanceState::Event, InstanceState::Step}, "enter_configuration_mode");
  const InstanceState back = c.state;
  c.call("fmi3EnterConfigurationMode", c.fmu->f3.enterConfigurationMode);
  c.after_configuration = back;
  c.state = InstanceState::Configuration;
}

void Instance::exit_configuration_mode() {
  InstanceCore& c = *core_;
  c.require_state({InstanceState::Configuration}, "exit_configuration_mode");
  c.call("fmi3ExitConfigurationMode", c.fmu->f3.exitConfigurationMode);
  c.state = c.after_configuration;
  ++c.generation;  // array sizes may have changed: bindings of array variables are stale
  c.refresh_counts();
}

void Instance::enter_initialization(double start_time, std::optional<double> tolerance,
                                    std::optional<double> stop_time) {
  InstanceCore& c = *core_;
  c.require_state({InstanceState::Instantiated}, "enter_initialization");
  c.time = start_time;
  if (c.fmi2()) {
    c.call("fmi2SetupExperiment", c.fmu->f2.setupExperiment, tolerance ? fmi2True : fmi2False, tolerance.value_or(0.0),
           start_time, stop_time ? fmi2True : fmi2False, stop_time.value_or(0.0));
    c.call("fmi2EnterInitializationMode", c.fmu->f2.enterInitializationMode);
  } else {
    c.call("fmi3EnterInitializationMode", c.fmu->f3.enterInitializationMode, tolerance.has_value(),
           tolerance.value_or(0.0), start_time, stop_time.has_value(), stop_time.value_or(0.0));
  }
  c.state = InstanceState::Initialization;
}

void Instance::exit_initialization() {
  InstanceCore& c = *core_;
  c.require_state({InstanceState::Initialization}, "exit_initialization");
  if (c.fmi2()) c.call("fmi2ExitInitializationMode", c.fmu->f2.exitInitializationMode);
  else c.call("fmi3ExitInitializationMode", c.fmu->f3.exitInitializationMode);
  c.state = c.me() || c.options.event_mode_used ? InstanceState::Event : InstanceState::Step;
  c.refresh_counts();
}

void Instance::terminate() {
  InstanceCore& c = *core_;
  c.require_state({InstanceState::Event, InstanceState::ContinuousTime, InstanceState::Step}, "terminate");
  if (c.fmi2()) c.call("fmi2Terminate", c.fmu->f2.terminate);
  else c.call("fmi3Terminate", c.fmu->f3.terminate);
  c.state = InstanceState::Terminated;
}

// --- Model Exchange ------------------------------------------------------------------------------------------

std::size_t Instance::number_of_continuous_states() const { return core_->n_states; }
std::size_t Instance::number_of_event_indicators() const { return core_->n_indicators; }

namespace {
void check_count(const InstanceCore& c, std::size_t given, std::size_t expected, const char* what, const char* of) {
  if (given != expected) {
    c.usage(std::string(what) + ": " + std::to_string(given) + " values given, the FMU has " +
            std::to_string(expected) + " " + of);
  }
}
}  // namespace

void Instance::set_time(double t) {
  InstanceCore& c = *core_;
  c.require_kind(Kind::ModelExchange, "set_time");
  c.require_state({InstanceState::ContinuousTime, InstanceState::Event}, "set_time");
  c.time = t;  // before the call, so that an error names the time it was given
  if (c.fmi2()) c.call("fmi2SetTime", c.fmu->f2.setTime, t);
  else c.call("fmi3SetTime", c.fmu->f3.setTime, t);
}

void Instance::set_continuous_states(std::span<const double> x) {
  InstanceCore& c = *core_;
  c.require_kind(Kind::ModelExchange, "set_continuous_states");
  c.require_state({InstanceState::ContinuousTime}, "set_continuous_states");
  check_count(c, x.size(), c.n_states, "set_continuous_states", "continuous states");
  if (x.empty()) return;
  if (c.fmi2()) c.call("fmi2SetContinuousStates", c.fmu->f2.setContinuousStates, x.data(), x.size());
  else c.call("fmi3SetContinuousStates", c.fmu->f3.setContinuousStates, x.data(), x.size());
}

void Instance::get_continuous_states(std::span<double> x) {
  InstanceCore& c = *core_;
  c.require_kind(Kind::ModelExchange, "get_continuous_states");
  c.require_state({InstanceState::Initialization, InstanceState::Event, InstanceState::ContinuousTime,
                   InstanceState::Terminated},
                  "get_continuous_states");
  check_count(c, x.size(), c.n_states, "get_continuous_states", "continuous states");
  if (x.empty()) return;
  if (c.fmi2()) c.call("fmi2GetContinuousStates", c.fmu->f2.getContinuousStates, x.data(), x.size());
  else c.call("fmi3GetContinuousStates", c.fmu->f3.getContinuousStates, x.data(), x.size());
}

void Instance::get_derivatives(std::span<double> dx) {
  InstanceCore& c = *core_;
  c.require_kind(Kind::ModelExchange, "get_derivatives");
  c.require_state({InstanceState::Initialization, InstanceState::Event, InstanceState::ContinuousTime,
                   InstanceState::Terminated},
                  "get_derivatives");
  check_count(c, dx.size(), c.n_states, "get_derivatives", "continuous states");
  if (dx.empty()) return;
  if (c.fmi2()) c.call("fmi2GetDerivatives", c.fmu->f2.getDerivatives, dx.data(), dx.size());
  else c.call("fmi3GetContinuousStateDerivatives", c.fmu->f3.getContinuousStateDerivatives, dx.data(), dx.size());
}

void Instance::get_event_indicators(std::span<double> z) {
  InstanceCore& c = *core_;
  c.require_kind(Kind::ModelExchange, "get_event_indicators");
  c.require_state({InstanceState::Initialization, InstanceState::Event, InstanceState::ContinuousTime,
                   InstanceState::Terminated},
                  "get_event_indicators");
  check_count(c, z.size(), c.n_indicators, "get_event_indicators", "event indicators");
  if (z.empty()) return;
  if (c.fmi2()) c.call("fmi2GetEventIndicators", c.fmu->f2.getEventIndicators, z.data(), z.size());
  else c.call("fmi3GetEventIndicators", c.fmu->f3.getEventIndicators, z.data(), z.size());
}

void Instance::get_nominals(std::span<double> nominals) {
  InstanceCore& c = *core_;
  c.require_kind(Kind::ModelExchange, "get_nominals");
  c.require_state({InstanceState::Initialization, InstanceState::Event, InstanceState::ContinuousTime,
                   InstanceState::Terminated},
                  "get_nominals");
  check_count(c, nominals.size(), c.n_states, "get_nominals", "continuous states");
  if (nominals.empty()) return;
  if (c.fmi2()) {
    c.call("fmi2GetNominalsOfContinuousStates", c.fmu->f2.getNominalsOfContinuousStates, nominals.data(),
           nominals.size());
  } else {
    c.call("fmi3GetNominalsOfContinuousStates", c.fmu->f3.getNominalsOfContinuousStates, nominals.data(),
           nominals.size());
  }
}

CompletedStep Instance::completed_integrator_step(bool no_set_fmu_state_prior_to_current_point) {
  InstanceCore& c = *core_;
  c.require_kind(Kind::ModelExchange, "completed_integrator_step");
  c.require_state({InstanceState::ContinuousTime}, "completed_integrator_step");
  CompletedStep result;
  if (c.fmi2()) {
    fmi2Boolean enter = fmi2False, terminate = fmi2False;
    c.call("fmi2CompletedIntegratorStep", c.fmu->f2.completedIntegratorStep,
           no_set_fmu_state_prior_to_current_point ? fmi2True : fmi2False, &enter, &terminate);
    result.enter_event_mode = enter != fmi2False;
    result.terminate = terminate != fmi2False;
  } else {
    fmi3Boolean enter = false, terminate = false;
    c.call("fmi3CompletedIntegratorStep", c.fmu->f3.completedIntegratorStep, no_set_fmu_state_prior_to_current_point,
           &enter, &terminate);
    result.enter_event_mode = enter;
    result.terminate = terminate;
  }
  return result;
}

EventUpdate Instance::handle_event() {
  InstanceCore& c = *core_;
  if (c.fmi2() && !c.me()) c.usage("handle_event: FMI 2.0 Co-Simulation has no Event Mode");
  if (!c.me() && !c.options.event_mode_used) {
    c.usage("handle_event: Co-Simulation events need InstanceOptions::event_mode_used (FMI 3.0, hasEventMode)");
  }
  c.require_state({InstanceState::Event, InstanceState::ContinuousTime, InstanceState::Step}, "handle_event");
  if (c.state != InstanceState::Event) {
    if (c.fmi2()) c.call("fmi2EnterEventMode", c.fmu->f2.enterEventMode);
    else c.call("fmi3EnterEventMode", c.fmu->f3.enterEventMode);
    c.state = InstanceState::Event;
  }
  return c.update_discrete_states();
}

void Instance::enter_continuous_time_mode() {
  InstanceCore& c = *core_;
  c.require_kind(Kind::ModelExchange, "enter_continuous_time_mode");
  c.require_state({InstanceState::Event}, "enter_continuous_time_mode");
  if (c.fmi2()) c.call("fmi2EnterContinuousTimeMode", c.fmu->f2.enterContinuousTimeMode);
  else c.call("fmi3EnterContinuousTimeMode", c.fmu->f3.enterContinuousTimeMode);
  c.state = InstanceState::ContinuousTime;
}

// --- Co-Simulation -------------------------------------------------------------------------------------------

DoStepResult Instance::do_step(double t, double h, bool no_set_fmu_state_prior_to_current_point) {
  InstanceCore& c = *core_;
  c.require_kind(Kind::CoSimulation, "do_step");
  c.require_state({InstanceState::Step}, "do_step");
  if (!(h > 0.0) || !std::isfinite(h) || !std::isfinite(t)) {
    c.usage("do_step: the communication step size must be positive (h = " + detail::format_double(h) + ")");
  }
  c.time = t;
  c.step_end = t + h;
  struct ClearStepEnd {
    InstanceCore& core;
    ~ClearStepEnd() { core.step_end.reset(); }
  } clear_step_end{c};
  DoStepResult result;
  result.last_successful_time = t + h;
  if (c.fmi2()) {
    const char* function = "fmi2DoStep";
    c.before(function);
    detail::LogContext* const previous = std::exchange(detail::t_current, c.log.get());
    const int raw = c.fmu->f2.doStep(c.component, t, h, no_set_fmu_state_prior_to_current_point ? fmi2True : fmi2False);
    detail::t_current = previous;
    if (raw == fmi2Discard && c.fmu->f2.getBooleanStatus != nullptr) {
      // fmi2Discard with fmi2Terminated: the FMU asks to end the simulation (FMI 2.0 section 4.2.3).
      fmi2Boolean terminated = fmi2False;
      if (c.fmu->f2.getBooleanStatus(c.component, fmi2Terminated, &terminated) == fmi2OK && terminated != fmi2False) {
        fmi2Real last = t;
        if (c.fmu->f2.getRealStatus != nullptr &&
            c.fmu->f2.getRealStatus(c.component, fmi2LastSuccessfulTime, &last) == fmi2OK) {
          result.last_successful_time = last;
        } else {
          result.last_successful_time = t;
        }
        result.terminate = true;
        c.time = result.last_successful_time;
        if (std::exception_ptr pending = std::exchange(c.log->pending, nullptr)) std::rethrow_exception(pending);
        if (c.log->sink) {
          c.log->sink(Status::Warning, "dobcsim",
                      "fmi2DoStep at t = " + detail::format_double(t) + " s: the FMU asks to terminate (fmi2Discard, "
                      "fmi2Terminated) at t = " + detail::format_double(result.last_successful_time) + " s");
        }
        return result;
      }
    }
    c.after(function, raw);
  } else {
    fmi3Boolean event = false, terminate = false, early = false;
    fmi3Float64 last = t + h;
    c.call("fmi3DoStep", c.fmu->f3.doStep, t, h, no_set_fmu_state_prior_to_current_point, &event, &terminate, &early,
           &last);
    result.event_handling_needed = event;
    result.terminate = terminate;
    result.early_return = early;
    if (early || terminate) result.last_successful_time = last;
  }
  c.time = result.last_successful_time;
  return result;
}

void Instance::enter_step_mode() {
  InstanceCore& c = *core_;
  c.require_kind(Kind::CoSimulation, "enter_step_mode");
  if (c.fmi2()) c.usage("enter_step_mode: FMI 2.0 Co-Simulation has no Event Mode");
  c.require_state({InstanceState::Event}, "enter_step_mode");
  c.call("fmi3EnterStepMode", c.fmu->f3.enterStepMode);
  c.state = InstanceState::Step;
}

}  // namespace dobcsim::fmi
