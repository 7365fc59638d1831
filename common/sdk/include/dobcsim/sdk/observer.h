#pragma once
// The observer SDK: an observer is one class; the framework gives it the sample ordering, the network link
// (hold or predict when a sample is late or lost), join/leave, recording, parameter parsing and bad-input handling.
//
//   Observer (discrete time, one update per sample k, in step order, from the first sample k₀ it receives):
//       ζ_{k₀} = ι(x_{k₀}, y_{k₀}; θ)                                   start
//       ζ_k    = φ(ζ_{k−1}; t_{k−1}, x_{k−1}, y_{k−1}, u_{k−1}; θ)      k > k₀ (u_{k−1} held over [t_{k−1}, t_k))
//       (d̂_k, ŵ_k, x̂_k) = η(ζ_k, x_k, y_k; θ)
//   x_k ∈ Rⁿ: the measured state; y_k ∈ Rᵖ: the measured output; u_{k−1} ∈ Rᵐ: the input the plant held, whoever
//   computed it (so a switch of controller or a held input is accounted for). ζ: the observer's state, in the object.
//   Output: d̂_k ∈ Rᵐ, ŵ_k ∈ R^q (or empty: an observer with no model of the exosystem, recorded as empty cells),
//           x̂_k ∈ Rⁿ (the measured x_k for an observer of d only).
//
//   DDS:    reads dobcsim/plant/output; writes dobcsim/estimate (under the observer's scenario name) and its record
//           row [d̂_k, ŵ_k, x̂_k].
//
// Life cycle (hooks with empty defaults; hooks.h), in the order they are called:
//   on_configure(c)   once, before any sample
//   on_activate(a)    once, at its first sample k₀ (a.join: k₀ > 0, it joins a running loop), before anything is
//                     computed for k₀: before the update() that starts ζ, or, over a network link that has brought
//                     nothing yet, before the steps answered with initial()
//   on_shutdown(s)    once, last: the end of the run, a stop or kill, the runner's abort, or a failure
// An observer has no standby: its estimate goes out at every step; which observer a controller listens to is the
// controller's choice (its standby observers, controller_service.h).
//
// A scenario names an observer by `kind:` (built in: disturbance, full_order) or `component:` (an executable of
// its own; docs/sdk.md). The built-in observers are registered through exactly this interface (builtin_observers()).
#include "dobcsim/config/scenario.h"
#include "dobcsim/sdk/hooks.h"
#include "dobcsim/sdk/params.h"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace dobcsim::sdk {

/// Sample k as the observer receives it.
struct ObserverInput {
  std::uint64_t k = 0;                 ///< sample index
  double t = 0.0;                      ///< t_k = k h [s]
  const Eigen::VectorXd& x;            ///< x_k ∈ Rⁿ
  const Eigen::VectorXd& y;            ///< y_k ∈ Rᵖ
  const Eigen::VectorXd& u_previous;   ///< u_{k−1} ∈ Rᵐ held over [t_{k−1}, t_k); empty at k = 0
};

/// What an observer reports at sample k.
struct EstimateValue {
  Eigen::VectorXd d_hat;  ///< d̂_k ∈ Rᵐ
  Eigen::VectorXd w_hat;  ///< ŵ_k ∈ R^q, or empty
  Eigen::VectorXd x_hat;  ///< x̂_k ∈ Rⁿ
};

/// What on_activate is told: the observer's first sample k₀.
struct ObserverStart {
  std::uint64_t k = 0;  ///< k₀
  double t = 0.0;       ///< t_{k₀} [s]
  bool join = false;    ///< k₀ > 0: it joins a running loop
};

class Observer {
 public:
  virtual ~Observer() = default;
  /// Once, before any sample. Throw std::exception to fail the component before it reports ready.
  virtual void on_configure(const Configuration& /*c*/) {}
  /// Once, at its first sample k₀, before anything is computed for it (see above).
  virtual void on_activate(const ObserverStart& /*a*/) {}
  /// Once, when its loop has ended (s.reason), after its last update(). Never followed by another call.
  virtual void on_shutdown(const Shutdown& /*s*/) {}
  /// The estimate before any sample has arrived (over a network link): from the observer's initial conditions.
  virtual EstimateValue initial() const = 0;
  /// Sample k. The first call (any k₀) starts the observer; later calls come with k = previous k + 1. Must not block,
  /// do I/O or read clocks; throw std::exception to fail the component. Non-finite output fails it before it is sent.
  virtual EstimateValue update(const ObserverInput& in) = 0;
  /// update() into `out`, whose vectors hold the previous estimate: the service calls this one. The default calls
  /// update(); an observer that fills `out` in place (as the built-ins do) keeps the step path free of heap
  /// allocations, which real-time runs want. Both must give the same estimate.
  virtual void update_into(const ObserverInput& in, EstimateValue& out) { out = update(in); }
  /// Sample k did not arrive (network link, on_missing: predict): run the model one step open loop from the last
  /// sample. Return nothing if the observer cannot predict: it is then given its last sample again (hold).
  virtual std::optional<EstimateValue> predict(std::uint64_t /*k*/, double /*t*/) { return std::nullopt; }
};

/// What an observer is built from.
struct ObserverContext {
  const config::Scenario& scenario;           ///< the whole (resolved) scenario: time step, plant, exosystem
  const config::ObserverSettings& settings;   ///< this observer's section (name, L, w_hat0, ...)
  const Params& params;                       ///< its `params:`, checked against its schema (a built-in kind: its keys, parsed with the scenario)
  LoopSizes sizes() const;
};

/// A kind of observer an executable provides (see ControllerComponent).
struct ObserverComponent {
  std::string name;
  std::string description;
  ParamSchema schema;
  std::function<std::unique_ptr<Observer>(const ObserverContext&)> make;
};

/// Builds `settings`' observer from the component in `components` it names (kind or component). Throws
/// config::ConfigError at the observer's node if none of `components` is the one named, or if its params are bad.
std::unique_ptr<Observer> make_observer(const std::vector<ObserverComponent>& components, const config::Scenario& scenario,
                                        const config::ObserverSettings& settings);

/// The observers of the paper: disturbance (Section 4, (13)) and full_order (Section 3, (4)). dobcsim-observer runs these.
std::vector<ObserverComponent> builtin_observers();

}  // namespace dobcsim::sdk
