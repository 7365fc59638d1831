// dobcsim::fmi FMU loader: open an FMU (FMI 2.0 or 3.x, Model Exchange or Co-Simulation), instantiate it and drive
// it through the standard's state machine. No FMI library is used; the FMI C declarations are private to the
// library, written from the standard's text.
//
//   auto fmu = dobcsim::fmi::Fmu::open("StateSpace.fmu", dobcsim::fmi::Kind::CoSimulation);
//   dobcsim::fmi::InstanceOptions options;
//   options.log = [](Status s, std::string_view category, std::string_view message) { ... };
//   auto inst = fmu.instantiate(options);
//   auto u = inst.bind("u"), y = inst.bind("y");
//   inst.enter_initialization(0.0);
//   inst.exit_initialization();
//   inst.set_float64(u, std::array{1.0});
//   inst.do_step(0.0, 0.01);
//   inst.get_float64(y, out);
//
// Fmu::open unpacks the archive (archive.hpp: Limits, refusal of path traversal and symlinks) into a fresh folder
// made by mkdtemp under $TMPDIR or /tmp, parses modelDescription.xml (model_description.hpp), picks the binary of
// this platform — FMI 2.0 binaries/linux64/<modelIdentifier>.so, FMI 3.0 binaries/x86_64-linux/<id>.so (the other
// name is accepted as a fallback, with a note) — dlopens it (RTLD_NOW | RTLD_LOCAL) and resolves every function the
// chosen interface needs: a missing one is a PackageError naming it and the .so.
//
// Lifetime: the unpacked folder and the loaded library are shared by the Fmu and every Instance made from it; they
// are removed (dlclose, then the folder) when the last of them is destroyed, so an Instance may outlive its Fmu.
// Each Fmu::open makes its own copy of the .so, so two opens of one file do not share the FMU's global state.
//
// Errors: PackageError / ModelDescriptionError (bad package or description), FmuError (an FMI call returned
// Discard, Error or Fatal, or instantiation returned NULL), UsageError (errors.hpp). Every FMI status is checked:
// Warning goes to the log sink (as a message of category "dobcsim"), Discard/Error/Fatal throw FmuError naming the
// FMU, the function, the status and the model time. After Error the instance is only freed (never terminated);
// after Fatal nothing of that FMU is called again, not even fmiFreeInstance of other instances, and the library is
// not unloaded (the standard: "the model computations are irreparably corrupted for all FMU instances").
//
// Callbacks: no exception crosses a C callback. An exception thrown by the log sink is caught in the callback, the
// first one kept, and rethrown once the FMI call that logged has returned (after its status was looked at).
//
// Thread-safety: an Instance is not thread-safe (nor are FMI functions of one instance); use one from one thread
// at a time. The standard lets FMU instances run in parallel only in different processes, so instances of one
// Fmu on several threads rely on that FMU's own guarantees. The loader's only shared state is a mutex-guarded
// registry enforcing canBeInstantiatedOnlyOncePerProcess.
//
// Not handled in-process: an FMU that never returns or crashes the process (run it in its own process to survive
// that). Not supported: Scheduled Execution, FMI 1.0, clocks, FMU state get/set/serialize, directional derivatives,
// intermediate update (FMI 3.0 CS is instantiated without the callback), asynchronous FMI 2.0 doStep.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dobcsim/fmi/archive.hpp"
#include "dobcsim/fmi/errors.hpp"
#include "dobcsim/fmi/model_description.hpp"

