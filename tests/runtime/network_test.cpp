// Network links in the loop (scenario `network:`), in-process, against closed forms: the sampled-data loop with an
// actuation delay (the two-matrix ZOH formula, and the augmented loop of one whole step), a lossy sensor link
// against the receiver's rule applied to the link's own realisation, the observer's open-loop prediction, the
// late disturbance, and reproducibility by seed.
#include "dobcsim/estimation/disturbance_observer.h"
#include "dobcsim/net/link.h"
#include "test_support.h"

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include <gtest/gtest.h>

#include <complex>

namespace dobcsim {
namespace {
using testing::column;
using testing::read_csv;

// ẋ = A x + B u, a double integrator with a lightly damped pole pair under state feedback u = K x, h = 0.05 s.
constexpr double kH = 0.05;
const char* kLinear = R"(
name: net-linear
time: {step: 0.05, duration: 4}
plant:
  A0: [[0, 1], [0, 0]]
  B0: [[0], [1]]
  C0: {identity: 2}
  x0: [1, 0]
  integrator: {method: bdf, rtol: 1.0e-13, atol: 1.0e-15}
disturbance: {W: [[0]], V: [[0]], w0: [0]}
controllers:
  sf: {law: state_feedback, K: [[-40, -9]]}
)";

config::Scenario scenario(const std::string& text, const std::string& network) {
  return config::parse_scenario(config::ConfigNode::parse(text + network, "test.yaml"), "test.yaml");
}

Eigen::MatrixXd A() { return (Eigen::MatrixXd(2, 2) << 0, 1, 0, 0).finished(); }
Eigen::MatrixXd B() { return (Eigen::MatrixXd(2, 1) << 0, 1).finished(); }
Eigen::MatrixXd K() { return (Eigen::MatrixXd(1, 2) << -40, -9).finished(); }
// A stiffer gain: stable without delay, unstable with one step of it.
const Eigen::MatrixXd kStiff = (Eigen::MatrixXd(1, 2) << -160, -20).finished();
std::string with_stiff_gain(std::string text) { return text.replace(text.find("[[-40, -9]]"), 11, "[[-160, -20]]"); }
// Γ(τ) = ∫₀^τ e^{As} ds B, from exp([[A, B], [0, 0]] τ) (Van Loan).
Eigen::MatrixXd gamma(double tau) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(3, 3);
  M.topLeftCorner(2, 2) = A();
  M.topRightCorner(2, 1) = B();
  return (M * tau).exp().topRightCorner(2, 1);
}
Eigen::MatrixXd phi(double tau) { return (A() * tau).exp(); }

std::vector<Eigen::VectorXd> recorded_x(const std::filesystem::path& out) {
  std::vector<std::string> header;
  const auto rows = read_csv(out / "recording.csv", &header);
  const auto c1 = column(header, "x1"), c2 = column(header, "x2");
  std::vector<Eigen::VectorXd> x;
  for (const auto& r : rows) x.push_back((Eigen::VectorXd(2) << r[c1], r[c2]).finished());
  return x;
}

