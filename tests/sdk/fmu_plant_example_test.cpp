// examples/fmu_plant, built out of tree as a user would (test sdk.example.fmu_plant.build): its motor.fmu (FMI 2.0
// Model Exchange, C, no dobcsim header) runs as the plant under DOBC. It is the DC motor of examples/dc_motor without
// friction, so with the same integrator the loop equals the built-in plant's on the nominal model (1) to the
// integrator's tolerance; DOBC on it removes most of the load that the same K without d̂ leaves; the FMU's units
// reach run.json's signals (the scenario declares none).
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
const std::string kExample = std::string(DOBCSIM_EXAMPLES_BIN) + "/fmu_plant";

class FmuPlantExample : public testing::ProcessTest {
 protected:
  FmuPlantExample() : ProcessTest("fmu-example") {}
  void SetUp() override {
    ProcessTest::SetUp();
    ASSERT_TRUE(fs::exists(kExample + "/motor.fmu")) << "the example was not built (test sdk.example.fmu_plant.build)";
  }
};

TEST_F(FmuPlantExample, ItsFmuMotorUnderDobcIsTheNominalLoopAndCarriesItsUnits) {
  const auto out = dir_ / "out";
  const auto r = testing::run({kBin + "/dobcsim-run", kExample + "/motor_fmu_dobc.yaml", kExample + "/motor_fmu_sf.yaml",
                               testing::source_dir() + "/examples/dc_motor/scenarios/motor_dobc.yaml", "--in-process", "--out",
                               out.string(), "--no-plots", "-q"},
                              dir_ / "run.log");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto fmu = columns(out / "motor-fmu-dobc/recording.csv"), builtin = columns(out / "motor-dobc/recording.csv");
  ASSERT_EQ(fmu["x1"].size(), 10000u);
  ASSERT_EQ(builtin["x1"].size(), 10000u);
  double worst = 0.0;
  for (const char* c : {"x1", "x2", "u1"}) {
    for (std::size_t k = 0; k < fmu[c].size(); ++k) worst = std::max(worst, std::abs(std::stod(fmu[c][k]) - std::stod(builtin[c][k])));
  }
  // The same ODE, evaluated by the FMU's C code instead of model (1)'s: CVODE Adams at rtol 1e-10, atol 1e-12 over 10 s.
  EXPECT_LT(worst, 1e-7);
  const auto metrics = [&](const char* name) { return nlohmann::json::parse(testing::read_file(out / name / "metrics.json")); };
  const double dobc = metrics("motor-fmu-dobc")["states"][0]["peak_abs"], sf = metrics("motor-fmu-sf")["states"][0]["peak_abs"];
  EXPECT_LT(dobc, 0.2 * sf) << "DOBC's peak |θ| over [5, 10] s against the same K alone";
  const auto signals = nlohmann::json::parse(testing::read_file(out / "motor-fmu-dobc/run.json"))["signals"];
  EXPECT_EQ(signals["x1"], (nlohmann::json{{"name", "theta"}, {"unit", "rad"}})) << signals.dump();
  EXPECT_EQ(signals["x2"], (nlohmann::json{{"name", "omega"}, {"unit", "rad/s"}})) << signals.dump();
}

}  // namespace
}  // namespace dobcsim
