// The other direction (issue 23 item 5, docs/fmi.md "The paper's DOBC as an FMU"): dobcsim-fmu-export writes the
// A4D's DOBC — the disturbance observer (13) and u = −d̂ + K x with the scenario's gains — as an FMI 2.0
// co-simulation FMU, and dobcsim loads it back as a control law (law: fmu) through its own FMU loader:
//   - the package: modelDescription.xml parses (the loader; and tests/fmi/fmus/check_packages.py's checks of the
//     standard's rules, an independent reader), the variables and their causalities, the start values the
//     scenario's K, L and h, only fmi2* functions exported;
//   - the A4D DOBC run with the FMU law equals the built-in DOBC's: recording.csv and metrics.json byte-identical, in
//     one process and over Fast DDS (the FMU runs dobcsim's own observer and law code, so the arithmetic is the
//     same, operation for operation);
//   - the FMU's d̂ and u, driven sample by sample with the recorded x_k, are the built-in observer's d̂_k and the
//     built-in law's u_k, bit for bit;
//   - bad input: an unknown controller, a controller that is not a dobc one, no --out: exit 2 naming it; doStep
//     with another step than h is an error naming h.
// DDS domain 230.
#include "../system/process_test.h"
#include "../sdk/columns.h"
#include "dobcsim/fmi/fmu.hpp"
#include "dobcsim/util/exit_codes.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;
namespace t = dobcsim::testing;

const std::string kBin = DOBCSIM_BIN_DIR;
const std::string kSource = DOBCSIM_SOURCE_DIR;
const std::string kA4d = kSource + "/scenarios/a4d/dobc.yaml";

std::vector<double> numbers(const std::vector<std::string>& cells) {
  std::vector<double> v;
  for (const auto& c : cells) v.push_back(std::stod(c));
  return v;
}

class FmuExport : public t::ProcessTest {
 protected:
  FmuExport() : ProcessTest("fmu-export") {}
  void SetUp() override {
    ProcessTest::SetUp();
    const char* old = std::getenv("TMPDIR");  // the FMU is unpacked under $TMPDIR: here, so that a leftover is seen
    old_tmpdir_ = old != nullptr ? std::optional<std::string>(old) : std::nullopt;
    tmp_ = dir_ / "tmp";
    fs::create_directories(tmp_);
    ::setenv("TMPDIR", tmp_.c_str(), 1);
  }
  void TearDown() override {
    if (old_tmpdir_) {
      ::setenv("TMPDIR", old_tmpdir_->c_str(), 1);
    } else {
      ::unsetenv("TMPDIR");
    }
    std::vector<std::string> left;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(tmp_, ec)) left.push_back(e.path().filename().string());
    EXPECT_TRUE(left.empty()) << "left in TMPDIR: " << ::testing::PrintToString(left);
    ProcessTest::TearDown();
  }
  t::Completed tool(std::vector<std::string> args, const std::string& log) const {
    args.insert(args.begin(), kBin + "/dobcsim-fmu-export");
    return t::run(args, dir_ / log, 2min);
  }
  fs::path export_a4d() const {
    const auto fmu = dir_ / "dobc.fmu";
    const auto r = tool({kA4d, "--controller", "dobc", "--out", fmu.string()}, "export.log");
    EXPECT_EQ(r.exit_code, 0) << t::read_file(dir_ / "export.log");
    return fmu;
  }
  // The A4D DOBC for 2 s (metrics over [1, 2] s), with the built-in law or, given `fmu`, the FMU as the law.
  std::string a4d(const std::string& file, const std::string& fmu = "") const {
    std::string text = "include: " + kA4d + "\nname: a4d-dobc\ntime: {duration: 2}\nmetrics: {window_start: 1, estimate_window: 0.5}\n";
    if (!fmu.empty()) text += "controllers:\n  dobc: {law: fmu, K: null, observer: null, fmu: {path: " + fmu + "}}\n";
    return write(file, text);
  }
  t::Completed run(const std::string& scenario, const std::string& out, std::vector<std::string> extra = {}) const {
    std::vector<std::string> args = {kBin + "/dobcsim-run", scenario, "--out", (dir_ / out).string(), "--no-plots", "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    return t::run(args, dir_ / (out + ".log"), 3min);
  }
  fs::path tmp_;
  std::optional<std::string> old_tmpdir_;
};