// u_k = K x_k takes effect at t_k + τ, 0 < τ < h:  x_{k+1} = Φ x_k + e^{A(h−τ)} Γ(τ) u_{k−1} + Γ(h−τ) u_k.
TEST(Network, ASubStepActuationDelayMatchesTheExactDelayedZeroOrderHold) {
  for (const double tau : {0.3 * kH, 0.77 * kH, 1.4 * kH}) {
    const auto s = scenario(kLinear, "network: {links: {controller->plant: {delay: " + std::to_string(tau) + "}}}\n");
    const auto out = testing::fresh_dir("net-zoh");
    const auto result = testing::run_in_process(s, out);
    ASSERT_EQ(result.exit_code, 0) << result.verdict;
    const auto x = recorded_x(out);
    // τ = n h + θ: u_k acts from t_{k+n} + θ.
    const int n = static_cast<int>(std::floor(tau / kH));
    const double theta = tau - n * kH;
    const Eigen::MatrixXd G1 = phi(kH - theta) * gamma(theta), G0 = gamma(kH - theta);
    std::vector<Eigen::VectorXd> xs{s.plant.x0};
    std::vector<double> u;  // u_k = K x_k
    auto u_at = [&](int j) { return j < 0 ? 0.0 : u[static_cast<std::size_t>(j)]; };
    for (std::size_t k = 0; k + 1 < x.size(); ++k) {
      u.push_back((K() * xs[k])(0));
      const int ki = static_cast<int>(k);
      xs.push_back(phi(kH) * xs[k] + G1 * u_at(ki - n - 1) + G0 * u_at(ki - n));
    }
    double worst = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k) worst = std::max(worst, (x[k] - xs[k]).cwiseAbs().maxCoeff());
    EXPECT_LT(worst, 1e-9) << "τ = " << tau;
  }
}

// τ = h: z_{k+1} = [[Φ, Γ(h)], [K, 0]] z_k with z_k = [x_k; u_{k−1}]. The gain that is stable without the delay is
// unstable with it, and the recording grows at the augmented loop's spectral radius.
TEST(Network, OneWholeStepOfActuationDelayGivesTheAugmentedLoop) {
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(3, 3);
  aug.topLeftCorner(2, 2) = phi(kH);
  aug.topRightCorner(2, 1) = gamma(kH);
  aug.bottomLeftCorner(1, 2) = kStiff;
  const double rho_delayed = aug.eigenvalues().cwiseAbs().maxCoeff();
  const double rho_nominal = (phi(kH) + gamma(kH) * kStiff).eigenvalues().cwiseAbs().maxCoeff();
  ASSERT_LT(rho_nominal, 1.0);
  ASSERT_GT(rho_delayed, 1.0);

  const auto s = scenario(with_stiff_gain(kLinear), "network: {links: {controller->plant: {delay: 0.05}}}\n"
                                                    "run: {divergence_limit: 1.0e12}\n");  // it grows, as it should
  const auto out = testing::fresh_dir("net-aug");
  const auto result = testing::run_in_process(s, out);
  ASSERT_EQ(result.exit_code, 0) << result.verdict;
  const auto x = recorded_x(out);
  Eigen::VectorXd z(3);
  z << s.plant.x0, 0.0;
  double worst = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    worst = std::max(worst, (x[k] - z.head(2)).cwiseAbs().maxCoeff() / std::max(1.0, z.norm()));
    z = aug * z;
  }
  EXPECT_LT(worst, 1e-9);
  // Growth per step of the envelope (the largest |x1| of 20 steps), 40 steps apart: the dominant eigenvalue's modulus.
  auto envelope = [&](std::size_t from) {
    double m = 0.0;
    for (std::size_t k = from; k < from + 20; ++k) m = std::max(m, std::abs(x[k][0]));
    return m;
  };
  const double rate = std::pow(envelope(x.size() - 20) / envelope(x.size() - 60), 1.0 / 40.0);
  EXPECT_NEAR(rate, rho_delayed, 0.02 * rho_delayed);
}

