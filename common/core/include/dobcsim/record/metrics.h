#pragma once
// The figures a run is judged by, computed from the samples of a recording (the same code serves the distributed
// run, the in-process run and the continuous-time reference, so they are compared like for like): sample by sample
// (MetricsAccumulator: the runner, whose memory must not grow with the run) or over a whole Recording in memory
// (compute_metrics: the reference).
//
//   per state x_i:   peak |x_i| and RMS of x_i over the samples t_k ∈ [window_start, T); also peak |x_i| over [0, T)
//   control u_j:     peak |u_j| and RMS over the same window
//   per observer:    max |d − d̂| over t_k ∈ [T − estimate_window, T) (max over the components of d)
//   per switch of the controller driving the plant (step k_s where the source changes):
//                    the raw jump |u_cmd(k_s) − u(k_s − 1)| a plain switch would have applied, the jump actually
//                    applied |u(k_s) − u(k_s − 1)| (after bumpless blending), and peak |x_i|, peak |u| over
//                    [t_s, t_s + switch_window] against the same window before the switch
#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace dobcsim::record {

/// Sampled signals of one run: entry k of every vector is sample k (t_k = t[k]).
struct Recording {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> x;
  std::vector<Eigen::VectorXd> u;
  std::vector<Eigen::VectorXd> d;
  std::map<std::string, std::vector<Eigen::VectorXd>> d_hat;  ///< per observer
  std::vector<Eigen::VectorXd> u_cmd;   ///< the owner's command before blending (optional: empty = same as u)
  std::vector<std::string> source;      ///< the controller u came from (optional)
};

struct SwitchFigures {
  std::uint64_t step = 0;
  double t = 0.0;
  std::string from, to;
  double raw_jump = 0.0;      ///< |u_cmd(k_s) − u(k_s − 1)|
  double applied_jump = 0.0;  ///< |u(k_s) − u(k_s − 1)|
  std::vector<double> peak_x_before, peak_x_after;
  double peak_u_before = 0.0, peak_u_after = 0.0;
  double max_du_before = 0.0, max_du_after = 0.0;  ///< largest one-step change of u in each window
};

struct SignalFigures {
  double peak_abs = 0.0;      ///< over the window
  double rms = 0.0;           ///< over the window
  double peak_abs_all = 0.0;  ///< over the whole run
};

/// What the network did on one link instance (net/link.h): the counts of its realisation over the run.
struct LinkFigures {
  std::string link;  ///< the instance, e.g. "dob->dobc"
  std::string kind;  ///< e.g. "observer->controller"
  std::uint64_t sent = 0, delivered = 0, lost = 0, late = 0, unarrived = 0;
  double delay_mean = 0.0, delay_p50 = 0.0, delay_p99 = 0.0, delay_max = 0.0;  ///< [s], of the samples not lost
};

struct Metrics {
  double window_start = 0.0;
  double window_end = 0.0;
  double estimate_window_start = 0.0;
  std::size_t samples = 0;
  std::vector<SignalFigures> states;
  std::vector<SignalFigures> inputs;
  std::map<std::string, double> max_estimate_error;  ///< per observer, over the estimate window
  std::vector<SwitchFigures> switches;
  std::vector<LinkFigures> links;  ///< only for a scenario with a network section
};

/// Throws std::invalid_argument if the recording is empty, its vectors have different lengths or its times decrease.
/// (MetricsAccumulator over the recording's samples, in order.)
Metrics compute_metrics(const Recording& recording, double duration, double window_start, double estimate_window,
                        double switch_window = 2.0);

/// The same figures as compute_metrics, taken one sample at a time (the runner's recorder feeds it each row as the
/// row is written): memory does not grow with the samples. It keeps each signal's running peak and sum of squares,
/// each observer's running max |d − d̂|, the switches found so far, and — only with `switches` — the samples of the
/// last switch_window seconds (the window before a switch; about switch_window / h samples of x and u). Each figure
/// is computed with the same operations in the same sample order as over a whole Recording, so the numbers are the
/// same to the bit.
class MetricsAccumulator {
 public:
  /// `observers`: the names of the estimates add() is given, in that order. `switches`: add() is given the
  /// controller each input came from, and the switch figures are computed (without: Metrics::switches stays empty).
  MetricsAccumulator(double duration, double window_start, double estimate_window, double switch_window,
                     std::vector<std::string> observers, bool switches);

  /// Sample k = samples(): t_k (not less than the previous sample's: throws std::invalid_argument), x_k, u_k, the
  /// command before blending (null: u_k), d_k, each observer's d̂_k (a NaN in it: the observer did not run at this
  /// step) and the controller u_k came from (read only with `switches`).
  void add(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd* u_cmd,
           const Eigen::VectorXd& d, const std::vector<const Eigen::VectorXd*>& d_hat, const std::string& source);

  std::size_t samples() const { return samples_; }
  double first_t() const { return first_t_; }  ///< of sample 0 (0 before any)
  double last_t() const { return last_t_; }    ///< of the last sample added (0 before any)

  /// The figures over the samples added so far. Throws std::invalid_argument if there are none.
  Metrics metrics() const;

 private:
  /// Peak |s_i| over the window and over the run, and the sum of s_i² over the window, per component i.
  struct Signal {
    std::vector<SignalFigures> figures;
    std::vector<double> sum_sq;
    std::size_t count = 0;  ///< samples in the window
    void add(double t, const Eigen::VectorXd& s, double from);
    std::vector<SignalFigures> result() const;
  };
  /// A sample kept for the window before a later switch.
  struct Past {
    double t = 0.0;
    Eigen::VectorXd x, u;
    bool has_du = false;  ///< not sample 0
    double du = 0.0;      ///< |u_k − u_{k−1}|
  };
  /// Sample (t, x, u, du) into the windows of switch f: before [f.t − switch_window, f.t) or after [f.t, f.t + switch_window].
  void into_switch(SwitchFigures& f, double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, bool has_du, double du) const;
  Past& push_past();

  double duration_, window_start_, estimate_window_start_, switch_window_;
  std::vector<std::string> observers_;
  bool switches_on_;
  std::size_t samples_ = 0;
  double first_t_ = 0.0, last_t_ = 0.0;
  Signal states_, inputs_;
  std::vector<double> worst_;        ///< per observer: max |d − d̂| over its rows in the estimate window
  std::vector<std::size_t> rows_;    ///< per observer: those rows
  std::vector<SwitchFigures> found_;  ///< the switches, in order
  std::size_t first_open_ = 0;        ///< found_[first_open_..]: windows after the switch not yet over
  Eigen::VectorXd previous_u_;
  std::string previous_owner_;
  std::vector<Past> past_;  ///< a ring: past_[(past_head_ + i) % past_.size()], i < past_count_, oldest first
  std::size_t past_head_ = 0, past_count_ = 0;
};

/// The metrics as pretty JSON (stable key order, shortest round-trip numbers).
std::string metrics_json(const Metrics& metrics, const std::string& scenario_name);

}  // namespace dobcsim::record
