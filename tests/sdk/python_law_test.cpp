// A control law written in Python (examples/python_law) in the distributed loop: it reproduces the built-in DOBC,
// live-swaps with it, and its failures and bad params are reported like any component's.
#include "../system/process_test.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sstream>

namespace dobcsim {
namespace {
namespace fs = std::filesystem;

const std::string kBin = DOBCSIM_BIN_DIR;
const std::string kExample = testing::source_dir() + "/examples/python_law";

std::vector<double> column(const fs::path& csv, const std::string& name) {
  std::istringstream in(testing::read_file(csv));
  std::string line;
  std::getline(in, line);
  std::stringstream header(line);
  std::size_t index = 0, i = 0;
  for (std::string n; std::getline(header, n, ','); ++i) {
    if (n == name) index = i;
  }
  std::vector<double> out;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string v;
    for (std::size_t j = 0; j <= index; ++j) std::getline(row, v, ',');
    out.push_back(std::stod(v));
  }
  return out;
}

class PythonLaw : public testing::ProcessTest {
 protected:
  PythonLaw() : ProcessTest("python") {}
  void SetUp() override {
    if (!fs::exists(kBin + "/dobcsim-py-controller")) GTEST_SKIP() << "dobcsim-py-controller not built (no pybind11)";
    ProcessTest::SetUp();
  }
  std::string scenario(const std::string& name, const std::string& body) { return write(name + ".yaml", body); }
  testing::Completed run(const std::string& s, const std::string& out, int domain) {
    return testing::run({kBin + "/dobcsim-run", s, "--out", (dir_ / out).string(), "--domain", std::to_string(domain),
                         "--no-plots", "-q"},
                        dir_ / (out + ".log"));
  }
};

TEST_F(PythonLaw, ReproducesTheBuiltInDobc) {
  const std::string window = "time: {duration: 3}\nmetrics: {window_start: 1.5, estimate_window: 0.75}\n";
  const auto py = run(scenario("py", "include: " + kExample + "/a4d_python.yaml\n" + window), "py", 160);
  ASSERT_EQ(py.exit_code, 0) << py.output;
  const auto builtin = run(scenario("builtin", "include: " + testing::a4d("dobc.yaml") + "\n" + window), "builtin", 160);
  ASSERT_EQ(builtin.exit_code, 0) << builtin.output;
  for (const char* c : {"x1", "x2", "x3", "x4", "u1"}) {
    const auto a = column(dir_ / "py/recording.csv", c), b = column(dir_ / "builtin/recording.csv", c);
    ASSERT_EQ(a.size(), b.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(a[k] - b[k]));
    // numpy's K @ x may sum in another order than Eigen: rounding only, in a stable loop.
    EXPECT_LE(worst, 1e-9) << c;
  }
}

TEST_F(PythonLaw, SwapsInAtItsTimelineStepAndRespectsItsLimit) {
  const auto s = scenario("swap", "include: " + kExample + "/a4d_python_swap.yaml\ntime: {duration: 4}\n"
                                  "metrics: {window_start: 1, estimate_window: 1}\ntimeline: [{at: 2.0, start: py}]\n");
  const auto r = run(s, "swap", 161);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = nlohmann::json::parse(testing::read_file(dir_ / "swap/metrics.json"));
  ASSERT_EQ(m["switches"].size(), 1u) << m.dump(1);
  EXPECT_EQ(m["switches"][0]["to"], "py");
  EXPECT_EQ(m["switches"][0]["step"], 2000);
  const auto u = column(dir_ / "swap/recording.csv", "u1");
  for (std::size_t k = 2300; k < u.size(); ++k) ASSERT_LE(std::abs(u[k]), 20.0) << "step " << k;  // after the 0.2 s blend
}

TEST_F(PythonLaw, AnExceptionInPythonFailsTheRunNamingTheController) {
  std::ofstream(dir_ / "broken.py") << "class Law:\n    def __init__(self, params, context):\n        pass\n"
                                       "    def update(self, k, t, x, d_hat):\n        if k == 500:\n"
                                       "            raise RuntimeError('broken at 500')\n        return -d_hat\n";
  const auto s = scenario("broken", "include: " + testing::a4d("dobc.yaml") +
                                        "\ntime: {duration: 2}\nmetrics: {window_start: 1, estimate_window: 0.5}\n"
                                        "controllers:\n  dobc: null\n  bad: {component: python:broken.py, observer: dob}\n");
  const auto r = run(s, "broken", 162);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("controller 'bad'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("broken at 500"), std::string::npos) << r.output;

  const auto bad = scenario("badparams", "include: " + kExample + "/a4d_python.yaml\ncontrollers: {py: {params: {K: [[1, 2, 3, 4]], "
                                                                  "u_max: -3}}}\n");
  const auto p = run(bad, "badparams", 162);
  EXPECT_EQ(p.exit_code, 2) << p.output;
  EXPECT_NE(p.output.find("badparams.yaml:"), std::string::npos) << p.output;
  EXPECT_NE(p.output.find("'u_max' = -3 is out of range"), std::string::npos) << p.output;
}

// An update() without a return gives None, which numpy would turn into NaN: the error says None, not "nan".
TEST_F(PythonLaw, AnUpdateThatReturnsNoneIsReportedAsNoneNotAsNan) {
  std::ofstream(dir_ / "none.py") << "class Law:\n    def __init__(self, params, context):\n        pass\n"
                                     "    def update(self, k, t, x, d_hat):\n        u = -d_hat\n";
  const auto s = scenario("none", "include: " + testing::a4d("dobc.yaml") +
                                      "\ntime: {duration: 1}\nmetrics: {window_start: 0.5, estimate_window: 0.5}\n"
                                      "controllers:\n  dobc: null\n  none: {component: python:none.py, observer: dob}\n");
  const auto r = run(s, "none", 229);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("Law.update returned None (no `return u`?)"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("nan"), std::string::npos) << r.output;
}

// A loop that still moves but crawls (here a law that takes 0.1 s a step; in the field, a saturated transport
// thread) is a stall the runner reports, naming who waits for what — not a run that never ends.
TEST_F(PythonLaw, ALockstepThatCrawlsIsReportedAsAStall) {
  std::ofstream(dir_ / "slow.py") << "import time\nclass Law:\n    def __init__(self, params, context):\n        pass\n"
                                     "    def update(self, k, t, x, d_hat):\n        if k >= 100:\n            time.sleep(0.1)\n"
                                     "        return -d_hat\n";
  const auto s = scenario("slow", "include: " + testing::a4d("dobc.yaml") +
                                      "\ntime: {duration: 2}\nmetrics: {window_start: 1, estimate_window: 0.5}\n"
                                      "run: {stall_timeout: 2}\ncontrollers:\n  dobc: null\n  slow: {component: python:slow.py, observer: dob}\n");
  const auto r = run(s, "slow", 163);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("no progress for 2 s (fewer than 50 steps recorded"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("waiting for the command of 'slow'"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace dobcsim
