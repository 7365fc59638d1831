// dobcsim-design: gains from the paper's LMIs, and certificates for given gains.
//   For every controller and observer of a scenario: a `design:` entry is designed when the scenario loads
//   (LMI (16), (17) or (12)); a given K or L is verified against its LMI; a robust controller's Riccati solution
//   is reported with the solvable range of ε. --redesign designs every gain anew. The result is written as a
//   gains file that scenarios can include, with the certificates.
// Exit: 0 every certificate holds; 1 a given gain fails its LMI; 2 bad input or an infeasible design.
#include "dobcsim/util/exit_codes.h"
#include "dobcsim/config/readers.h"
#include "dobcsim/config/scenario.h"
#include "dobcsim/design/dobc_design.h"
#include "dobcsim/record/atomic_file.h"

#include <CLI/CLI.hpp>

#include <cmath>

#include <Eigen/Core>

#include <cstdio>
#include <sstream>
#include <iostream>

using namespace dobcsim;

namespace {
std::string eigs(const Eigen::VectorXcd& e) {
  std::string out;
  char buf[64];
  for (Eigen::Index i = 0; i < e.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.4g%+.4gj", i ? ", " : "", e[i].real(), e[i].imag());
    out += buf;
  }
  return out;
}

void print(const std::string& who, const config::DesignedGain& d, const Eigen::MatrixXd& gain) {
  const auto& c = d.certificate;
  std::printf("%s — LMI %s, %s: %s\n", who.c_str(), c.lmi.c_str(), d.verified_only ? "given gain verified" : "designed",
              c.holds ? (c.certified() ? "HOLDS, certified" : "HOLDS, NOT CERTIFIED") : "DOES NOT HOLD");
  std::printf("  %s\n", c.message.c_str());
  if (c.holds && !c.certified()) std::printf("  not certified: %s\n", c.not_certified_because().c_str());
  std::printf("  α = %g, margin = %.4g, λ = %.4g, gain bound = %.4g, solver: %s (CSDP code %d)\n", d.options.alpha, c.margin,
              c.lambda, c.bound, design::to_string(c.status).c_str(), c.solver_code);
  std::printf("  eigenvalues: %s (decay rate %.4g)\n", eigs(c.eigenvalues).c_str(), c.decay_rate);
  std::cout << "  gain:\n" << gain.format(Eigen::IOFormat(6, 0, ", ", "\n", "    [", "]")) << "\n";
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dobcsim-design: synthesise K and L from the LMIs of Guo & Chen (2002) — (16)/(11) for K, (17) for the "
               "disturbance observer, (12) for the full-order observer — or verify given gains; writes a gains file"};
  std::string scenario_file, out_file;
  std::vector<std::string> include_dirs;
  bool redesign = false;
  double alpha_k = -1, alpha_l = -1;
  app.add_option("scenario", scenario_file, "Scenario file")->required()->check(CLI::ExistingFile);
  app.add_option("--include-path", include_dirs, config::kIncludePathHelp)->type_name("DIR");
  app.add_option("-o,--out", out_file, "Write the gains and certificates to this YAML file (includable by scenarios)");
  app.add_flag("--redesign", redesign, "Design every K and L anew instead of verifying given ones");
  // α [1/s]: the closed loop's eigenvalues are to the left of −α. A finite number ≥ 0 (NaN and ∞ are refused; CLI's
  // own range check lets NaN through and prints DBL_MAX in full).
  const CLI::Validator decay_rate(
      [](std::string& text) -> std::string {
        double v = 0.0;
        if (!config::parse_number(text, v) || !std::isfinite(v) || v < 0.0 || v > 1e6) {
          return "'" + text + "' is not a decay rate: expected a finite number α with 0 ≤ α ≤ 1e6 [1/s]";
        }
        return {};
      },
      "0 ≤ α ≤ 1e6 [1/s]");
  app.add_option("--alpha-k", alpha_k, "Decay rate α [1/s] for designing K (default: the scenario's, else 1)")->check(decay_rate);
  app.add_option("--alpha-l", alpha_l, "Decay rate α [1/s] for designing L (default: the scenario's, else 1)")->check(decay_rate);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;  // bad arguments: exit 2, as for a bad scenario
  }

  config::Scenario s;
  try {
    s = config::load_scenario(scenario_file, config::IncludePath::standard(include_dirs));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dobcsim-design: %s\n", e.what());
    return kExitBadInput;
  }
  const auto& plant = s.plant.model;
  const auto& W = s.disturbance.W;
  const auto& Vd = s.disturbance.V;
  bool all_hold = true;
  try {
    for (auto& o : s.observers) {
      if (o.kind == config::ObserverKind::Component) continue;  // a user's observer designs its own gains
      const bool full = o.kind == config::ObserverKind::FullOrder;
      if (redesign || alpha_l >= 0) {
        config::DesignedGain d;
        d.options = o.designed ? o.designed->options : design::DesignOptions{};
        d.options.alpha = alpha_l >= 0 ? alpha_l : (o.designed ? o.designed->options.alpha : 1.0);
        auto g = full ? design::design_full_order_observer(plant, W, Vd, d.options) : design::design_disturbance_observer(plant, W, Vd, d.options);
        o.values.set("L", g.gain);
        d.certificate = g.certificate;
        o.designed = d;
      } else if (!o.designed) {
        config::DesignedGain d;
        d.verified_only = true;
        d.certificate = full ? design::verify_full_order_observer(plant, W, Vd, o.L()) : design::verify_disturbance_observer(plant, W, Vd, o.L());
        o.designed = d;
      }
      all_hold = all_hold && o.designed->certificate.holds;
      print("observer '" + o.name + "'", *o.designed, o.L());
    }
    for (auto& c : s.controllers) {
      if (c.law == config::ControllerLaw::Fmu) {
        std::printf("controller '%s' — an FMU (law: fmu): its gains are the FMU's, nothing to verify here\n", c.name.c_str());
        continue;
      }
      if (c.law == config::ControllerLaw::Component) {
        std::printf("controller '%s' — component '%s': its own parameters, nothing to verify here\n", c.name.c_str(),
                    c.component.c_str());
        continue;
      }
      if (c.law == config::ControllerLaw::Robust) {
        const auto& r = *c.robust_result;
        const auto range = control::petersen_hollot_epsilon_range(plant.A0, plant.B0, c.robust_design());
        std::printf("controller '%s' — Petersen–Hollot Riccati equation, ε = %g: P > 0 (λ_min %.4g), residual %.3g\n",
                    c.name.c_str(), r.epsilon, r.min_eigenvalue_P, r.relative_residual);
        std::printf("  eigenvalues of A0 + B0 K_r: %s\n  solvable for %.6g ≤ ε < %.6g\n", eigs(r.closed_loop_eigenvalues).c_str(),
                    range.lo, range.hi);
        std::cout << "  gain:\n" << c.K().format(Eigen::IOFormat(6, 0, ", ", "\n", "    [", "]")) << "\n";
        continue;
      }
      if (redesign || alpha_k >= 0) {
        config::DesignedGain d;
        d.options = c.designed ? c.designed->options : design::DesignOptions{};
        d.options.alpha = alpha_k >= 0 ? alpha_k : (c.designed ? c.designed->options.alpha : 1.0);
        auto g = design::design_state_feedback(plant, d.options);
        c.values.set("K", g.gain);
        d.certificate = g.certificate;
        c.designed = d;
      } else if (!c.designed) {
        config::DesignedGain d;
        d.verified_only = true;
        d.certificate = design::verify_state_feedback(plant, c.K());
        c.designed = d;
      }
      all_hold = all_hold && c.designed->certificate.holds;
      print("controller '" + c.name + "'", *c.designed, c.K());
    }
  } catch (const design::DesignError& e) {
    std::fprintf(stderr, "dobcsim-design: %s\n", e.what());
    return kExitBadInput;
  }
  if (!out_file.empty()) {
    std::ostringstream out;
    config::write_gains(s, out);
    try {
      record::write_file_atomic(out_file, out.str());
    } catch (const record::FileWriteError& e) {
      std::fprintf(stderr, "dobcsim-design: %s\n", e.what());
      return kExitBadInput;
    }
    std::printf("gains written to %s\n", out_file.c_str());
  }
  return all_hold ? 0 : 1;
}
