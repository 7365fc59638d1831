#pragma once
// The controller SDK: a control law is one class; the framework gives it the lockstep, real-time pacing,
// join/leave and failover (ownership by strength), recording, parameter parsing and bad-input handling.
//
//   Control law (discrete time, evaluated once per sample k, in step order, from the first sample k₀ it sees):
//       u_k = g(k, t_k, x_k, d̂_k; ξ_k, θ),   ξ_{k+1} = s(k, t_k, x_k, d̂_k; ξ_k, θ)
//   x_k:  the measured state, or the estimate x̂_k of its observer (full-order observer, Section 3)
//   d̂_k:  the disturbance estimate of its observer (empty if the controller names no observer)
//   ξ_k:  the law's own state (anti-windup integrators, filters), held in the object; θ: its parameters
//
//   DDS:   reads dobcsim/estimate (from its observer) if it names one, else dobcsim/plant/output;
//          writes dobcsim/control (u_k with its name and strength) and its record row [u_k]
//
// Life cycle (hooks with empty defaults; hooks.h): a law is told when it starts, when its output starts or stops
// counting (ownership by strength: the plant obeys the strongest controller of the runner's list, plant_service.h),
// and when it ends. Every controller computes u_k at every step from its start, the owner and its standbys alike
// (hot standby: a standby that takes over has its state ξ current). In the order they are called:
//   on_configure(c)   once, before any sample (c.first_step: the earliest k₀; c.h: the sample time)
//   on_activate(h)    just before update(k) of the first step k it computes as the owner: its first sample k₀
//                     (h.cause Start if k₀ = 0, Join if it joins a running loop at k₀ > 0), or a step after it had
//                     been a standby (Takeover: the stronger controller left the runner's list)
//   on_standby(h)     just before update(k) of the first step k it computes while another controller owns the loop:
//                     its first sample k₀ (Start or Join, as a standby), or the step a stronger controller took over
//                     at (Overtaken)
//   on_shutdown(s)    once, last: the end of the run, a stop or kill, the runner's abort, or a failure
// h.in is the sample update() gets next, so a hook may seed ξ from it (h.first(): ξ has not started). Ownership is
// as the runner's run commands say, from the step the plant switches at when that is a hold
// (services/controller_ownership.h). A hold itself (the plant paused while the runner starts or stops a component)
// calls no hook: no simulated time passes, and update(k + 1) follows update(k) as always. With a network link a
// step whose input has not arrived is answered with u = 0 without calling the law; a hook then comes with the next
// update(). Hooks come in step order with update(), never between a hook and the update() it precedes.
//
// A scenario names a component by `law:` (built in: dobc, robust, state_feedback) or `component:` (an
// executable of its own, found on the component path; see docs/sdk.md). The built-in laws are registered through
// exactly this interface (builtin_controllers()).
#include "dobcsim/config/scenario.h"
#include "dobcsim/sdk/hooks.h"
#include "dobcsim/sdk/params.h"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace dobcsim::sdk {

/// What a law sees at sample k.
struct ControlInput {
  std::uint64_t k = 0;          ///< sample index
  double t = 0.0;               ///< t_k = k h [s]
  const Eigen::VectorXd& x;     ///< x_k or x̂_k ∈ Rⁿ
  const Eigen::VectorXd& d_hat; ///< d̂_k ∈ Rᵐ, or empty without an observer
};

/// Why on_activate or on_standby is called at step k.
enum class HandoverCause : std::uint8_t {
  Start,      ///< its first sample, k₀ = 0: it starts with the loop
  Join,       ///< its first sample, k₀ > 0: it joins a running loop (a timeline start, a controller started by hand)
  Takeover,   ///< on_activate: it was a standby; the controller it stood by for has left the runner's list
  Overtaken,  ///< on_standby: it was the owner; a stronger controller has joined
};

/// What on_activate and on_standby are told: the step and why; `in` is sample k, which update() gets next.
struct Handover {
  HandoverCause cause;
  const ControlInput& in;
  /// The law's first sample: its own state ξ starts here.
  bool first() const { return cause == HandoverCause::Start || cause == HandoverCause::Join; }
};

class ControlLaw {
 public:
  virtual ~ControlLaw() = default;
  /// Once, before any sample. Throw std::exception to fail the component before it reports ready.
  virtual void on_configure(const Configuration& /*c*/) {}
  /// Its output counts from step h.in.k on (see above): called just before that step's update().
  virtual void on_activate(const Handover& /*h*/) {}
  /// Another controller's output counts from step h.in.k on: called just before that step's update().
  virtual void on_standby(const Handover& /*h*/) {}
  /// Once, when its loop has ended (s.reason), after its last update(). Never followed by another call.
  virtual void on_shutdown(const Shutdown& /*s*/) {}
  /// u_k ∈ Rᵐ; may advance the law's own state. Must not block, do I/O or read clocks; throw std::exception to fail
  /// the component (the verdict names it). A non-finite u fails the component before it is published.
  virtual Eigen::VectorXd update(const ControlInput& in) = 0;
  /// update() into `u`, which holds the previous u: the service calls this one. The default calls update(); a law
  /// that fills `u` in place (as the built-ins do) keeps the step path free of heap allocations. Same u either way.
  virtual void update_into(const ControlInput& in, Eigen::VectorXd& u) { u = update(in); }
};

/// What a law is built from.
struct ControllerContext {
  const config::Scenario& scenario;             ///< the whole (resolved) scenario: time step, plant, disturbance
  const config::ControllerSettings& settings;   ///< this controller's section (name, observer, strength, K, ...)
  const Params& params;  ///< its `params:`, checked against its schema (a built-in law: its keys, parsed with the scenario)
  LoopSizes sizes() const;
};

/// A kind of controller an executable provides: its name (what `law:` or `component:` says), its parameters and
/// its factory. Throw std::invalid_argument from `make` for parameter values the schema cannot express
/// (e.g. a gain that does not stabilise); it becomes a scenario error at the controller's `params`.
struct ControllerComponent {
  std::string name;
  std::string description;
  ParamSchema schema;
  std::function<std::unique_ptr<ControlLaw>(const ControllerContext&)> make;
};

/// Builds `settings`' law from the component in `components` it names (law or component). Throws
/// config::ConfigError at the controller's node if none of `components` is the one named, or if its params are bad.
std::unique_ptr<ControlLaw> make_control_law(const std::vector<ControllerComponent>& components,
                                             const config::Scenario& scenario, const config::ControllerSettings& settings);

/// The laws of the paper: dobc (u = −d̂ + K x), robust and state_feedback (u = K x). dobcsim-controller runs these.
std::vector<ControllerComponent> builtin_controllers();

}  // namespace dobcsim::sdk
