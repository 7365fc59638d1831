// The paper's observers on the observer SDK (sdk/observer.h), the same interface a user's observer implements.
#include "dobcsim/config/builtin_params.h"
#include "dobcsim/estimation/disturbance_observer.h"
#include "dobcsim/estimation/full_order_observer.h"
#include "dobcsim/sdk/observer.h"

#include "registry.h"

#include <stdexcept>

namespace dobcsim::sdk {

LoopSizes ObserverContext::sizes() const { return config::loop_sizes(scenario); }

std::unique_ptr<Observer> make_observer(const std::vector<ObserverComponent>& components, const config::Scenario& scenario,
                                        const config::ObserverSettings& settings) {
  return detail::make_from_registry(
      components, settings.kind_name(), "observer '" + settings.name + "'", "observers." + settings.name, settings.params,
      settings.where, [&](const Params& p) { return ObserverContext{scenario, settings, p}; }, "observer",
      settings.kind == config::ObserverKind::Component ? nullptr : &settings.values);
}

namespace {

// Section 4, (13): v_k from v_{k−1} with x_{k−1}, f01(x_{k−1}, t_{k−1}) and u_{k−1} held over [t_{k−1}, t_k);
// ŵ_k = v_k − L x_k, d̂_k = V ŵ_k, and x̂_k = x_k (measured). Its parameters (L, w_hat0, discretization) are
// declared in config::observer_schema and read as a user observer reads its own.
class PaperDisturbanceObserver final : public Observer {
 public:
  PaperDisturbanceObserver(const config::Scenario& s, const Params& p)
      : dob_(s.plant.model, s.disturbance.W, s.disturbance.V, p.matrix("L"), s.time.step,
             p.string("discretization") == "zoh" ? estimation::Discretization::ZeroOrderHold
                                                 : estimation::Discretization::ForwardEuler),
        w_hat0_(p.vector("w_hat0")) {}

  EstimateValue initial() const override {
    return {dob_.d_hat(w_hat0_), w_hat0_, Eigen::VectorXd::Zero(dob_.L().cols())};
  }
  EstimateValue update(const ObserverInput& in) override {
    EstimateValue out;
    update_into(in, out);
    return out;
  }
  void update_into(const ObserverInput& in, EstimateValue& out) override {
    if (v_.size() == 0) {
      v_ = dob_.initial_v(in.x, w_hat0_);
    } else {
      dob_.next_v(t_, v_, x_, in.u_previous, v_next_);
      v_.swap(v_next_);  // swaps the buffers, no copy
    }
    t_ = in.t;
    x_ = in.x;
    w_ = v_;
    w_.noalias() -= dob_.L() * in.x;  // ŵ_k = v_k − L x_k (a product inside a sum would make a temporary)
    out.d_hat.resize(dob_.V().rows());
    out.d_hat.noalias() = dob_.V() * w_;  // d̂_k = V ŵ_k
    out.w_hat = w_;
    out.x_hat = in.x;
  }
  std::optional<EstimateValue> predict(std::uint64_t, double t) override {
    w_ = dob_.predict_w(w_);  // ŵ_k = e^{Wh} ŵ_{k−1}
    v_ = w_ + dob_.L() * x_;  // v_k consistent with ŵ_k = v_k − L x for the held x
    t_ = t;
    return EstimateValue{dob_.d_hat(w_), w_, x_};
  }

 private:
  estimation::DisturbanceObserver dob_;
  Eigen::VectorXd w_hat0_;
  Eigen::VectorXd v_, x_, w_;  // v_{k−1}, x_{k−1}, ŵ_{k−1}
  Eigen::VectorXd v_next_;     // scratch: v_k while it is computed
  double t_ = 0.0;             // t_{k−1}
};

// Section 3, (4): ẑ = [x̂; ŵ] from y; ẑ_k from ẑ_{k−1} with u_{k−1} and y_{k−1} held over [t_{k−1}, t_k).
// Its parameters (L, w_hat0, x_hat0): config::observer_schema.
class PaperFullOrderObserver final : public Observer {
 public:
  PaperFullOrderObserver(const config::Scenario& s, const Params& p)
      : fo_(s.plant.model, s.disturbance.W, s.disturbance.V, p.matrix("L"), s.time.step),
        x_hat0_(p.vector("x_hat0")),
        w_hat0_(p.vector("w_hat0")) {}

  EstimateValue initial() const override {
    return {fo_.d_hat(fo_.initial_z(x_hat0_, w_hat0_)), w_hat0_, x_hat0_};
  }
  EstimateValue update(const ObserverInput& in) override {
    EstimateValue out;
    update_into(in, out);
    return out;
  }
  void update_into(const ObserverInput& in, EstimateValue& out) override {
    if (z_.size() == 0) {
      z_ = fo_.initial_z(x_hat0_, w_hat0_);
    } else {
      fo_.next_z(t_, z_, in.u_previous, y_, z_next_);
      z_.swap(z_next_);
    }
    t_ = in.t;
    y_ = in.y;
    u_ = in.u_previous;
    const auto n = fo_.states();
    out.x_hat = z_.head(n);
    out.w_hat = z_.tail(z_.size() - n);
    out.d_hat.resize(fo_.V().rows());
    out.d_hat.noalias() = fo_.V() * out.w_hat;  // d̂ = V ŵ
  }
  std::optional<EstimateValue> predict(std::uint64_t, double t) override {
    z_ = fo_.predict_z(t_, z_, u_);
    t_ = t;
    return value();
  }

 private:
  EstimateValue value() const { return {fo_.d_hat(z_), fo_.w_hat(z_), fo_.x_hat(z_)}; }
  estimation::FullOrderObserver fo_;
  Eigen::VectorXd x_hat0_, w_hat0_;
  Eigen::VectorXd z_, y_, u_;  // ẑ_{k−1}, y_{k−1}, u_{k−2} (the input held before the last sample)
  Eigen::VectorXd z_next_;     // scratch: ẑ_k while it is computed
  double t_ = 0.0;
};

ObserverComponent builtin(std::string name, std::string description, bool full) {
  return {std::move(name), std::move(description),
          config::observer_schema(full ? config::ObserverKind::FullOrder : config::ObserverKind::Disturbance),
          [full](const ObserverContext& c) -> std::unique_ptr<Observer> {
            if (full) return std::make_unique<PaperFullOrderObserver>(c.scenario, c.params);
            return std::make_unique<PaperDisturbanceObserver>(c.scenario, c.params);
          }};
}
}  // namespace

std::vector<ObserverComponent> builtin_observers() {
  return {builtin("disturbance", "Section 4 disturbance observer (13), full state measured, sampled exactly", false),
          builtin("full_order", "Section 3 full-order observer (4) of x and w from y, sampled exactly", true)};
}

}  // namespace dobcsim::sdk
