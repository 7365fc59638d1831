#include "dobcsim/sim/integrator.h"

#include "dobcsim/sim/cvode_integrator.h"
#include "dobcsim/sim/erk_integrator.h"

namespace dobcsim::sim {

std::unique_ptr<Integrator> make_integrator(Eigen::Index dimension, Integrator::Rhs rhs, IntegratorOptions options) {
  if (options.method == IntegrationMethod::Dopri5) return std::make_unique<ErkIntegrator>(dimension, std::move(rhs), options);
  return std::make_unique<CvodeIntegrator>(dimension, std::move(rhs), options);
}

}  // namespace dobcsim::sim