TEST_F(FmuExport, TheExportedDobcIsAnFmi2CoSimulationFmuWithTheScenariosGains) {
  const auto path = export_a4d();
  ASSERT_TRUE(fs::exists(path));
  // Written atomically: nothing but the FMU (and the log) is left beside it.
  for (const auto& e : fs::directory_iterator(dir_)) {
    const auto name = e.path().filename().string();
    EXPECT_TRUE(name == "dobc.fmu" || name == "export.log" || name == "tmp") << name;
  }
  // Reproducible: the same scenario gives the same bytes.
  const auto again = dir_ / "again.fmu";
  ASSERT_EQ(tool({kA4d, "--out", again.string()}, "again.log").exit_code, 0);  // the only dobc controller by default
  EXPECT_EQ(t::read_file(path), t::read_file(again));
  fs::remove(again);

  {
    auto fmu = dobcsim::fmi::Fmu::open(path, dobcsim::fmi::Kind::CoSimulation);
    const auto& md = fmu.description();
    EXPECT_EQ(md.fmi_version, "2.0");
    EXPECT_FALSE(md.model_exchange.has_value());
    ASSERT_TRUE(md.co_simulation.has_value());
    EXPECT_EQ(fmu.model_identifier(), "dobcsim_dobc");
    EXPECT_EQ(md.model_name, "a4d-dobc.dobc");
    using C = dobcsim::fmi::Causality;
    const auto causality = [&](const char* name) {
      const auto* v = md.find(name);
      EXPECT_NE(v, nullptr) << name;
      return v ? v->causality : C::Local;
    };
    for (const char* x : {"x[1]", "x[2]", "x[3]", "x[4]", "u_applied[1]"}) EXPECT_EQ(causality(x), C::Input) << x;
    for (const char* y : {"u[1]", "d_hat[1]", "w_hat[1]", "w_hat[2]"}) EXPECT_EQ(causality(y), C::Output) << y;
    for (const char* p : {"h", "K[1,4]", "L[2,3]", "w_hat0[1]", "A0[3,2]", "B0[3,1]", "F01[3,2]", "W[1,2]", "V[1,1]", "use_u_applied"}) {
      EXPECT_EQ(causality(p), C::Parameter) << p;
    }
    EXPECT_EQ(std::stod(md.find("K[1,4]")->start.value_or("0")), 13.8525);   // the paper's K (LMI (16)), exactly
    EXPECT_EQ(std::stod(md.find("L[2,3]")->start.value_or("0")), -0.0019);    // the scenario's L (LMI (17))
    EXPECT_EQ(std::stod(md.find("h")->start.value_or("0")), 0.001);
    EXPECT_EQ(std::stod(md.find("A0[3,2]")->start.value_or("0")), -34.72);
    EXPECT_EQ(std::stod(md.find("F01[3,2]")->start.value_or("0")), 50.0);

    // Through the loader: set x, read u = −d̂ + K x; doStep with another step than h is refused naming h.
    auto inst = fmu.instantiate();
    const auto x = inst.bind("x"), u = inst.bind("u"), d = inst.bind("d_hat");
    EXPECT_EQ(x.size(), 4u);
    inst.enter_initialization(0.0);
    inst.exit_initialization();
    inst.set_float64(x, std::vector<double>{0.2, -0.2, 0.3, -0.2});
    EXPECT_EQ(inst.get_float64(d).at(0), 0.0);  // ŵ(0) = 0
    EXPECT_DOUBLE_EQ(inst.get_float64(u).at(0), 2.3165 * 0.2 - 9.9455 * 0.2 + 4.0004 * 0.3 - 13.8525 * 0.2);
    try {
      inst.do_step(0.0, 0.002);
      ADD_FAILURE() << "doStep with 2 ms on an FMU discretised for 1 ms succeeded";
    } catch (const dobcsim::fmi::FmuError& e) {
      EXPECT_NE(std::string(e.what()).find("h = 0.001"), std::string::npos) << e.what();
    }
  }

  // An independent reader: the standard's rules as tests/fmi/fmus/check_packages.py checks them (python3's xml),
  // and the binary's exports (nm): every fmi2* function, nothing else.
  const auto script = write("check.py", R"(import sys, zipfile
sys.path.insert(0, sys.argv[2])
import check_packages as c
with zipfile.ZipFile(sys.argv[1]) as z:
    assert sorted(z.namelist()) == ["binaries/linux64/dobcsim_dobc.so", "modelDescription.xml", "resources/dobc.txt"], z.namelist()
    c.check_model_description("dobc.fmu", z.read("modelDescription.xml"), "2.0", "dobcsim_dobc", 0)
    c.check_exports("dobc.fmu", c.exported_symbols("dobc.fmu", z.read("binaries/linux64/dobcsim_dobc.so"), sys.argv[3]),
                    c.standard_functions(sys.argv[2], "2.0"), "fmi2")
# The check script's test FMUs all offer both interfaces; this one is co-simulation only, as it says.
failures = [f for f in c.FAILURES if "offer ModelExchange and CoSimulation" not in f]
print("\n".join(failures) or "ok")
sys.exit(1 if failures else 0)
)");
  const auto checked = t::run({"/usr/bin/env", "python3", script, path.string(), kSource + "/tests/fmi/fmus", tmp_.string()}, dir_ / "check.log", 1min);
  EXPECT_EQ(checked.exit_code, 0) << t::read_file(dir_ / "check.log");
  fs::remove(tmp_ / "binary.so");
}