// The delay margin of the paper's DOBC gain on the A4D, from the loop L(jω) = −K (jωI − A0)⁻¹ B0 (crossover
// ω_c, phase margin φ_m, margin φ_m/ω_c ≈ 11.35 ms; the ZOH adds about h/2): the loop with the actuator link
// 1 ms short of it runs, 1 ms beyond it diverges and the run says so.
TEST(Network, TheA4dLoopDivergesBeyondTheDelayMarginOfItsGain) {
  const auto base = testing::with_duration(config::load_scenario(testing::a4d("dobc.yaml")), 3.0);
  const auto& m = base.plant.model;
  const Eigen::MatrixXd& Kd = base.controller("dobc").K();
  using C = std::complex<double>;
  double margin = 0.0, previous = 0.0;
  for (double lw = -1.0; lw < 4.0; lw += 1e-4) {
    const double w = std::pow(10.0, lw);
    const Eigen::MatrixXcd M = C(0, w) * Eigen::MatrixXcd::Identity(4, 4) - m.A0.cast<C>();
    const C L = -(Kd.cast<C>() * M.partialPivLu().solve(m.B0.cast<C>()))(0, 0);
    if (previous > 1.0 && std::abs(L) <= 1.0) margin = (M_PI + std::arg(L)) / w;  // φ_m = π + ∠L(jω_c)
    previous = std::abs(L);
  }
  ASSERT_NEAR(margin, 0.01135, 0.0001);
  auto run = [&](double tau, const std::string& tag) {
    auto s = base;
    net::LinkSpec spec;
    spec.delay.a = tau;
    s.network.links = {{net::LinkKind::ControllerToPlant, spec}};
    return testing::run_in_process(s, testing::fresh_dir(tag));
  };
  const double effective = margin - base.time.step / 2;
  const auto inside = run(effective - 0.001, "net-margin-in");
  EXPECT_EQ(inside.exit_code, 0) << inside.verdict;
  const auto beyond = run(effective + 0.001, "net-margin-out");
  EXPECT_EQ(beyond.exit_code, kExitFailed);
  EXPECT_NE(beyond.verdict.find("the loop diverged"), std::string::npos) << beyond.verdict;
  EXPECT_NE(beyond.verdict.find("run.divergence_limit"), std::string::npos) << beyond.verdict;
}

// A lossy, jittered sensor link: the law gets the newest sample that has arrived (zero-order hold at the
// receiver). Independently: the same link model, the rule j + ⌈τ_j/h⌉ ≤ k, and the exact ZOH plant.
TEST(Network, ALossySensorLinkFeedsTheLawTheNewestArrivedSample) {
  const auto s = scenario(kLinear, "network: {seed: 9, links: {plant->controller: {delay: {uniform: [0, 0.12]}, loss: 0.2}}}\n");
  const auto out = testing::fresh_dir("net-sensor");
  ASSERT_EQ(testing::run_in_process(s, out).exit_code, 0);
  const auto x = recorded_x(out);
  net::LinkModel link(*s.network.find(net::LinkKind::PlantToController), s.network.seed, "plant->sf");
  std::vector<net::Fate> fates;
  std::vector<Eigen::VectorXd> xs{s.plant.x0};
  std::optional<std::size_t> used;
  std::size_t holds = 0;
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    fates.push_back(link.fate(k));
    for (std::size_t j = used ? *used + 1 : 0; j <= k; ++j) {
      if (!fates[j].lost && j + static_cast<std::size_t>(std::ceil(fates[j].delay / kH - 1e-9)) <= k) used = j;
    }
    holds += !used || *used != k;
    const double u = used ? (K() * xs[*used])(0) : 0.0;
    xs.push_back(phi(kH) * xs[k] + gamma(kH) * u);
  }
  EXPECT_GT(holds, 20u);  // the link did something
  double worst = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) worst = std::max(worst, (x[k] - xs[k]).cwiseAbs().maxCoeff());
  EXPECT_LT(worst, 1e-9);
  // What the network did is reported from the same realisation.
  const auto metrics = testing::slurp(out / "metrics.json");
  EXPECT_NE(metrics.find("\"plant->sf\""), std::string::npos);
  std::vector<std::string> header;
  const auto net_rows = read_csv(out / "network.csv", &header);
  ASSERT_EQ(net_rows.size(), x.size());
  const auto c = column(header, "plant->sf");
  for (std::size_t k = 0; k < fates.size(); ++k) {
    ASSERT_EQ(std::isnan(net_rows[k][c]), fates[k].lost) << k;
    if (!fates[k].lost) {
      ASSERT_EQ(net_rows[k][c], fates[k].delay);
    }
  }
}

