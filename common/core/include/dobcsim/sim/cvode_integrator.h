#pragma once
// RAII wrapper of SUNDIALS CVODE for ż = g(t, z), z ∈ R^N.
//
// Used for sampled-data integration: reset(t_k, z_k) re-initialises the solver at a sample instant
// (CVodeReInit: the input has jumped, so no history is carried across the discontinuity), and
// advance_to(t_{k+1}) integrates with t_{k+1} as a hard stop time, so the solver never steps past it.
// The RHS must not throw through CVODE: an exception it raises is caught in the C callback, CVODE is told
// to stop (return −1), and the exception is rethrown from advance_to(). A non-finite derivative is an error.
#include <Eigen/Core>

#include <functional>
#include <memory>
#include <string>

namespace dobcsim::sim {

enum class IntegrationMethod { Bdf, Adams };

struct IntegratorOptions {
  IntegrationMethod method = IntegrationMethod::Bdf;  ///< BDF + dense Newton (stiff-safe) or Adams + fixed point
  double rtol = 1e-10;                                ///< relative tolerance
  double atol = 1e-12;                                ///< absolute tolerance (same units as z)
  long max_steps = 100000;                            ///< internal steps allowed per advance_to()
};

class CvodeIntegrator {
 public:
  /// zdot = g(t, z). Both spans have size N. May throw; see the header comment.
  using Rhs = std::function<void(double t, const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::VectorXd> zdot)>;

  CvodeIntegrator(Eigen::Index dimension, Rhs rhs, IntegratorOptions options = {});
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  Eigen::Index dimension() const;
  /// Re-initialise at (t0, z0). Throws std::runtime_error on a CVODE failure or a non-finite z0.
  void reset(double t0, const Eigen::Ref<const Eigen::VectorXd>& z0);
  /// Integrate from the current time to t1 > current time; returns z(t1), a view of the solver's state that is
  /// valid until the next call (no copy: the step path allocates nothing). Throws std::runtime_error with
  /// CVODE's flag name and message on failure, or rethrows the RHS's exception.
  Eigen::Map<const Eigen::VectorXd> advance_to(double t1);
  double time() const;
  /// Total RHS evaluations since construction (for benchmarks).
  long rhs_evaluations() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dobcsim::sim