TEST_F(FmuExport, TheA4dDobcRunWithTheFmuLawEqualsTheBuiltInDobcByteForByte) {
  const auto fmu = export_a4d();
  const auto builtin = run(a4d("builtin.yaml"), "builtin", {"--in-process"});
  ASSERT_EQ(builtin.exit_code, 0) << t::read_file(dir_ / "builtin.log");
  const auto with_fmu = run(a4d("fmu.yaml", fmu.string()), "fmu", {"--in-process"});
  ASSERT_EQ(with_fmu.exit_code, 0) << t::read_file(dir_ / "fmu.log");

  // The FMU runs dobcsim's own DisturbanceObserver and ControlLaw code (compiled into it) on the same doubles (its
  // parameters travel exactly: hexadecimal floats in resources/dobc.txt), in the same order: the same bytes.
  const auto a = dir_ / "builtin" / "recording.csv", b = dir_ / "fmu" / "recording.csv";
  const auto ca = t::columns(a), cb = t::columns(b);
  ASSERT_EQ(ca.at("step").size(), 2000u);  // samples k = 0 … N − 1 (u_k for each)
  for (const char* col : {"ucmd1", "u1", "dob.dhat1", "x1", "x3"}) {
    const auto xa = numbers(ca.at(col)), xb = numbers(cb.at(col));
    ASSERT_EQ(xa.size(), xb.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < xa.size(); ++k) worst = std::max(worst, std::abs(xa[k] - xb[k]));
    EXPECT_EQ(worst, 0.0) << col << ": max |Δ| " << worst;
  }
  EXPECT_EQ(t::read_file(a), t::read_file(b));
  EXPECT_EQ(t::read_file(dir_ / "builtin" / "metrics.json"), t::read_file(dir_ / "fmu" / "metrics.json"));

  // Over Fast DDS, the FMU loaded by dobcsim-controller in its own process: the same bytes again.
  const auto dds = run(a4d("fmu.yaml", fmu.string()), "fmu-dds", {"--domain", "230"});
  ASSERT_EQ(dds.exit_code, 0) << t::read_file(dir_ / "fmu-dds.log");
  EXPECT_EQ(t::read_file(a), t::read_file(dir_ / "fmu-dds" / "recording.csv"));

  // The FMU's d̂ and u, stepped sample by sample with the recorded x_k (through the loader, as a Modelica or
  // Simulink importer would call it): the built-in observer's d̂_k and law's u_k, bit for bit.
  auto f = dobcsim::fmi::Fmu::open(fmu, dobcsim::fmi::Kind::CoSimulation);
  auto inst = f.instantiate();
  const auto x = inst.bind("x"), u = inst.bind("u"), d = inst.bind("d_hat");
  inst.enter_initialization(0.0);
  inst.exit_initialization();
  std::vector<std::vector<double>> xs;
  for (int i = 1; i <= 4; ++i) xs.push_back(numbers(ca.at("x" + std::to_string(i))));
  const auto ts = numbers(ca.at("t")), us = numbers(ca.at("ucmd1")), ds = numbers(ca.at("dob.dhat1"));
  const auto applied = numbers(ca.at("u1"));  // the u the plant applied over [t_k, t_{k+1})
  // A second instance with use_u_applied: its observer takes the input u_applied (here the plant's applied u, as
  // the built-in observer has it) instead of its own u_k: the same numbers, as the loop applies u_k unchanged.
  auto external = f.instantiate();
  const auto x2 = external.bind("x"), u2 = external.bind("u"), d2 = external.bind("d_hat"), ua = external.bind("u_applied");
  external.set_boolean(external.bind("use_u_applied"), std::array{true});
  external.enter_initialization(0.0);
  external.exit_initialization();
  double du = 0.0, dd = 0.0, du2 = 0.0, dd2 = 0.0;
  for (std::size_t k = 0; k < ts.size(); ++k) {
    if (k > 0) {
      inst.do_step(ts[k - 1], 0.001);
      external.set_float64(ua, std::vector<double>{applied[k - 1]});
      external.do_step(ts[k - 1], 0.001);
    }
    const std::vector<double> xk{xs[0][k], xs[1][k], xs[2][k], xs[3][k]};
    inst.set_float64(x, xk);
    external.set_float64(x2, xk);
    du = std::max(du, std::abs(inst.get_float64(u)[0] - us[k]));
    dd = std::max(dd, std::abs(inst.get_float64(d)[0] - ds[k]));
    du2 = std::max(du2, std::abs(external.get_float64(u2)[0] - us[k]));
    dd2 = std::max(dd2, std::abs(external.get_float64(d2)[0] - ds[k]));
  }
  EXPECT_EQ(du, 0.0) << "max |u_FMU − u_built-in|";
  EXPECT_EQ(dd, 0.0) << "max |d̂_FMU − d̂_built-in|";
  EXPECT_EQ(du2, 0.0) << "use_u_applied: max |u_FMU − u_built-in|";
  EXPECT_EQ(dd2, 0.0) << "use_u_applied: max |d̂_FMU − d̂_built-in|";
}

