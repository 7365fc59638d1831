#include "dobcsim/record/reference.h"

#include "dobcsim/estimation/full_order_observer.h"
#include "dobcsim/sim/cvode_integrator.h"

#include <optional>
#include <stdexcept>

namespace dobcsim::record {

Recording simulate_reference(const config::Scenario& s, const std::string& controller_name, ReferenceOptions options) {
  const auto& c = s.controller(controller_name);
  const auto& m = s.plant.model;
  const auto& W = s.disturbance.W;
  const auto& V = s.disturbance.V;
  const auto n = m.states();
  const auto q = W.rows();
  const auto nobs = static_cast<Eigen::Index>(s.observers.size());
  if (c.law == config::ControllerLaw::Fmu) {
    throw std::invalid_argument("reference: controller '" + c.name + "' is an FMU (law: fmu); the reference simulates the paper's laws only");
  }
  const bool dobc = c.law == config::ControllerLaw::Dobc;
  Eigen::Index used = -1;  // index of the observer the DOBC law uses
  for (Eigen::Index i = 0; i < nobs; ++i) {
    if (s.observers[static_cast<std::size_t>(i)].name == c.observer) used = i;
  }
  if (dobc && used < 0) throw std::invalid_argument("reference: controller '" + c.name + "' has no observer");

  // z = [x; w; s_1; ...; s_nobs]: s_i = v_i (disturbance observer, q) or ẑ_i (full order, n + q)
  std::vector<Eigen::Index> offset, size;
  std::vector<std::optional<estimation::FullOrderObserver>> full;
  Eigen::Index dim = n + q;
  if (!s.plant.component.empty()) {
    throw std::invalid_argument("reference: the plant is a user component (" + s.plant.component +
                                "); the reference simulates model (1) only");
  }
  if (!s.disturbance.component.empty()) {
    throw std::invalid_argument("reference: the disturbance is a user component (" + s.disturbance.component +
                                "); the reference simulates the exosystem (2) only");
  }
  for (const auto& o : s.observers) {
    if (o.kind == config::ObserverKind::Component) {
      throw std::invalid_argument("reference: observer '" + o.name + "' is a user component (" + o.component +
                                  "); the reference simulates the paper's observers only");
    }
    const bool fo = o.kind == config::ObserverKind::FullOrder;
    offset.push_back(dim);
    size.push_back(fo ? n + q : q);
    dim += size.back();
    full.emplace_back(fo ? std::optional(estimation::FullOrderObserver(m, W, V, o.L(), s.time.step)) : std::nullopt);
  }
  const auto oi = [](Eigen::Index i) { return static_cast<std::size_t>(i); };
  // (x̂, d̂) of observer i at z; for the disturbance observer x̂ = x, ŵ = v − L x.
  auto estimate = [&](const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Index i) -> std::pair<Eigen::VectorXd, Eigen::VectorXd> {
    const auto si = z.segment(offset[oi(i)], size[oi(i)]);
    if (full[oi(i)]) return {full[oi(i)]->x_hat(si), full[oi(i)]->d_hat(si)};
    return {z.head(n), V * (si - s.observers[oi(i)].L() * z.head(n))};
  };
  auto control = [&](const Eigen::Ref<const Eigen::VectorXd>& z) -> Eigen::VectorXd {
    if (!dobc) return c.K() * z.head(n);
    const auto [x_hat, d_hat] = estimate(z, used);
    return -d_hat + c.K() * x_hat;  // u = −d̂ + K x̂ (x̂ = x for the disturbance observer)
  };
  sim::CvodeIntegrator integrator(
      dim,
      [&](double t, const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::VectorXd> zdot) {
        const auto x = z.head(n);
        const auto w = z.segment(n, q);
        const Eigen::VectorXd u = control(z);
        const Eigen::VectorXd f = m.f01.empty() ? Eigen::VectorXd::Zero(m.F01.cols()) : m.f01(t, x);
        zdot.head(n) = m.A0 * x + m.F01 * f + m.B0 * (u + V * w);
        zdot.segment(n, q) = W * w;
        for (Eigen::Index i = 0; i < nobs; ++i) {
          const auto si = z.segment(offset[oi(i)], size[oi(i)]);
          if (full[oi(i)]) {
            const Eigen::VectorXd y = m.output(t, x, V * w);
            zdot.segment(offset[oi(i)], size[oi(i)]) = full[oi(i)]->z_dot(t, si, u, y);  // (4)
          } else {
            const auto& L = s.observers[oi(i)].L();
            const Eigen::MatrixXd M = W + L * m.B0 * V;
            zdot.segment(offset[oi(i)], q) = M * (si - L * x) + L * (m.A0 * x + m.B0 * u + m.F01 * f);  // (13)
          }
        }
      },
      sim::IntegratorOptions{sim::IntegrationMethod::Bdf, options.rtol, options.atol, 10000000});

  Eigen::VectorXd z(dim);
  z.head(n) = s.plant.x0;
  z.segment(n, q) = s.disturbance.w0;
  for (Eigen::Index i = 0; i < nobs; ++i) {
    const auto& o = s.observers[oi(i)];
    if (full[oi(i)]) {
      z.segment(offset[oi(i)], size[oi(i)]) = full[oi(i)]->initial_z(o.values.vector("x_hat0"), o.values.vector("w_hat0"));
    } else {
      z.segment(offset[oi(i)], q) = o.values.vector("w_hat0") + o.L() * s.plant.x0;  // ŵ(0) = v(0) − L x(0)
    }
  }
  integrator.reset(0.0, z);

  Recording r;
  for (const auto& o : s.observers) r.d_hat[o.name];
  for (std::uint64_t k = 0; k < s.time.steps; ++k) {
    const double t = s.time.time_of(k);
    if (k > 0) z = integrator.advance_to(t);
    const auto x = z.head(n);
    r.t.push_back(t);
    r.x.emplace_back(x);
    r.u.push_back(control(z));
    r.d.emplace_back(V * z.segment(n, q));
    for (Eigen::Index i = 0; i < nobs; ++i) r.d_hat[s.observers[oi(i)].name].push_back(estimate(z, i).second);
  }
  return r;
}

}  // namespace dobcsim::record
