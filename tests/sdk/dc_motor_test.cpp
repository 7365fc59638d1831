// A user's plant, built out of tree against the installed package (examples/dc_motor), in the distributed loop:
// frictionless it is the nominal model (1) integrated by the built-in plant, to the integrator's tolerance; with
// Coulomb friction the DOBC designed on the frictionless model still rejects most of the load, and far more of it
// than the same gain without d̂; its params and sizes give clear errors.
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
const std::string kExample = std::string(DOBCSIM_EXAMPLES_BIN) + "/dc_motor";
const std::string kScenarios = testing::source_dir() + "/examples/dc_motor/scenarios/";

class DcMotorExample : public testing::ProcessTest {
 protected:
  DcMotorExample() : ProcessTest("motor") {}
  void SetUp() override {
    ProcessTest::SetUp();
    ASSERT_TRUE(fs::exists(kExample + "/dc-motor")) << "the example was not built (test sdk.example.dc_motor.build)";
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
  static double peak(const nlohmann::json& m, int state) { return m["states"][state]["peak_abs"].get<double>(); }
};

TEST_F(DcMotorExample, FrictionlessItIsTheNominalModelToTheIntegratorsTolerance) {
  const auto mine = write("mine.yaml", "include: " + kScenarios + "motor_dobc.yaml\nname: mine\nplant:\n  component: dc-motor\n"
                                       "  params: {J: 0.01, b: 0.1, K_t: 0.05}\n");
  const auto r = run({mine, kScenarios + "motor_dobc.yaml"}, "out", 167);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto a = columns(dir_ / "out/mine/recording.csv"), b = columns(dir_ / "out/motor-dobc/recording.csv");
  ASSERT_EQ(a["x1"].size(), 10000u);
  ASSERT_EQ(b["x1"].size(), 10000u);
  double worst = 0.0;
  for (const char* c : {"x1", "x2", "u1"}) {
    for (std::size_t k = 0; k < a[c].size(); ++k) worst = std::max(worst, std::abs(std::stod(a[c][k]) - std::stod(b[c][k])));
  }
  // The same ODE through a different sum order: equal to CVODE's tolerances (rtol 1e-10, atol 1e-12) grown over 10 s.
  EXPECT_LT(worst, 1e-7);
}

// Coulomb friction is not in the nominal model: it enters like a disturbance on u, with a constant part while the
// shaft sticks. The paper's observer with the load's harmonic exosystem removes the oscillation but not that part;
// with a constant mode added to the exosystem (motor_friction_dc.yaml) it removes both. K x alone removes neither.
TEST_F(DcMotorExample, WithCoulombFrictionTheDobcRejectsWhatItsExosystemModelsAndTheGainAloneRejectsNothing) {
  const auto sf = write("sf.yaml", "include: " + kScenarios + "motor_sf.yaml\nplant:\n  component: dc-motor\n"
                                   "  params: {J: 0.01, b: 0.1, K_t: 0.05, tau_c: 0.02}\nname: motor-sf-friction\n");
  const auto r = run({kScenarios + "motor_friction.yaml", kScenarios + "motor_friction_dc.yaml", sf}, "out", 168);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto metrics = [&](const char* run) {
    return nlohmann::json::parse(testing::read_file(dir_ / "out" / run / "metrics.json"));
  };
  const auto harmonic = metrics("motor-dobc-friction"), dc = metrics("motor-dobc-friction-dc"), gain = metrics("motor-sf-friction");
  EXPECT_GT(peak(gain, 0), 0.05) << "the load must move the shaft under K x alone, or the comparison shows nothing";
  EXPECT_LT(peak(harmonic, 1), 0.1 * peak(gain, 1)) << "peak |ω|: DOBC " << peak(harmonic, 1) << ", K x alone " << peak(gain, 1);
  EXPECT_GT(peak(harmonic, 0), 0.25 * peak(gain, 0)) << "the sticking offset stays without a constant mode: peak |θ| "
                                                      << peak(harmonic, 0) << " vs " << peak(gain, 0);
  EXPECT_LT(peak(dc, 0), 0.1 * peak(gain, 0)) << "peak |θ|: DOBC with a constant mode " << peak(dc, 0) << ", K x alone "
                                              << peak(gain, 0);
  EXPECT_LT(peak(dc, 1), 0.1 * peak(gain, 1));
}

TEST_F(DcMotorExample, ItsParamsAndSizesGiveClearErrors) {
  const auto bad = write("bad.yaml", "include: " + kScenarios + "motor_dobc.yaml\nplant:\n  component: dc-motor\n"
                                     "  params: {J: 0.01, b: 0.1}\n");
  const auto r1 = run({bad}, "bad", 169);
  EXPECT_EQ(r1.exit_code, 2) << r1.output;
  EXPECT_NE(r1.output.find("missing parameter 'K_t'"), std::string::npos) << r1.output;
  EXPECT_NE(r1.output.find("bad.yaml:"), std::string::npos) << r1.output;
  // The A4D plant section (4 states) with the motor's executable (2): the sizes disagree.
  const auto sizes = write("sizes.yaml", "include: " + testing::a4d("dobc.yaml") + "\nplant:\n  component: dc-motor\n"
                                         "  params: {J: 0.01, b: 0.1, K_t: 0.05}\n");
  const auto r2 = run({sizes}, "sizes", 169);
  EXPECT_EQ(r2.exit_code, 2) << r2.output;
  EXPECT_NE(r2.output.find("plant 'dc-motor' has n, m, p = 2, 1, 2; the scenario's plant section (A0, B0, C0) has 4, 1, 4"),
            std::string::npos) << r2.output;
  for (const char* d : {"bad", "sizes"}) EXPECT_FALSE(fs::exists(dir_ / d / "recording.csv")) << d;
}

}  // namespace
}  // namespace dobcsim
