#include "dobcsim/sim/plant_stepper.h"

#include "dobcsim/linalg/linalg.h"

#include <stdexcept>

namespace dobcsim::sim {

PlantStepper::PlantStepper(model::PlantModel model, IntegratorOptions options)
    : dynamics_(std::make_shared<model::LinearPlantDynamics>(std::move(model))), options_(options) {}

PlantStepper::PlantStepper(std::shared_ptr<const model::PlantDynamics> dynamics, IntegratorOptions options)
    : dynamics_(std::move(dynamics)), options_(options) {
  if (!dynamics_) throw std::invalid_argument("plant stepper: no plant dynamics");
}

ExosystemSegment delayed(const ExosystemSegment& segment, double tau) {
  if (tau == 0.0) return segment;
  return {segment.W, segment.V, linalg::expm(segment.W * -tau) * segment.w};
}

Eigen::VectorXd PlantStepper::step(double t0, double t1, const Eigen::Ref<const Eigen::VectorXd>& x0,
                                   const Eigen::Ref<const Eigen::VectorXd>& u, const ExosystemSegment& segment) {
  static const std::vector<InputSwitch> none;
  return step(t0, t1, x0, u, none, segment);
}

Eigen::VectorXd PlantStepper::step(double t0, double t1, const Eigen::Ref<const Eigen::VectorXd>& x0,
                                   const Eigen::Ref<const Eigen::VectorXd>& u, const std::vector<InputSwitch>& switches,
                                   const ExosystemSegment& segment) {
  Eigen::VectorXd x = x0;
  advance(t0, t1, x, u, switches, segment);
  return x;
}

void PlantStepper::advance(double t0, double t1, Eigen::Ref<Eigen::VectorXd> x0, const Eigen::Ref<const Eigen::VectorXd>& u,
                           const std::vector<InputSwitch>& switches, const ExosystemSegment& segment) {
  const auto n = dynamics_->states();
  const auto m = dynamics_->inputs();
  const auto q = segment.W.rows();
  if (x0.size() != n) throw std::invalid_argument("plant step: x has the wrong size");
  if (u.size() != m) throw std::invalid_argument("plant step: u has the wrong size");
  if (segment.W.cols() != q || segment.w.size() != q || segment.V.cols() != q || segment.V.rows() != m) {
    throw std::invalid_argument("plant step: the disturbance segment's W, V, w do not fit the plant");
  }
  u_ = u;
  segment_ = segment;
  d_.resize(m);
  if (!integrator_ || integrator_->dimension() != n + q) {
    integrator_ = make_integrator(
        n + q,
        [this, n, q](double t, const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::VectorXd> zdot) {
          const auto x = z.head(n);
          const auto w = z.tail(q);
          // ẋ = f(t, x, u_k, V w);  ẇ = W w   (d_: preallocated, so the right-hand side allocates nothing)
          d_.noalias() = segment_.V * w;
          dynamics_->derivative(t, x, u_, d_, zdot.head(n));
          zdot.tail(q).noalias() = segment_.W * w;
        },
        options_);
  }
  z_.resize(n + q);  // no-op once sized
  z_ << x0, segment.w;
  integrator_->reset(t0, z_);
  for (const auto& sw : switches) {
    if (!(sw.t > integrator_->time() && sw.t < t1) || sw.u.size() != m) {
      throw std::invalid_argument("plant step: an input switch must lie inside the interval, after the previous one, and fit u");
    }
    z_ = integrator_->advance_to(sw.t);
    u_ = sw.u;
    integrator_->reset(sw.t, z_);
  }
  const auto z1 = integrator_->advance_to(t1);
  w_end_ = z1.tail(q);
  x0 = z1.head(n);
}

}  // namespace dobcsim::sim
