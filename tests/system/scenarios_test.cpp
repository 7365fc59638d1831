// The issue-3 scenarios through the distributed loop: output feedback and three disturbance models, DOBC with
// designed gains against the robust law. Each test has its own DDS domain.
#include "../runtime/test_support.h"
#include "subprocess.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace dobcsim {
namespace {
namespace fs = std::filesystem;

struct Case {
  const char* name;
  const char* dobc;    // scenario file (relative to scenarios/)
  const char* robust;  // or nullptr
  const char* observer;
  double max_error;    // max |d − d̂| over the last quarter of the run
  int domain;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class NewScenarios : public ::testing::TestWithParam<Case> {};

nlohmann::json metrics(const fs::path& dir) { return nlohmann::json::parse(testing::read_file(dir / "metrics.json")); }

TEST_P(NewScenarios, RunDistributedAndTheEstimateConverges) {
  const auto& c = GetParam();
  const auto dir = testing::fresh_dir(std::string("scn-") + c.name);
  auto shorten = [&](const char* file) {
    const auto path = dir / (std::string("s-") + fs::path(file).filename().string());
    std::ofstream(path) << "include: " << testing::source_dir() << "/scenarios/" << file
                        << "\ntime: {duration: 8}\nmetrics: {window_start: 4, estimate_window: 2}\n";
    return path.string();
  };
  std::vector<std::string> args = {DOBCSIM_BIN_DIR "/dobcsim-run"};
  if (c.robust) args.push_back(shorten(c.robust));
  args.push_back(shorten(c.dobc));
  args.insert(args.end(), {"--out", (dir / "out").string(), "--domain", std::to_string(c.domain), "-q", "--no-plots"});
  const auto r = testing::run(args, dir / "run.log");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto runs = [&] {
    std::vector<fs::path> v;
    for (const auto& e : fs::directory_iterator(dir / "out")) v.push_back(e.path());
    std::sort(v.begin(), v.end());
    return v;
  }();
  const fs::path dobc_dir = c.robust ? *std::find_if(runs.begin(), runs.end(), [](const fs::path& p) {
    return p.filename().string().find("robust") == std::string::npos;
  }) : dir / "out";
  const auto m = metrics(dobc_dir);
  EXPECT_LE(double(m["estimates"][c.observer]["max_abs_error"]), c.max_error) << c.name;
  EXPECT_TRUE(fs::exists(dobc_dir / "gains.yaml")) << "designed gains and their certificate";
  if (c.robust) {
    const auto robust_dir = *std::find_if(runs.begin(), runs.end(), [](const fs::path& p) {
      return p.filename().string().find("robust") != std::string::npos;
    });
    const auto mr = metrics(robust_dir);
    for (int i = 0; i < 4; ++i) {
      EXPECT_LT(double(m["states"][i]["rms"]), double(mr["states"][i]["rms"])) << c.name << " x" << i + 1 << ": DOBC must beat robust";
    }
  }
  EXPECT_TRUE(testing::processes_mentioning(dir.string()).empty()) << "orphan processes";
  if (!HasFailure()) fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Issue3, NewScenarios,
                         ::testing::Values(Case{"output_feedback", "a4d/output_feedback.yaml", "a4d/robust.yaml", "fo", 0.05, 121},
                                           Case{"constant", "disturbances/constant_dobc.yaml", "disturbances/constant_robust.yaml", "dob", 1e-3, 122},
                                           Case{"ramp", "disturbances/ramp_dobc.yaml", "disturbances/ramp_robust.yaml", "dob", 1e-3, 123},
                                           Case{"two_harmonics", "disturbances/two_harmonics_dobc.yaml",
                                                "disturbances/two_harmonics_robust.yaml", "dob", 0.02, 124},
                                           Case{"designed", "a4d/dobc_designed.yaml", nullptr, "dob", 0.01, 125}),
                         [](const auto& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace dobcsim
