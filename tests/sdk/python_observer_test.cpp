// An observer written in Python (examples/python_observer: the paper's observer (13) in numpy) in the distributed
// loop: it gives the built-in observer's estimates on the same samples to rounding and closes the DOBC loop as the
// built-in does; its failures and wrong outputs are reported like any component's.
#include "../system/process_test.h"
#include "columns.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dobcsim {
namespace {
namespace fs = std::filesystem;
using testing::columns;

const std::string kBin = DOBCSIM_BIN_DIR;
const std::string kExample = testing::source_dir() + "/examples/python_observer";

class PythonObserver : public testing::ProcessTest {
 protected:
  PythonObserver() : ProcessTest("pyobs") {}
  void SetUp() override {
    if (!fs::exists(kBin + "/dobcsim-py-observer")) GTEST_SKIP() << "dobcsim-py-observer not built (no pybind11)";
    ProcessTest::SetUp();
  }
  testing::Completed run(const std::vector<std::string>& scenarios, const std::string& out, int domain) {
    std::vector<std::string> args = {kBin + "/dobcsim-run"};
    args.insert(args.end(), scenarios.begin(), scenarios.end());
    for (const auto& a : {std::string("--out"), (dir_ / out).string(), std::string("--domain"), std::to_string(domain),
                          std::string("--no-plots"), std::string("-q")}) {
      args.push_back(a);
    }
    return testing::run(args, dir_ / (out + ".log"));
  }
  static double worst(const std::vector<std::string>& a, const std::vector<std::string>& b) {
    EXPECT_EQ(a.size(), b.size());
    double w = 0.0;
    for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) w = std::max(w, std::abs(std::stod(a[k]) - std::stod(b[k])));
    return w;
  }
};

TEST_F(PythonObserver, ThePapersObserverInPythonGivesTheBuiltInsEstimatesAndLoop) {
  const std::string window = "time: {duration: 3}\nmetrics: {window_start: 1.5, estimate_window: 0.75}\n";
  const auto py = write("py.yaml", "include: " + kExample + "/a4d_python_observer.yaml\n" + window);
  const auto builtin = write("builtin.yaml", "include: " + testing::a4d("dobc.yaml") + "\nname: builtin\n" + window);
  const auto r = run({py, builtin}, "out", 176);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto mine = columns(dir_ / "out/a4d-python-observer/recording.csv"), ref = columns(dir_ / "out/builtin/recording.csv");
  ASSERT_EQ(mine.at("x1").size(), 3000u);
  // The same samples into two implementations of (13): numpy's expm and sums against Eigen's, rounding only (|d̂| ≈ 25).
  EXPECT_LE(worst(mine.at("pydob.dhat1"), mine.at("dob.dhat1")), 1e-9);
  for (const std::string i : {"1", "2"}) EXPECT_LE(worst(mine.at("pydob.what" + i), mine.at("dob.what" + i)), 1e-9) << i;
  // The loop closed on the Python estimate is the built-in's loop, in a stable closed loop.
  for (const char* c : {"x1", "x2", "x3", "x4", "u1"}) EXPECT_LE(worst(mine.at(c), ref.at(c)), 1e-8) << c;
}

TEST_F(PythonObserver, AnExceptionOrAWrongSizeFailsTheRunNamingTheObserver) {
  const auto script = write("bad_obs.py", "import numpy as np\n"
                                          "PARAMS = {'fail_at': {'kind': 'integer', 'default': -1},\n"
                                          "          'wide_at': {'kind': 'integer', 'default': -1}}\n"
                                          "class Observer:\n"
                                          "    def __init__(self, params, context): self.p = params\n"
                                          "    def initial(self): return np.zeros(1), None, np.zeros(4)\n"
                                          "    def update(self, k, t, x, y, u):\n"
                                          "        if k == self.p['fail_at']: raise ValueError('diverged at %d' % k)\n"
                                          "        return np.zeros(2 if k == self.p['wide_at'] else 1), None, x\n");
  const auto s = [&](const std::string& name, const std::string& params) {
    return write(name + ".yaml", "include: " + testing::a4d("dobc.yaml") + "\nname: " + name + "\ntime: {duration: 0.2}\n"
                                 "metrics: {window_start: 0.1, estimate_window: 0.1}\nobservers:\n  mine:\n    component: python:" + script + "\n    params: " + params + "\n");
  };
  auto r = run({s("raises", "{fail_at: 50}")}, "raises", 177);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("observer 'mine'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("diverged at 50"), std::string::npos) << r.output;
  r = run({s("wide", "{wide_at: 80}")}, "wide", 177);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("Observer.update's d_hat has 2 entries, expected 1"), std::string::npos) << r.output;
  r = run({s("unknown", "{gain: 3}")}, "unknown", 177);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown parameter 'gain'"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace dobcsim
