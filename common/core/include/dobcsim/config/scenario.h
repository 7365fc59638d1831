#pragma once
// A scenario: everything a run needs, loaded once from YAML, checked at load, and written back out
// ("resolved", with includes merged and defaults filled in) next to the results. Every component process
// loads the same resolved file, so every component sees the same numbers.
//
// Sections (docs/scenarios.md has the full reference, generated from their declarations):
//   name, description
//   time:        step h [s] > 0, duration T [s] (T/h must be a whole number of steps)
//   plant:       A0, B0, F01, f01 (terms), U1, C0, D0, F02, f02, U2, x0, integrator
//   disturbance: W, V, w0, lookahead (steps the generator may run ahead of the plant)
//   observers:   name → {kind: disturbance, L, w_hat0, discretization} (a built-in kind's keys: builtin_params.h)
//   controllers: name → {law: dobc | robust | state_feedback, K | (epsilon, Q, D, E), observer, strength}
//                or {component: NAME, observer, strength, params: {...}} (a user component, docs/sdk.md)
//                every component section also takes cpu: N (its process pinned to CPU N by the runner)
//   metrics:     window_start [s], estimate_window [s]
//   run:         start_timeout, stall_timeout, resend_period [s] (wall-clock supervision only), quality (real time)
//   network:     seed, links: kind → {delay, loss, on_missing} (net/link.h, docs/networked.md)
//   signals:     x, u, y, d, w: [{name, unit}, ...] (plots, comparison tables, run.json "signals")
//   derived:     written by the runner (the robust gain and its certificate); ignored when read
#include "dobcsim/config/config_node.h"
#include "dobcsim/config/params.h"
#include "dobcsim/control/riccati.h"
#include "dobcsim/design/dobc_design.h"
#include "dobcsim/estimation/disturbance_observer.h"
#include "dobcsim/model/plant_model.h"
#include "dobcsim/net/link.h"
#include "dobcsim/sim/integrator.h"