TEST_F(FmuExport, BadInputIsExit2NamingIt) {
  const auto out = (dir_ / "x.fmu").string();
  auto r = tool({kA4d, "--controller", "nosuch", "--out", out}, "unknown.log");
  EXPECT_EQ(r.exit_code, dobcsim::kExitBadInput);
  auto log = t::read_file(dir_ / "unknown.log");
  EXPECT_NE(log.find("no controller named 'nosuch'"), std::string::npos) << log;
  EXPECT_NE(log.find("dobc (dobc)"), std::string::npos) << log;  // what it has

  r = tool({kSource + "/scenarios/a4d/robust.yaml", "--controller", "robust", "--out", out}, "robust.log");
  EXPECT_EQ(r.exit_code, dobcsim::kExitBadInput);
  log = t::read_file(dir_ / "robust.log");
  EXPECT_NE(log.find("controller 'robust'"), std::string::npos) << log;
  EXPECT_NE(log.find("runs robust, not dobc"), std::string::npos) << log;

  r = tool({kA4d}, "no-out.log");
  EXPECT_EQ(r.exit_code, dobcsim::kExitBadInput);
  EXPECT_NE(t::read_file(dir_ / "no-out.log").find("--out"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));

  // law: fmu refuses the built-in laws' keys, at the scenario's line.
  const auto bad = write("bad.yaml", "include: " + kA4d + "\ncontrollers:\n  dobc: {law: fmu, observer: null, fmu: {path: " +
                                         (dir_ / "bad.yaml").string() + "}}\n");
  r = t::run({kBin + "/dobcsim-run", bad, "--out", (dir_ / "bad").string(), "--no-plots", "-q", "--in-process"}, dir_ / "bad.log", 1min);
  EXPECT_EQ(r.exit_code, dobcsim::kExitBadInput);
  log = t::read_file(dir_ / "bad.log");
  EXPECT_NE(log.find("'K' belongs to the built-in laws; law: fmu"), std::string::npos) << log;
}

}  // namespace
