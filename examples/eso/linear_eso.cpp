// linear-eso: a linear extended-state observer (Han; Gao's bandwidth parameterisation) as a user observer of dobcsim
// (one class and a three-line main; docs/sdk.md). It knows nothing of the exosystem: it models the disturbance as
// a constant and tracks it within its bandwidth ω₀, where the paper's observer (13) uses the model ẇ = W w.
//
//   Plant ẋ = A0 x + F01 f01(x, t) + B0 (u + d), x measured. Extended state z = [x̂; d̂] ∈ R^{n+m}, ḋ = 0 assumed:
//     ż = Â z + B̂ u + F̂ f01(x, t) + L (x − x̂),   Â = [[A0, B0], [0, 0]],  B̂ = [B0; 0],  F̂ = [F01; 0]
//     L = [L1; L2],  L1 = A0 + 2ω₀ I,  L2 = ω₀² B0⁺   (B0⁺ = (B0ᵀB0)⁻¹B0ᵀ, B0 of full column rank)
//   Error e = [x − x̂; d − d̂]: ė = (Â − L [I 0]) e + [0; ḋ]. Writing x − x̂ = B0 ξ + N η (N ⊥ range B0), each input
//   channel has (ξ, e_d) with characteristic polynomial (s + ω₀)², and η decays as e^{−2ω₀ t}: bandwidth ω₀ [rad/s].
//   A harmonic d of frequency ω is tracked with a lag that shrinks as ω/ω₀ does: the error is not zero, unlike (13).
//
//   Sampled exactly: ξ_k = [x_k; u_k; f01(x_k, t_k)] held over [t_k, t_{k+1}) (zero-order hold), so
//     z_{k+1} = Φ z_k + Γ ξ_k,  [[Φ, Γ], [0, I]] = exp([[Â − L C, [L, B̂, F̂]], [0, 0]] h)  (Van Loan).
//
// Inputs: x_k, u_{k−1}. Outputs: d̂_k = z_k[n:], x̂_k = x_k (the measured state; z's x̂ is only the filter's),
// no ŵ (there is no exosystem model). Parameters (scenario `params:`): omega0 [rad/s, > 0], d_hat0 [m, default 0].
#include "dobcsim/estimation/zoh.h"
#include "dobcsim/sdk/main.h"

#include <Eigen/Dense>

#include <stdexcept>

namespace {
using dobcsim::sdk::EstimateValue;
using dobcsim::sdk::ObserverInput;

class LinearEso final : public dobcsim::sdk::Observer {
 public:
  LinearEso(const dobcsim::model::PlantModel& plant, double omega0, Eigen::VectorXd d_hat0, double h)
      : plant_(plant), n_(plant.states()), m_(plant.inputs()), d_hat0_(std::move(d_hat0)) {
    const Eigen::MatrixXd& B = plant.B0;
    if (Eigen::FullPivLU<Eigen::MatrixXd>(B).rank() < m_) throw std::invalid_argument("linear-eso needs B0 of full column rank");
    const Eigen::MatrixXd B_pinv = (B.transpose() * B).inverse() * B.transpose();
    const Eigen::Index ne = n_ + m_, q1 = plant.F01.cols();
    Eigen::MatrixXd L(ne, n_);
    L << plant.A0 + 2.0 * omega0 * Eigen::MatrixXd::Identity(n_, n_), omega0 * omega0 * B_pinv;
    Eigen::MatrixXd A_hat = Eigen::MatrixXd::Zero(ne, ne);
    A_hat.topLeftCorner(n_, n_) = plant.A0;
    A_hat.topRightCorner(n_, m_) = B;
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(ne, n_ + m_ + q1);  // acts on ξ = [x; u; f01]
    G.leftCols(n_) = L;
    G.block(0, n_, n_, m_) = B;
    if (q1 > 0) G.block(0, n_ + m_, n_, q1) = plant.F01;
    const Eigen::MatrixXd M = A_hat - L * Eigen::MatrixXd::Identity(n_, ne);  // Â − L [I 0]
    auto zoh = dobcsim::estimation::zoh_discretize(M, G, h);
    Phi_ = std::move(zoh.Phi);
    Gamma_ = std::move(zoh.Gamma);
    xi_.resize(n_ + m_ + q1);
  }

  EstimateValue initial() const override { return {d_hat0_, {}, Eigen::VectorXd::Zero(n_)}; }

  EstimateValue update(const ObserverInput& in) override {
    if (z_.size() == 0) {
      z_.resize(n_ + m_);
      z_ << in.x, d_hat0_;  // starts with x̂ = x: only d is unknown
    } else {
      xi_.segment(n_, m_) = in.u_previous;  // u_{k−1}, with x_{k−1} and f01(x_{k−1}, t_{k−1}) already in ξ
      z_ = Phi_ * z_ + Gamma_ * xi_;
    }
    xi_.head(n_) = in.x;
    if (plant_.F01.cols() > 0) xi_.tail(plant_.F01.cols()) = plant_.f01(in.t, in.x);
    return {z_.tail(m_), {}, in.x};
  }

 private:
  dobcsim::model::PlantModel plant_;
  Eigen::Index n_, m_;
  Eigen::VectorXd d_hat0_;
  Eigen::MatrixXd Phi_, Gamma_;
  Eigen::VectorXd z_;   // [x̂_k; d̂_k]
  Eigen::VectorXd xi_;  // [x_{k−1}; u_{k−1}; f01(x_{k−1}, t_{k−1})]
};

dobcsim::sdk::ObserverComponent linear_eso() {
  dobcsim::sdk::ObserverComponent c;
  c.name = "linear-eso";
  c.description = "linear extended-state observer of a constant d, bandwidth-parameterised: poles (s + ω₀)² per input";
  c.schema.number("omega0", "rad/s", "observer bandwidth ω₀", {0.0, 1e5, true})
      .vector("d_hat0", "m", "", "initial estimate d̂(0) (default 0)", false);
  c.make = [](const dobcsim::sdk::ObserverContext& ctx) -> std::unique_ptr<dobcsim::sdk::Observer> {
    const auto m = ctx.scenario.plant.model.inputs();
    Eigen::VectorXd d0 = ctx.params.has("d_hat0") ? ctx.params.vector("d_hat0") : Eigen::VectorXd::Zero(m);
    return std::make_unique<LinearEso>(ctx.scenario.plant.model, ctx.params.number("omega0"), std::move(d0), ctx.scenario.time.step);
  };
  return c;
}
}  // namespace

int main(int argc, char** argv) {
  return dobcsim::sdk::observer_main(argc, argv, {linear_eso()}, "linear-eso: a bandwidth-parameterised linear ESO");
}