TEST(Network, TheSameSeedGivesTheSameRecordingAndAnotherSeedAnother) {
  const auto base = testing::with_duration(config::load_scenario(testing::a4d("dobc.yaml")), 2.0);
  auto with_seed = [&](std::uint64_t seed) {
    auto s = base;
    s.network.seed = seed;
    net::LinkSpec spec;
    spec.delay.kind = net::DelayModel::Kind::Uniform;
    spec.delay.b = 0.004;
    spec.loss = {net::LossModel::Kind::Bernoulli, 0.1};
    s.network.links = {{net::LinkKind::ObserverToController, spec}};
    return s;
  };
  const auto a = testing::fresh_dir("net-a"), b = testing::fresh_dir("net-b"), c = testing::fresh_dir("net-c");
  ASSERT_EQ(testing::run_in_process(with_seed(1), a).exit_code, 0);
  ASSERT_EQ(testing::run_in_process(with_seed(1), b).exit_code, 0);
  ASSERT_EQ(testing::run_in_process(with_seed(2), c).exit_code, 0);
  EXPECT_EQ(testing::slurp(a / "recording.csv"), testing::slurp(b / "recording.csv"));
  EXPECT_EQ(testing::slurp(a / "network.csv"), testing::slurp(b / "network.csv"));
  EXPECT_NE(testing::slurp(a / "recording.csv"), testing::slurp(c / "recording.csv"));
  // Without a network section nothing of it appears; with every link modelled but perfect (delay 0, loss 0), the
  // recording is the same bytes.
  const auto plain = testing::fresh_dir("net-plain"), zero = testing::fresh_dir("net-zero");
  ASSERT_EQ(testing::run_in_process(base, plain).exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(plain / "network.csv"));
  EXPECT_EQ(testing::slurp(plain / "metrics.json").find("network"), std::string::npos);
  auto perfect = base;
  for (const auto kind : net::kLinkKinds) perfect.network.links.emplace_back(kind, net::LinkSpec{});
  ASSERT_EQ(testing::run_in_process(perfect, zero).exit_code, 0);
  EXPECT_EQ(testing::slurp(plain / "recording.csv"), testing::slurp(zero / "recording.csv"));
}

// A4D's disturbance observer with its sensor link losing bursts: on a step when nothing new arrived, predict
// propagates ŵ_k = e^{Wh} ŵ_{k−1} (so d̂ follows the harmonic model), hold repeats the update on the old sample.
TEST(Network, AnObserverPredictsOpenLoopWhenItsSampleIsMissing) {
  auto run = [&](const char* on_missing, const std::filesystem::path& out) {
    auto s = testing::with_duration(config::load_scenario(testing::a4d("dobc.yaml")), 2.0);
    net::LinkSpec spec;
    spec.loss = {net::LossModel::Kind::GilbertElliott, 0.02, 0.2, 0.0, 1.0};
    spec.on_missing = std::string(on_missing) == "predict" ? net::OnMissing::Predict : net::OnMissing::Hold;
    s.network.links = {{net::LinkKind::PlantToObserver, spec}};
    EXPECT_EQ(testing::run_in_process(s, out).exit_code, 0);
    return s;
  };
  const auto pout = testing::fresh_dir("net-predict"), hout = testing::fresh_dir("net-hold");
  const auto s = run("predict", pout);
  run("hold", hout);
  std::vector<std::string> header;
  const auto rows = read_csv(pout / "recording.csv", &header);
  const auto cw1 = column(header, "dob.what1"), cw2 = column(header, "dob.what2"), cd = column(header, "dob.dhat1");
  net::LinkModel link(*s.network.find(net::LinkKind::PlantToObserver), s.network.seed, "plant->dob");
  const Eigen::MatrixXd step = (s.disturbance.W * s.time.step).exp();
  std::size_t predicted = 0;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    if (!link.fate(k).lost) continue;
    const Eigen::Vector2d before(rows[k - 1][cw1], rows[k - 1][cw2]), now(rows[k][cw1], rows[k][cw2]);
    ASSERT_LT((now - step * before).cwiseAbs().maxCoeff(), 1e-12) << "step " << k;
    ASSERT_NEAR(rows[k][cd], (s.disturbance.V * now)(0), 1e-12);
    ++predicted;
  }
  EXPECT_GT(predicted, 10u);
  EXPECT_NE(testing::slurp(pout / "recording.csv"), testing::slurp(hout / "recording.csv"));
}

