#pragma once
// The figures a run is judged by, computed from the samples of a recording (the same function serves the
// distributed run, the in-process run and the continuous-time reference, so they are compared like for like).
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
  std::uint64_t sent = 0, delivered = 0, lost = 0, late = 0;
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

/// Throws std::invalid_argument if the recording is empty or its vectors have different lengths.
Metrics compute_metrics(const Recording& recording, double duration, double window_start, double estimate_window,
                        double switch_window = 2.0);

/// The metrics as pretty JSON (stable key order, shortest round-trip numbers).
std::string metrics_json(const Metrics& metrics, const std::string& scenario_name);

}  // namespace dobcsim::record
