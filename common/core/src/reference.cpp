#include "dobcsim/record/reference.h"

#include "dobcsim/sim/cvode_integrator.h"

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
  const bool dobc = c.law == config::ControllerLaw::Dobc;
  Eigen::Index used = -1;  // index of the observer the DOBC law uses
  for (Eigen::Index i = 0; i < nobs; ++i) {
    if (s.observers[static_cast<std::size_t>(i)].name == c.observer) used = i;
  }
  if (dobc && used < 0) throw std::invalid_argument("reference: controller '" + c.name + "' has no observer");

  // z = [x; w; v_1; ...; v_nobs]
  const auto dim = n + q + nobs * q;
  auto control = [&](const Eigen::Ref<const Eigen::VectorXd>& z) -> Eigen::VectorXd {
    const auto x = z.head(n);
    if (!dobc) return c.K * x;
    const auto& L = s.observers[static_cast<std::size_t>(used)].L;
    const Eigen::VectorXd w_hat = z.segment(n + q + used * q, q) - L * x;  // ŵ = v − L x
    return -V * w_hat + c.K * x;                                          // u = −d̂ + K x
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
          const auto& L = s.observers[static_cast<std::size_t>(i)].L;
          const Eigen::MatrixXd M = W + L * m.B0 * V;
          const auto v = z.segment(n + q + i * q, q);
          zdot.segment(n + q + i * q, q) = M * (v - L * x) + L * (m.A0 * x + m.B0 * u + m.F01 * f);
        }
      },
      sim::IntegratorOptions{sim::IntegrationMethod::Bdf, options.rtol, options.atol, 10000000});

  Eigen::VectorXd z(dim);
  z.head(n) = s.plant.x0;
  z.segment(n, q) = s.disturbance.w0;
  for (Eigen::Index i = 0; i < nobs; ++i) {
    const auto& o = s.observers[static_cast<std::size_t>(i)];
    z.segment(n + q + i * q, q) = o.w_hat0 + o.L * s.plant.x0;  // ŵ(0) = v(0) − L x(0)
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
    for (Eigen::Index i = 0; i < nobs; ++i) {
      const auto& o = s.observers[static_cast<std::size_t>(i)];
      r.d_hat[o.name].emplace_back(V * (z.segment(n + q + i * q, q) - o.L * x));
    }
  }
  return r;
}

}  // namespace dobcsim::record