namespace dobcsim::fmi {

enum class Kind { ModelExchange, CoSimulation };
[[nodiscard]] const char* to_string(Kind kind);  // "ModelExchange", "CoSimulation"

// Receives the FMU's log messages (status, category as the FMU gives it, message formatted; FMI 2.0's printf-style
// arguments applied, `#r12#` value-reference markers left as they are) and the loader's own warnings (category
// "dobcsim"). Called on the thread making the FMI call, from within that call. It may throw: the exception is
// rethrown from the Instance method once the FMI call has returned.
using LogSink = std::function<void(Status status, std::string_view category, std::string_view message)>;

struct InstanceOptions {
  std::string name;            // instanceName; empty: the modelIdentifier
  LogSink log;                 // empty: messages are dropped (the last error message is still quoted in FmuError)
  // loggingOn of fmi2Instantiate / fmi3Instantiate*: lets the FMU log at all (FMI 3.0: its default categories,
  // typically errors and warnings; FMI 2.0 FMUs may be more talkative). Debug categories need set_debug_logging.
  bool logging_on = true;
  bool visible = false;
  bool event_mode_used = false;       // FMI 3.0 Co-Simulation: events handled by the importer (needs hasEventMode)
  bool early_return_allowed = false;  // FMI 3.0 Co-Simulation
};

// The state of the instance in the standard's state machine (as the loader tracks it).
enum class InstanceState {
  Instantiated,
  Configuration,    // FMI 3.0 Configuration Mode (from Instantiated) or Reconfiguration Mode
  Initialization,
  Event,            // ME Event Mode (also right after exit_initialization), FMI 3.0 CS Event Mode
  ContinuousTime,   // ME
  Step,             // CS (FMI 2.0: "stepComplete")
  Terminated,       // after terminate(), or when the FMU asked to terminate and terminate() was called
  Failed            // a call returned Error or Fatal: the instance is only freed
};
[[nodiscard]] const char* to_string(InstanceState state);

struct CompletedStep {  // ME completed_integrator_step
  bool enter_event_mode = false;
  bool terminate = false;
};

struct EventUpdate {  // ME / FMI 3.0 CS handle_event: the update iteration's flags, OR-ed over its iterations
  bool continuous_states_changed = false;  // valuesOfContinuousStatesChanged: re-read the states
  bool nominals_changed = false;           // nominalsOfContinuousStatesChanged
  bool terminate = false;                  // terminateSimulation
  std::optional<double> next_event_time;   // of the last iteration (nextEventTimeDefined)
  int iterations = 0;                      // fmi2NewDiscreteStates / fmi3UpdateDiscreteStates calls
};

struct DoStepResult {  // CS do_step
  bool terminate = false;              // FMI 3.0 terminateSimulation; FMI 2.0 fmi2Discard with fmi2Terminated
  bool early_return = false;           // FMI 3.0
  double last_successful_time = 0.0;   // t + h unless the step ended early
  bool event_handling_needed = false;  // FMI 3.0 with event_mode_used: call handle_event()
};

namespace detail {
struct LoadedFmu;
struct InstanceValues;
struct InstanceCore;
}  // namespace detail

// A named variable as the instance sees it: a scalar, an FMI 3.0 array variable (one value reference; shape from
// its <Dimension>s, structural parameters read back from the instance when bound), or an array assembled from
// scalars named "name[i]" / "name[i,j]" (Modelica style, 1-based indices, one value reference per element,
// row-major; FMI 2.0's way of writing arrays, also accepted for FMI 3.0 scalars). Values are exchanged row-major.
// A Binding is plain data; it is checked against the instance it is used with (structural parameters changed
// since bind() make it stale: bind again).
class Binding {
 public:
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] const std::vector<std::uint64_t>& shape() const noexcept { return shape_; }  // empty: scalar
  [[nodiscard]] std::size_t size() const noexcept { return size_; }                         // element count
  [[nodiscard]] bool is_scalar() const noexcept { return shape_.empty(); }
  [[nodiscard]] VarType type() const noexcept { return type_; }
  [[nodiscard]] Causality causality() const noexcept { return causality_; }
  [[nodiscard]] Variability variability() const noexcept { return variability_; }
  [[nodiscard]] const std::string& unit() const noexcept { return unit_; }
  [[nodiscard]] const std::vector<ValueReference>& value_references() const noexcept { return vrs_; }
  // The variables behind it: one for a scalar or an FMI 3.0 array, one per element for an assembled array.
  [[nodiscard]] const std::vector<const Variable*>& variables() const noexcept { return variables_; }

 private:
  friend class Instance;
  friend struct detail::InstanceValues;  // checks a binding against the instance it is used with
  std::string name_;
  std::vector<std::uint64_t> shape_;
  std::size_t size_ = 1;
  VarType type_ = VarType::Float64;
  Causality causality_ = Causality::Local;
  Variability variability_ = Variability::Continuous;
  std::string unit_;
  std::vector<ValueReference> vrs_;
  std::vector<const Variable*> variables_;
  bool array_variable_ = false;   // an FMI 3.0 array variable (one vr, size_ values)
  const void* owner_ = nullptr;   // the instance's identity
  std::uint64_t generation_ = 0;  // the instance's configuration generation when bound
};

class Instance;

class Fmu {
 public:
  // Opens `path`. kind: the interface to use; default ModelExchange when offered, else CoSimulation.
  [[nodiscard]] static Fmu open(const std::filesystem::path& path, std::optional<Kind> kind = std::nullopt,
                                const Limits& limits = {});
  ~Fmu();
  Fmu(Fmu&&) noexcept;
  Fmu& operator=(Fmu&&) noexcept;
  Fmu(const Fmu&) = delete;
  Fmu& operator=(const Fmu&) = delete;

  [[nodiscard]] const ModelDescription& description() const;
  [[nodiscard]] Kind kind() const;
  [[nodiscard]] const std::string& file_name() const;                 // "StateSpace.fmu"
  [[nodiscard]] const std::string& model_identifier() const;          // of the chosen interface
  [[nodiscard]] const std::filesystem::path& unpacked_dir() const;    // the temporary folder
  [[nodiscard]] const std::filesystem::path& binary_path() const;     // the .so loaded
  [[nodiscard]] const std::vector<std::string>& notes() const;        // e.g. a binary found under the other name

  // fmi2Instantiate / fmi3InstantiateModelExchange / fmi3InstantiateCoSimulation. A NULL instance throws FmuError
  // quoting the FMU's last logged error message and the token it was given.
  [[nodiscard]] Instance instantiate(InstanceOptions options = {}) const;