#include <Eigen/Core>

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dobcsim::config {

/// Most sample intervals N = T/h of a run: the runner keeps the recording in memory for the metrics (a few
/// hundred bytes per step) and writes a CSV row per step.
inline constexpr std::uint64_t kMaxSteps = 100'000'000;
/// Most bytes recording.csv may be estimated to take (estimated_recording_bytes).
inline constexpr std::uint64_t kMaxRecordingBytes = std::uint64_t{4} << 30;  // 4 GiB

struct TimeSettings {
  double step = 0.001;      ///< h [s]
  double duration = 20.0;   ///< T [s]
  std::uint64_t steps = 0;  ///< N = T/h sample intervals; samples k = 0..N
  double time_of(std::uint64_t k) const { return static_cast<double>(k) * step; }  ///< t_k = k h
};

/// The highest CPU a component's `cpu:` may name (CPU_SETSIZE − 1).
inline constexpr std::int32_t kMaxCpu = 1023;

/// `plant.fmu`: an FMU (FMI 2.0 / 3.0) as the plant that runs (docs/fmi.md); the plant section's matrices stay the
/// nominal model the observers and the designs use.
struct FmuSettings {
  enum class Interface { Auto, ModelExchange, CoSimulation };
  /// A value set on the FMU before its initialization: a scalar (1×1), a vector (n×1) or a matrix, by name.
  struct Parameter {
    std::string name;
    Eigen::MatrixXd value;
    enum class Shape { Scalar, Vector, Matrix } shape = Shape::Scalar;
    SourceLocation where;
  };
  /// An FMU input and what drives it: u, d, or u + d (model (1) adds d to u).
  struct Input {
    std::string name;
    enum class Source { U, D, UPlusD } source = Source::UPlusD;
    SourceLocation where;
  };
  std::string path;                    ///< the .fmu, absolute (written relative to the scenario file)
  Interface interface = Interface::Auto;  ///< Auto: model exchange where the FMU offers it, else co-simulation
  std::vector<Parameter> parameters;   ///< in the order written
  std::vector<Input> inputs;
  std::vector<std::string> state;      ///< the FMU variables whose values, concatenated, are x (n entries)
  std::vector<std::string> output;     ///< those that give y (p entries); empty: y = C0 x + F02 f02 + D0 d
  std::int64_t substeps = 1;           ///< co-simulation: doStep calls per sample interval
  bool logging = false;                ///< the FMU's debug logging on (its messages go to the plant's log)
  SourceLocation where;                ///< of the fmu section (errors about the FMU's variables point here)
  SourceLocation where_state, where_output;
};

struct PlantSettings {
  model::PlantModel model;            ///< model (1): the plant that runs, or, with a component or an FMU, the nominal model
  std::optional<FmuSettings> fmu;     ///< `plant.fmu`: an FMU is the plant that runs
  Eigen::VectorXd x0;
  sim::IntegratorOptions integrator;
  std::string component;              ///< a plant of one's own (sdk/plant.h): its executable; "" is model (1)
  std::optional<ConfigNode> params;   ///< its `params:` (checked by the component's own schema)
  SourceLocation where;               ///< of the plant section
  std::int32_t cpu = -1;              ///< `cpu:` the runner pins this component's process to that CPU (sched_setaffinity); -1: not pinned
};

struct DisturbanceSettings {
  Eigen::MatrixXd W;   ///< the exosystem (2): what runs, or with a component the model the observers are designed with
  Eigen::MatrixXd V;
  Eigen::VectorXd w0;  ///< w(0)
  std::string component;              ///< a source of one's own (sdk/disturbance.h): its executable; "" is (2)
  std::optional<ConfigNode> params;   ///< its `params:` (checked by the component's own schema)
  SourceLocation where;               ///< of the disturbance section
  std::int32_t cpu = -1;              ///< `cpu:` the runner pins this component's process to that CPU (sched_setaffinity); -1: not pinned
  int lookahead = 25000;  ///< samples the generator may publish ahead of the plant (it learns the plant's progress
                          ///< from its 5 Hz heartbeat, so this must cover well over 0.2 s of steps: in-process
                          ///< runs make 50,000 steps/s; 25,000 doubles of d for one input are 200 kB)
  int batch = 50;        ///< samples per dobcsim/disturbance message
};

/// disturbance: the Section 4 observer (13), full state measured; full_order: the Section 3 observer (4) on y;
/// Component: an observer of the user's own (`component: NAME`, docs/sdk.md).
enum class ObserverKind { Disturbance, FullOrder, Component };

/// A gain designed at load time from an LMI (or a given gain checked against it), with the certificate.
struct DesignedGain {
  design::DesignOptions options;
  design::Certificate certificate;
  bool verified_only = false;  ///< the gain was given, and only checked (dobcsim-design)
};

/// When the runner starts a controller or an observer: at the start of the run, at a timeline event, or never (someone starts
/// it by hand, and it joins the run when it appears; controllers only).
enum class Launch { Start, Timeline, Manual };

struct ObserverSettings {
  std::string name;
  ObserverKind kind = ObserverKind::Disturbance;
  /// A built-in kind's parameters, as its schema declares them (builtin_params.h: L, w_hat0, x_hat0,
  /// discretization), with L replaced by the design's when `design:` found it: what the resolved scenario writes.
  Params values;
  /// The gain in use, q×n (disturbance) or (n+q)×p (full order): the given L, or the design's; empty for a component.
  const Eigen::MatrixXd& L() const;
  std::optional<DesignedGain> designed;  ///< set when L came from `design:` (LMI (17) or (12))
  std::string component;              ///< kind == Component: its executable, as for ControllerSettings::component
  std::optional<ConfigNode> params;   ///< kind == Component: its `params:` (checked by the component's own schema)
  SourceLocation where;               ///< of this observer's section, for errors found later (params)
  Launch launch = Launch::Start;      ///< start or timeline (it joins at its event's step; stop: it leaves)
  std::int32_t cpu = -1;              ///< `cpu:` the runner pins this component's process to that CPU (sched_setaffinity); -1: not pinned
  /// What the observer runs: the kind's name (disturbance, full_order), or the component's.
  std::string kind_name() const;
};

/// A built-in law, or Component: a controller of the user's own (`component: NAME`, docs/sdk.md), or Fmu: a
/// co-simulation FMU as the law (`law: fmu`, docs/fmi.md), e.g. the DOBC dobcsim-fmu-export writes.
enum class ControllerLaw { Dobc, Robust, StateFeedback, Component, Fmu };

/// `controllers.NAME.fmu`: a co-simulation FMU as the control law (docs/fmi.md). At sample k, after doStep(t_{k−1},
/// h) if it has stepped before, its `state` inputs are set to x_k and its `output` variables read as u_k.
struct ControllerFmuSettings {
  std::string path;                                ///< the .fmu, absolute (written relative to the scenario file)
  std::vector<FmuSettings::Parameter> parameters;  ///< set by name before its initialization, in the order written
  std::vector<std::string> state = {"x"};          ///< the FMU inputs that take x (n entries in all)
  std::vector<std::string> output = {"u"};         ///< the FMU outputs that are u (m entries in all)
  bool logging = false;                            ///< the FMU's debug messages too
  SourceLocation where;                            ///< of the fmu section
  SourceLocation where_state, where_output;
};

struct ControllerSettings {
  std::string name;
  ControllerLaw law = ControllerLaw::Dobc;
  /// law == Component: the component, as the scenario names it: an executable on the component path
  /// ("saturated-dobc") or a path to one, relative to the scenario's folder ("./bin/my-law")
  std::string component;
  std::optional<ConfigNode> params;  ///< law == Component: its `params:` (checked by the component's own schema)
  SourceLocation where;              ///< of this controller's section, for errors found later (params)
  /// A built-in law's parameters, as its schema declares them (builtin_params.h: K; epsilon, Q, D, E for robust),
  /// with K replaced by the design's when `design:` found it: what the resolved scenario writes.
  /// For robust, K is the Petersen–Hollot K_r computed at load (in `values`, not written back: it is derived).
  Params values;
  /// The gain in use, m×n: the given K, the design's, or the robust law's K_r; empty for a component or an FMU.
  const Eigen::MatrixXd& K() const;
  std::string observer;      ///< the observer whose d̂ a DOBC law uses
  /// Hot standbys of that observer (`observer: [dob, dob2]`), in order: when the runner confirms that the observer in
  /// use has died, the controller takes the next one's estimate of the same step (no step lost).
  std::vector<std::string> standby_observers;
  /// observer, then standby_observers.
  std::vector<std::string> observers() const;
  int strength = 100;        ///< ownership strength: the live controller with the highest strength drives the plant
  Launch launch = Launch::Start;
  std::int32_t cpu = -1;              ///< `cpu:` the runner pins this component's process to that CPU (sched_setaffinity); -1: not pinned
  std::optional<control::RobustGainResult> robust_result;
  std::optional<DesignedGain> designed;  ///< set when K came from `design:` (LMI (16))
  std::optional<ControllerFmuSettings> fmu;  ///< law == Fmu
  /// A DOBC law, or a component that names an observer, reads dobcsim/estimate; the others the plant output.
  bool needs_estimate() const { return law == ControllerLaw::Dobc || (law == ControllerLaw::Component && !observer.empty()); }
  /// What the controller runs: the law's name, or the component's.
  std::string kind_name() const;
  /// law == Robust: the Riccati equation's data (epsilon, Q, D, E) from `values`.
  control::RobustDesign robust_design() const;
};

struct MetricsSettings {
  double window_start = 5.0;     ///< peak and RMS of x over [window_start, T] [s]
  double estimate_window = 5.0;  ///< max |d − d̂| over [T − estimate_window, T] [s]
};

enum class RunMode { Lockstep, Realtime };

/// run.protection: encrypt: discovery, liveliness, every submessage and every payload encrypted and authenticated
/// (AES-GCM); payload: the samples, discovery and liveliness so, the reliability submessages (heartbeats,
/// acknowledgements, gaps) in the clear; sign: all of it authenticated (AES-GMAC; a sample as part of its DATA
/// submessage), nothing encrypted.
enum class Protection { Encrypt, Payload, Sign };
std::string to_string(Protection p);

/// run.quality: the thresholds a real-time run is judged by at its end (run.json "quality"; a degraded run exits
/// kExitDegraded unless accepted). A lockstep run is always ok: the plant waits for every command.
struct QualitySettings {
  double max_miss_fraction = 0.01;  ///< [1] deadline misses (inputs held) over the run's steps
  std::int64_t max_held_steps = 1;  ///< [steps] the longest run of consecutive held inputs after start-up
  /// [s] p99 of the plant's latency from publishing x_k to receiving u_k; absent in a file: h/2 (filled in at load)
  std::optional<double> max_latency_p99;
  bool accept = false;  ///< a degraded run exits 0 (kExitOk), still reported degraded
};

/// Recording formats (run.record, dobcsim-run --record): recording.csv is always written; the others are converted
/// from it when a run ends (orchestrator/record_formats.h).
enum class RecordFormat { Csv, Mcap, Mat };
/// The formats' names, as run.record and --record write them.
inline constexpr std::pair<RecordFormat, std::string_view> kRecordFormatNames[] = {
    {RecordFormat::Csv, "csv"}, {RecordFormat::Mcap, "mcap"}, {RecordFormat::Mat, "mat"}};

struct RunSettings {
  RunMode mode = RunMode::Lockstep;  ///< lockstep: deterministic; realtime: the plant is paced by the wall clock at 1/h
  double bumpless_time = 0.2;   ///< [s] after the plant changes controller, the jump in u is blended out over this time
  double start_timeout = 30.0;  ///< [s] wall clock allowed for all components to start and match
  double stall_timeout = 10.0;  ///< [s] wall clock without progress before a component is declared stuck
  double resend_period = 0.05;  ///< [s] wall clock before a waiting component re-sends its last sample
  /// The loop has diverged when some |x_i| exceeds this (in the states' units): the run stops there and says so.
  double divergence_limit = 1e6;
  /// DDS Security (docs/security.md): every participant authenticates with a certificate of the run's own CA and
  /// holds only its role's grants; data are encrypted. Distributed runs only (in one process nothing is on a network).
  bool security = false;
  /// With security: what the governance protects, and how (docs/security.md, "Protection levels"). Every level
  /// authenticates every participant and enforces the grants; they differ in what a network eavesdropper can read
  /// and which messages a forger could alter.
  Protection protection = Protection::Encrypt;
  /// Real time only: SCHED_FIFO priority of every component process (0: the default scheduler), and mlockall.
  std::int64_t priority = 0;
  bool lock_memory = false;
  /// Distributed runs: a component handles a sample in the DDS callback that received it (true: no thread wake-up
  /// per hop), or hands it to its own thread (false). Results are the same either way.
  bool dispatch_in_callback = true;
  /// timing.json: each component's compute time per step, apart from the deterministic outputs (as dobcsim-run
  /// --timing; record/step_timing.h). Never changes results.
  bool timing = false;
  /// run.record: the recording's formats, csv first and always (as dobcsim-run --record, which overrides it).
  std::vector<RecordFormat> record{RecordFormat::Csv};
  QualitySettings quality;  ///< run.quality: what a real-time run must meet to be judged ok (never changes results)
};

/// A scripted event at a step boundary (docs/scenarios.md): the runner holds the plant before sample `step`,
/// acts, and releases it, so the same timeline gives the same recording on every run.
struct TimelineEvent {
  enum class Kind { Start, Stop, Kill, Disturbance } kind = Kind::Start;
  double at = 0.0;         ///< [s]
  std::uint64_t step = 0;  ///< the first sample after the event: round(at / h)
  std::string target;      ///< the controller or observer (start, stop, kill)
  // Disturbance: from `step` on, w_k = e^{W (t_k − t_event)} w_event, d_k = V w_k; w_event = w0 if given, else
  // the previous exosystem's w(t_event). The exosystem keeps its size.
  Eigen::MatrixXd W, V;
  std::optional<Eigen::VectorXd> w0;
};

/// A signal's name and unit as plots, tables and recordings' metadata show them (`signals:`), e.g. {"α", "rad"}.
struct SignalName {
  std::string name;
  std::string unit;  ///< "" : none given
};

/// `signals:` the names and units of the recording's vectors; an empty list: not declared (x1, x2, … without a unit).
struct SignalSettings {
  std::vector<SignalName> x;  ///< n entries: the states
  std::vector<SignalName> u;  ///< m entries: the inputs (ucmd too)
  std::vector<SignalName> y;  ///< p entries: the outputs
  std::vector<SignalName> d;  ///< rows of V entries: the disturbance (the observers' d̂ too)
  std::vector<SignalName> w;  ///< q entries: the exosystem's state (the observers' ŵ too)
  bool empty() const { return x.empty() && u.empty() && y.empty() && d.empty() && w.empty(); }
};

struct Scenario {
  std::string name;
  std::string description;
  std::string source;  ///< the file it was loaded from
  TimeSettings time;
  PlantSettings plant;
  DisturbanceSettings disturbance;
  std::vector<ObserverSettings> observers;
  std::vector<ControllerSettings> controllers;
  MetricsSettings metrics;
  RunSettings run;
  std::vector<TimelineEvent> timeline;  ///< sorted by step
  net::NetworkSettings network;         ///< empty: every link perfect (each sample arrives at its own instant)
  SignalSettings signals;               ///< names and units of x, u, y, d, w (plots, tables, run.json)

  const ObserverSettings& observer(const std::string& name) const;      ///< throws std::out_of_range
  const ControllerSettings& controller(const std::string& name) const;  ///< throws std::out_of_range
  /// The samples [first, end) a controller or observer of `name` runs for, from its launch and the timeline: from
  /// step 0 (launch: start) or its first start event, to its first stop or kill event after that (else N + 1).
  /// {N + 1, N + 1} if it never starts; for a manual controller, [0, N + 1) (it may be there at any step).
  std::pair<std::uint64_t, std::uint64_t> active_steps(const std::string& name) const;
};

/// The reference of every section (each declared once, common/core/src/section.h) as Markdown tables: key, kind, unit,
/// default, range, description. docs/scenarios.md holds it (checked by a test); `dobcsim-run --scenario-keys` prints it.
std::string scenario_key_reference();

/// Loads, merges includes (relative ones looked for as include_path.h says), validates and resolves (computes the
/// robust gains). Throws ConfigError.
Scenario load_scenario(const std::string& path, const IncludePath& include_path = {});
Scenario parse_scenario(const ConfigNode& root, const std::string& source);

/// An upper estimate of the size of the run's recording.csv: N + 1 lines (header and N rows) of one number per column
/// of services::csv_header (step, t, x, y, u, ucmd, d, w, each observer's d̂ and ŵ) at 25 bytes (a sign, 17
/// digits, a point, an exponent, a comma) and the longest controller name. Checked against kMaxRecordingBytes.
std::uint64_t estimated_recording_bytes(const Scenario& scenario);
/// The resolved scenario as YAML: loading it gives back the same Scenario, bit for bit.
void write_scenario(const Scenario& scenario, std::ostream& out);
/// A gains file a scenario can include: K of every dobc/state-feedback controller and L of every observer, with a
/// `certificate` section (LMI, margin, λ, eigenvalues, solver status) for those designed or verified.
void write_gains(const Scenario& scenario, std::ostream& out);

std::string to_string(ControllerLaw law);

}  // namespace dobcsim::config
