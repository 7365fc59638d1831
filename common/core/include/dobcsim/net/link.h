#pragma once
// Network links between the components of a loop (docs/networked.md): TrueTime-style conditions, applied by the
// receiving component, sample by sample, so that a lockstep run simulates them exactly and reproducibly.
//
// A link carries one sample per step: sample k, sent at t_k, is lost (loss model) or arrives at a_k = t_k + τ_k,
// τ_k ≥ 0 (delay model). Every draw is a pure function of (network seed, link instance, k) (util/counter_random.h),
// so a link's realisation does not depend on which process runs it or when: the same scenario and seed give the
// same recording; another seed another realisation.
//
//   delay τ_k   constant | uniform on [lo, hi] | normal(mean, std) truncated to [min, max] | empirical: one of a
//               list of measured delays, each equally likely
//   loss        none | Bernoulli(p) | Gilbert–Elliott: a two-state Markov chain, G (good) → B (bad) with probability
//               p, B → G with r, sample k lost with probability loss_good in G, loss_bad in B (defaults 0, 1).
//               The chain starts in G; its stationary loss rate is (r·loss_good + p·loss_bad)/(p + r) and a stay in
//               B lasts 1/r samples on average.
//
// What a receiver makes of it (LinkQueue):
//   sample instants (observers, controllers): at t_k the receiver has the newest sample j whose arrival is due by
//     then, j + ⌈τ_j / h⌉ ≤ k; it uses it as if it were current (zero-order hold at the receiver). When nothing
//     new has arrived it holds the last one, or (an observer with on_missing: predict) propagates its model one
//     step open loop.
//   event-driven (the plant's actuator): u_j takes effect at a_j itself, inside the step interval; the plant
//     integrates up to a_j and switches (exact for delays that are not multiples of h).
//   Either way a sample that arrives after a newer one (or with it) is late: it is never used.
//
// In real time (run.mode: realtime; TimedLinkQueue) the same draws are applied on the monotonic clock instead of the
// step grid: sample k, received at r_k (after the real transport), is held until a_k = r_k + τ_k, so the model's
// delay comes on top of the real one, as netem's would. A receiver at sample instants (its instant is the real
// arrival of its input's newest sample) uses the newest sample held past its a_j; the actuator applies u_j at a_j.
#include "dobcsim/record/step_timing.h"

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dobcsim::net {

/// The links of the loop, by the roles at their ends. A link instance joins two named components, e.g.
/// "plant->dob" or "dobc->plant"; each instance has its own realisation.
enum class LinkKind { PlantToObserver, PlantToController, ObserverToController, ControllerToPlant, DisturbanceToPlant };
inline constexpr LinkKind kLinkKinds[] = {LinkKind::PlantToObserver, LinkKind::PlantToController,
                                          LinkKind::ObserverToController, LinkKind::ControllerToPlant,
                                          LinkKind::DisturbanceToPlant};
/// "plant->observer", "plant->controller", "observer->controller", "controller->plant", "disturbance->plant".
std::string_view to_string(LinkKind kind);
std::optional<LinkKind> link_kind_from(std::string_view name);

struct DelayModel {
  enum class Kind { Constant, Uniform, Normal, Empirical } kind = Kind::Constant;
  double a = 0.0;  ///< constant: τ; uniform: lo; normal: mean [s]
  double b = 0.0;  ///< uniform: hi; normal: std [s]
  double min = 0.0, max = 0.0;  ///< normal: the truncation [min, max] [s]
  std::vector<double> values;   ///< empirical [s]
  /// The largest delay it can draw [s].
  double bound() const;
  /// The mean of its draws [s] (the truncated normal's own mean, not `a`).
  double mean() const;
};

struct LossModel {
  enum class Kind { None, Bernoulli, GilbertElliott } kind = Kind::None;
  double p = 0.0;          ///< Bernoulli: P(lost); Gilbert–Elliott: P(G → B)
  double r = 0.0;          ///< Gilbert–Elliott: P(B → G)
  double loss_good = 0.0;  ///< Gilbert–Elliott: P(lost | G)
  double loss_bad = 1.0;   ///< Gilbert–Elliott: P(lost | B)
  /// The long-run fraction of samples lost.
  double stationary_rate() const;
};

/// A receiver that runs at the sample instants, when no new sample has arrived: hold the last one, or propagate its
/// model open loop (observers only).
enum class OnMissing { Hold, Predict };

struct LinkSpec {
  DelayModel delay;
  LossModel loss;
  OnMissing on_missing = OnMissing::Hold;
};

/// The scenario's `network:` section: the conditions per link kind (a kind not listed is perfect).
struct NetworkSettings {
  std::uint64_t seed = 1;
  std::vector<std::pair<LinkKind, LinkSpec>> links;  ///< at most one per kind, in the order of kLinkKinds
  const LinkSpec* find(LinkKind kind) const;
  bool empty() const { return links.empty(); }
};

class LinkModel;
/// The model of the instance from->to of a link kind, or nothing if that kind is perfect. Instances: "plant-><observer>",
/// "plant-><controller>", "<observer>-><controller>", and the plant's two inputs "controller->plant" (the actuator,
/// whichever controller drives it) and "disturbance->plant".
std::optional<LinkModel> link_model(const NetworkSettings& network, LinkKind kind, std::string_view from, std::string_view to);

/// What happens to one sample.
struct Fate {
  bool lost = false;
  double delay = 0.0;  ///< τ [s], when not lost
};

/// The realisation of one link instance. fate(k) is a pure function of (seed, instance, k), except that
/// Gilbert–Elliott walks its chain from 0 to k once (memoised: asking for k in increasing order costs O(1) each).
class LinkModel {
 public:
  LinkModel(LinkSpec spec, std::uint64_t seed, std::string instance);
  Fate fate(std::uint64_t k);
  const LinkSpec& spec() const { return spec_; }
  const std::string& instance() const { return instance_; }

 private:
  double uniform(std::uint64_t k, std::uint64_t stream) const;  // in (0, 1)
  double draw_delay(std::uint64_t k) const;
  bool bad_at(std::uint64_t k);  // Gilbert–Elliott state of sample k

  LinkSpec spec_;
  std::string instance_;
  std::uint64_t key_;
  std::uint64_t chain_k_ = 0;  // the chain's state is known for sample chain_k_
  bool chain_bad_ = false;
};

/// Counts of one link instance over a run.
struct LinkCounts {
  std::uint64_t sent = 0;
  std::uint64_t delivered = 0;  ///< used by the receiver
  std::uint64_t lost = 0;
  std::uint64_t late = 0;       ///< arrived with or after a newer sample: never used
  std::uint64_t unarrived = 0;  ///< still in flight when the run ended (their arrival falls after T): never used
  std::vector<double> delays;   ///< τ of every sample not lost [s] (a LinkQueue keeps them only if asked: replay)
};

/// One arrival inside step interval k: sample `sample` arrives at t_k + offset.
struct Arrival {
  std::uint64_t sample = 0;
  double offset = 0.0;  ///< [s], 0 ≤ offset < h
};

/// A link seen from its receiver: samples go in as they are sent (increasing k); due(k) gives what arrives over
/// [t_k, t_{k+1}), in order of arrival, without the late ones. A perfect link (no model) delivers sample k at t_k.
class LinkQueue {
 public:
  enum class Receiver { SampleInstants, EventDriven };
  /// `keep_delays`: counts().delays keeps the delay of every sample sent (8 bytes a sample, for the report of a run
  /// replayed at its end); a component's queue does not (its memory must not grow with the run).
  LinkQueue(std::optional<LinkModel> model, double step, Receiver receiver, bool keep_delays = false);

  /// Sample k enters the link; false if it is lost.
  bool send(std::uint64_t k);
  /// The arrivals due in [t_k, t_{k+1}) (SampleInstants: those due by t_k, with offset 0), each newer than the
  /// one before; call once per step, k increasing.
  std::vector<Arrival> due(std::uint64_t k);
  /// SampleInstants: the newest sample due by t_k, if newer than the last one taken (else nothing new: hold).
  std::optional<std::uint64_t> take(std::uint64_t k);
  /// Samples still in flight at the end of the run are late.
  void finish();
  bool perfect() const { return !model_.has_value(); }
  const LinkCounts& counts() const { return counts_; }

 private:
  struct InFlight {
    std::uint64_t step;  // the step interval it arrives in (SampleInstants: the first instant at or after it)
    double offset;
    std::uint64_t sample;
  };
  std::optional<LinkModel> model_;
  double h_;
  Receiver receiver_;
  bool keep_delays_;
  std::deque<InFlight> in_flight_;  // ordered by (step, offset, sample)
  std::optional<std::uint64_t> newest_;  // the newest sample delivered
  LinkCounts counts_;
};

/// One arrival of a real-time link: sample `sample` takes effect at `at` [s, the caller's monotonic timeline].
struct TimedArrival {
  std::uint64_t sample = 0;
  double at = 0.0;
};

/// A link in real time, seen from its receiver (see the top of this file). Times are seconds on one monotonic
/// timeline that the caller reads (steady_clock); nothing here reads a clock, so it is tested with given times.
/// What it measures, per sample used: the delay from the sender's write to its use, (use − r_j) + transport_j, where
/// transport_j (from the DDS source timestamp to the reception) is given by the caller, and the use is the instant
/// that took it (sample instants) or its arrival a_j (event-driven). Fixed memory, whatever the run's length.
class TimedLinkQueue {
 public:
  explicit TimedLinkQueue(LinkModel model);
  /// Sample k, received at `received` [s], `transport` [s] after its sender wrote it (0 when unknown); false if the
  /// model loses it. A sample already sent (a re-send) is ignored: false, nothing counted.
  bool send(std::uint64_t k, double received, double transport);
  /// Sample instants: the newest sample held past its arrival by `now`, if newer than the last one taken (the older
  /// ones it passes are late); else nothing new (hold).
  std::optional<std::uint64_t> take(double now);
  /// Event-driven: the samples whose arrival is before `until`, in order of arrival, each newer than the one before
  /// (a sample that arrives after a newer one is late, dropped).
  std::vector<TimedArrival> due(double until);
  /// Samples still held at the end of the run are unarrived.
  void finish();
  const LinkCounts& counts() const { return counts_; }
  const record::StepTiming& delays() const { return delays_; }        ///< measured, of the samples used [s]
  const record::StepTiming& transport() const { return transport_; }  ///< the real part alone [s]
  const LinkModel& model() const { return model_; }
  std::size_t held() const { return held_.size(); }  ///< samples in flight now

 private:
  struct Held {
    double at;        // a_j = r_j + τ_j
    double received;  // r_j
    double transport;
    std::uint64_t sample;
  };
  void use(const Held& h, double when);
  LinkModel model_;
  std::deque<Held> held_;  // ordered by (at, sample)
  std::optional<std::uint64_t> newest_;  // the newest sample used
  std::optional<std::uint64_t> last_sent_;
  LinkCounts counts_;
  record::StepTiming delays_, transport_;
};

/// The name of a link instance: "<from>-><to>".
std::string instance_name(std::string_view from, std::string_view to);

/// The counts of a link instance over samples [first, last) as its receiver sees them (the same rules): the
/// report of what the network did, computed again from the realisation by whoever writes the results.
LinkCounts replay(LinkKind kind, LinkModel model, double step, std::uint64_t first, std::uint64_t last);

}  // namespace dobcsim::net