 private:
  explicit Fmu(std::shared_ptr<detail::LoadedFmu> loaded);
  std::shared_ptr<detail::LoadedFmu> loaded_;
};

// RAII around one FMU instance: the destructor calls fmiTerminate if the instance is initialized (Event,
// ContinuousTime or Step state), then fmiFreeInstance (not after Fatal). A failure there goes to the log sink.
class Instance {
 public:
  ~Instance();
  Instance(Instance&&) noexcept;
  Instance& operator=(Instance&&) noexcept;
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  [[nodiscard]] const ModelDescription& description() const;
  [[nodiscard]] Kind kind() const;
  [[nodiscard]] const std::string& fmu_name() const;
  [[nodiscard]] InstanceState state() const;
  [[nodiscard]] std::optional<double> time() const;  // the model time the loader last gave the FMU

  // --- variables ---------------------------------------------------------------------------------------------
  // By name (variable, FMI 3.0 alias, or array assembled from name[i] / name[i,j]). Unknown name: UsageError
  // listing close names, or what the FMU has.
  [[nodiscard]] Binding bind(std::string_view name) const;

  // values.size() must equal binding.size(). Float64 also serves Float32 variables (converted); the integer
  // functions serve every integer type and Enumeration (range-checked), UInt64 beyond INT64_MAX needs *_uint64.
  // Setting is checked against the standard's rules for the current state (e.g. a structural parameter only in
  // Configuration Mode, a calculated output never) before the FMU is called.
  void set_float64(const Binding& binding, std::span<const double> values);
  void get_float64(const Binding& binding, std::span<double> values);
  [[nodiscard]] std::vector<double> get_float64(const Binding& binding);
  void set_int64(const Binding& binding, std::span<const std::int64_t> values);
  void get_int64(const Binding& binding, std::span<std::int64_t> values);
  void set_uint64(const Binding& binding, std::span<const std::uint64_t> values);
  void get_uint64(const Binding& binding, std::span<std::uint64_t> values);
  void set_boolean(const Binding& binding, std::span<const bool> values);
  void get_boolean(const Binding& binding, std::span<bool> values);
  void set_string(const Binding& binding, std::span<const std::string> values);
  [[nodiscard]] std::vector<std::string> get_string(const Binding& binding);

  // --- life cycle ----------------------------------------------------------------------------------------------
  // fmi2SetDebugLogging / fmi3SetDebugLogging; categories empty: all. Called only when asked.
  void set_debug_logging(bool on, std::span<const std::string> categories = {});
  // FMI 3.0 Configuration Mode (from Instantiated) or Reconfiguration Mode (from Event / Step, tunable structural
  // parameters only). Leaving it re-reads the number of states and event indicators; Bindings made before are
  // stale.
  void enter_configuration_mode();
  void exit_configuration_mode();
  // FMI 2.0: fmi2SetupExperiment then fmi2EnterInitializationMode; FMI 3.0: fmi3EnterInitializationMode.
  void enter_initialization(double start_time, std::optional<double> tolerance = std::nullopt,
                            std::optional<double> stop_time = std::nullopt);
  // To Event Mode (ME; FMI 3.0 CS with event_mode_used) or Step Mode (CS).
  void exit_initialization();
  void terminate();  // fmiTerminate (from Event, ContinuousTime or Step)

  // --- Model Exchange ------------------------------------------------------------------------------------------
  [[nodiscard]] std::size_t number_of_continuous_states() const;
  [[nodiscard]] std::size_t number_of_event_indicators() const;
  void set_time(double time);
  void set_continuous_states(std::span<const double> x);  // x.size() == number_of_continuous_states()
  void get_continuous_states(std::span<double> x);
  void get_derivatives(std::span<double> dx);
  void get_event_indicators(std::span<double> z);          // z.size() == number_of_event_indicators()
  void get_nominals(std::span<double> nominals);
  CompletedStep completed_integrator_step(bool no_set_fmu_state_prior_to_current_point = true);
  // Enters Event Mode (unless already there, as after exit_initialization), iterates fmi2NewDiscreteStates /
  // fmi3UpdateDiscreteStates until no new discrete states are needed (at most 1000 times), and stays in Event Mode:
  // call enter_continuous_time_mode() (ME) or enter_step_mode() (FMI 3.0 CS) next.
  EventUpdate handle_event();
  void enter_continuous_time_mode();

  // --- Co-Simulation -------------------------------------------------------------------------------------------
  // One communication step from t to t + h. FMI 2.0's "fmi2Discard and fmi2Terminated" is returned as terminate.
  DoStepResult do_step(double t, double h, bool no_set_fmu_state_prior_to_current_point = true);
  void enter_step_mode();  // FMI 3.0 CS with event_mode_used: from Event Mode back to Step Mode

 private:
  friend class Fmu;
  explicit Instance(std::unique_ptr<detail::InstanceCore> core);
  std::unique_ptr<detail::InstanceCore> core_;
};

}  // namespace dobcsim::fmi
