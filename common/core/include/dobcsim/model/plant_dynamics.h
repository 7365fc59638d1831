#pragma once
// The equations of the plant that runs (the plant SDK, sdk/plant.h): a continuous-time system
//
//   ẋ = f(t, x, u, d),   y = h(t, x, d)
//
// x ∈ Rⁿ state, u ∈ Rᵐ control (held over each sample interval), d ∈ Rᵐ disturbance (continuous inside the
// interval, d = V w(t) from the exosystem segment), y ∈ Rᵖ output. The framework integrates it (sim::PlantStepper,
// CVODE) with the exact zero-order hold of u and the exact exosystem. Implementations are const and pure: no
// state, no I/O, no clocks (they are evaluated many times per step, at times CVODE chooses).
//
// The built-in plant is model (1) of the paper (LinearPlantDynamics: ẋ = A0 x + F01 f01(x, t) + B0 (u + d),
// y = C0 x + F02 f02(x, t) + D0 d). A plant of one's own keeps the scenario's `plant:` matrices as the nominal model
// the observers and designs use, and runs its own f and h.
#include "dobcsim/model/plant_model.h"

#include <Eigen/Core>

#include <stdexcept>
#include <string>

namespace dobcsim::model {

class PlantDynamics {
 public:
  virtual ~PlantDynamics() = default;
  virtual Eigen::Index states() const = 0;   ///< n
  virtual Eigen::Index inputs() const = 0;   ///< m (u and d)
  virtual Eigen::Index outputs() const = 0;  ///< p
  /// xdot = f(t, x, u, d). Sizes are checked once by the framework, not here (hot path).
  virtual void derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                          const Eigen::Ref<const Eigen::VectorXd>& d, Eigen::Ref<Eigen::VectorXd> xdot) const = 0;
  /// y = h(t, x, d).
  virtual Eigen::VectorXd output(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const Eigen::Ref<const Eigen::VectorXd>& d) const = 0;
  /// y = h(t, x, d) into y (size p). The plant service calls this once per step; the default calls output().
  /// Override it too to keep the real-time step path free of heap allocations (as LinearPlantDynamics does).
  virtual void output_into(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& d,
                           Eigen::Ref<Eigen::VectorXd> y) const {
    const Eigen::VectorXd v = output(t, x, d);
    if (v.size() != y.size()) {  // y is sized p by the caller: a plant whose output() disagrees with outputs()
      throw std::invalid_argument("the plant's output y has " + std::to_string(v.size()) + " entries, its outputs() says " +
                                  std::to_string(y.size()));
    }
    y = v;
  }
};

/// Model (1) as PlantDynamics.
class LinearPlantDynamics final : public PlantDynamics {
 public:
  /// Throws std::invalid_argument as PlantModel::validate does.
  explicit LinearPlantDynamics(PlantModel model) : model_(std::move(model)) { model_.validate(); }
  const PlantModel& model() const { return model_; }
  Eigen::Index states() const override { return model_.states(); }
  Eigen::Index inputs() const override { return model_.inputs(); }
  Eigen::Index outputs() const override { return model_.outputs(); }
  void derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                  const Eigen::Ref<const Eigen::VectorXd>& d, Eigen::Ref<Eigen::VectorXd> xdot) const override {
    model_.derivative(t, x, u, d, xdot);
  }
  Eigen::VectorXd output(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& d) const override {
    return model_.output(t, x, d);
  }
  void output_into(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& d,
                   Eigen::Ref<Eigen::VectorXd> y) const override {
    model_.output(t, x, d, y);
  }

 private:
  PlantModel model_;
};

}  // namespace dobcsim::model