// Hold when the second sample is lost: the sample held is sample 0, which carries no u_{−1}; it is held with u = 0
// (v_1 = Φ v_0 + Γ [x_0; 0; f01(x_0, t_0)], ŵ_1 = v_1 − L x_0). Before, the observer multiplied Γ's u column by an
// empty vector (undefined behaviour, a read through a null pointer).
TEST(Network, AnObserverHoldingSampleZeroHoldsItWithNoInput) {
  auto s = testing::with_duration(config::load_scenario(testing::a4d("dobc.yaml")), 0.05);
  net::LinkSpec spec;
  spec.loss = {net::LossModel::Kind::Bernoulli, 0.3};
  spec.on_missing = net::OnMissing::Hold;
  s.network.links = {{net::LinkKind::PlantToObserver, spec}};
  for (s.network.seed = 1; s.network.seed < 1000; ++s.network.seed) {  // a seed that keeps sample 0 and loses 1
    net::LinkModel link(spec, s.network.seed, "plant->dob");
    if (!link.fate(0).lost && link.fate(1).lost) break;
  }
  ASSERT_LT(s.network.seed, 1000u);
  const auto out = testing::fresh_dir("net-hold0");
  ASSERT_EQ(testing::run_in_process(s, out).exit_code, 0);
  std::vector<std::string> header;
  const auto rows = read_csv(out / "recording.csv", &header);
  const auto& o = s.observers.at(0);
  const estimation::DisturbanceObserver dob(s.plant.model, s.disturbance.W, s.disturbance.V, o.L(), s.time.step);
  const Eigen::VectorXd x0 = s.plant.x0;
  const Eigen::VectorXd v1 = dob.next_v(0.0, dob.initial_v(x0, o.values.vector("w_hat0")), x0, Eigen::VectorXd::Zero(1));
  const Eigen::VectorXd w1 = dob.w_hat(v1, x0);
  ASSERT_GT(rows.size(), 2u);
  EXPECT_NEAR(rows[1][column(header, "dob.what1")], w1[0], 1e-12);
  EXPECT_NEAR(rows[1][column(header, "dob.what2")], w1[1], 1e-12);
}

// The disturbance→plant link: with a constant delay τ the plant is subject to d(t − τ) = V e^{W(t − τ)} w₀.
TEST(Network, ALateDisturbanceIsTheExosystemShiftedInTime) {
  auto s = testing::with_duration(config::load_scenario(testing::a4d("dobc.yaml")), 1.0);
  net::LinkSpec spec;
  spec.delay.a = 0.0123;
  s.network.links = {{net::LinkKind::DisturbanceToPlant, spec}};
  const auto out = testing::fresh_dir("net-dist");
  ASSERT_EQ(testing::run_in_process(s, out).exit_code, 0);
  std::vector<std::string> header;
  const auto rows = read_csv(out / "recording.csv", &header);
  const auto cd = column(header, "d1");
  for (std::size_t k = 0; k < rows.size(); k += 37) {
    const double t = s.time.time_of(k) - 0.0123;
    const double expected = (s.disturbance.V * (s.disturbance.W * t).exp() * s.disturbance.w0)(0);
    ASSERT_NEAR(rows[k][cd], expected, 1e-9 * std::max(1.0, std::abs(expected))) << "step " << k;
  }
}

}  // namespace
}  // namespace dobcsim
