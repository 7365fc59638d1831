// A user's disturbance source, built out of tree against the installed package (examples/gust), in the distributed
// loop: its samples follow the exact solution of the gust filter over each interval, driven by unit white noise
// (checked against the closed form, with stated statistical tolerances); its own seeded generator makes the same
// sample path in every run and under every controller; the paper's DOBC still removes most of an unmodelled gust;
// its params and sizes give clear errors.
#include "../system/process_test.h"
#include "columns.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>

namespace dobcsim {
namespace {
namespace fs = std::filesystem;
using testing::columns;

const std::string kBin = DOBCSIM_BIN_DIR;
const std::string kExample = std::string(DOBCSIM_EXAMPLES_BIN) + "/gust";
const std::string kScenarios = testing::source_dir() + "/examples/gust/scenarios/";

class GustExample : public testing::ProcessTest {
 protected:
  GustExample() : ProcessTest("gust") {}
  void SetUp() override {
    ProcessTest::SetUp();
    ASSERT_TRUE(fs::exists(kExample + "/gust")) << "the example was not built (test sdk.example.gust.build)";
  }
  testing::Completed run(const std::vector<std::string>& scenarios, const std::string& out, int domain) {
    std::vector<std::string> args = {kBin + "/dobcsim-run"};
    args.insert(args.end(), scenarios.begin(), scenarios.end());
    for (const auto& a : {std::string("--out"), (dir_ / out).string(), std::string("--domain"), std::to_string(domain),
                          std::string("--component-path"), kExample, std::string("--no-plots"), std::string("-q")}) {
      args.push_back(a);
    }
    return testing::run(args, dir_ / (out + ".log"));
  }
  std::vector<double> numbers(const fs::path& csv, const std::string& column) {
    std::vector<double> v;
    const auto all = columns(csv);
    for (const auto& c : all.at(column)) v.push_back(std::stod(c));
    return v;
  }
};

TEST_F(GustExample, ItFollowsTheExactFilterSolutionDrivenByUnitWhiteNoiseAndItsSeedFixesThePath) {
  // 10 s at h = 1 ms: N = 10,000 noise samples. σ = 10, τ = 0.5 s (the scenarios' values).
  const auto shorter = [&](const std::string& base, const std::string& name, int seed) {
    return write(name + ".yaml", "include: " + kScenarios + base + "\nname: " + name + "\ntime: {duration: 10}\n"
                                 "disturbance:\n  params: {sigma: 10, tau: 0.5, seed: " + std::to_string(seed) + "}\n");
  };
  const auto r = run({shorter("a4d_gust_dobc.yaml", "dobc7", 7), shorter("a4d_gust_robust.yaml", "robust7", 7),
                      shorter("a4d_gust_dobc.yaml", "dobc8", 8)},
                     "out", 174);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto csv = [&](const char* run) { return dir_ / "out" / run / "recording.csv"; };
  const auto z = numbers(csv("dobc7"), "w1"), n = numbers(csv("dobc7"), "w2"), d = numbers(csv("dobc7"), "d1");
  ASSERT_EQ(z.size(), 10000u);  // the recording's rows: samples 0 … N − 1
  const double h = 0.001, sigma = 10.0, tau = 0.5, g = sigma * std::sqrt(2.0 / tau), a = std::exp(-h / tau);
  double worst = 0.0;
  for (std::size_t k = 0; k + 1 < z.size(); ++k) {
    worst = std::max(worst, std::abs(z[k + 1] - (a * z[k] + (1.0 - a) * tau * g * n[k])));
    ASSERT_EQ(d[k], z[k]) << "d = V w = z at sample " << k;
  }
  EXPECT_EQ(z[0], 0.0);
  EXPECT_LT(worst, 1e-12) << "z_{k+1} = a z_k + (1 − a) τ g n_k, the exact solution over the interval";
  // n_k h^{1/2} ~ N(0, 1), independent: mean, variance and lag-1 correlation of N samples, each within 4 standard
  // errors (1/√N, √(2/N), 1/√N), so a wrong scale (h instead of √h), a bias or a correlated generator fails.
  const double N = static_cast<double>(n.size());
  double mean = 0.0, var = 0.0, lag = 0.0;
  for (const double v : n) mean += v * std::sqrt(h) / N;
  for (const double v : n) var += std::pow(v * std::sqrt(h) - mean, 2) / N;
  for (std::size_t k = 0; k + 1 < n.size(); ++k) lag += (n[k] * std::sqrt(h) - mean) * (n[k + 1] * std::sqrt(h) - mean) / (N * var);
  EXPECT_LT(std::abs(mean), 4.0 / std::sqrt(N)) << mean;
  EXPECT_LT(std::abs(var - 1.0), 4.0 * std::sqrt(2.0 / N)) << var;
  EXPECT_LT(std::abs(lag), 4.0 / std::sqrt(N)) << lag;
  // The source depends on no input: the same seed is the same path under another controller; another seed is not.
  const auto cols7 = columns(csv("dobc7")), robust7 = columns(csv("robust7")), cols8 = columns(csv("dobc8"));
  for (const char* c : {"d1", "w1", "w2"}) EXPECT_EQ(cols7.at(c), robust7.at(c)) << c;
  EXPECT_NE(cols7.at("w2"), cols8.at("w2"));
  // The observer (13) was designed for the 5 rad/s harmonic, not for the gust, but it still removes its slow part
  // (docs/sdk.md: RMS x1 4.4× lower than the robust law's over 20 s; here at least 2× over [5, 10] s).
  const auto rms = [&](const char* run) {
    return nlohmann::json::parse(testing::read_file(dir_ / "out" / run / "metrics.json"))["states"][0]["rms"].get<double>();
  };
  EXPECT_LT(rms("dobc7"), 0.5 * rms("robust7")) << "RMS x1: DOBC " << rms("dobc7") << ", robust " << rms("robust7");
}

TEST_F(GustExample, ItsParamsAndSizesGiveClearErrors) {
  const auto bad = write("bad.yaml", "include: " + kScenarios + "a4d_gust_dobc.yaml\ndisturbance:\n  params: {sigma: 10, tau: 0}\n");
  auto r = run({bad}, "bad", 175);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("tau"), std::string::npos) << r.output;
  // A constant exosystem (q = 1) cannot carry [z; n].
  const auto q1 = write("q1.yaml", "include: " + kScenarios + "a4d_gust_dobc.yaml\ndisturbance:\n  W: [[0]]\n  V: [[1]]\n"
                                   "  w0: [1]\nobservers:\n  dob:\n    L: [[1, 1, 1, 1]]\n");
  r = run({q1}, "q1", 175);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("the gust's exosystem is [z; n], 2m = 2 states; the scenario's disturbance.W has q = 1"),
            std::string::npos) << r.output;
  // The timeline's exosystem changes belong to the built-in generator.
  const auto tl = write("tl.yaml", "include: " + kScenarios + "a4d_gust_dobc.yaml\ntimeline:\n  - at: 5\n    disturbance:\n"
                                   "      W: [[0, 1], [-1, 0]]\n      V: [[25, 0]]\n");
  r = run({tl}, "tl", 175);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("disturbance component 'gust' makes its own changes"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace dobcsim
