// Everything else with an FMU plant (issue 23 item 2, docs/fmi.md "What runs"): the A4D's linear part as the test
// FMU StateSpace (FMI 3; scenarios/fmu/statespace.yaml; FMI 2 in the sweep) under the paper's loops, short runs:
//   - reruns byte-identical, in one process = over Fast DDS (model exchange and co-simulation);
//   - a scripted live swap and a disturbance change at timeline steps: the switches at exactly those steps, and the
//     recording equals the built-in plant's of the same linear A4D (docs/fmi.md's tolerances);
//   - SIGKILL of the active controller with a standby, and of the observer in use with a standby observer: no step
//     lost, the loop's rows those of the undisturbed run up to the takeover;
//   - a sweep of plant.fmu.parameters.A[3][2]: each case carries its value, the results differ, a case file run
//     with dobcsim-run gives the sweep's run;
//   - a delay on the actuator link: the same bytes in one process and in four, its effect visible, and a delay
//     inside a step (the FMU's integration restarted there) equal to the built-in plant's;
//   - real time: a verdict (ok or DEGRADED on a loaded machine), every step recorded.
// Every test also checks that no FMU unpack folder is left (TMPDIR is the test's own folder while it runs).
// DDS domains 183, 185–189, 197.
#include "../system/process_test.h"
#include "../sdk/columns.h"
#include "dobcsim/config/scenario.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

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
const std::string kFmus = DOBCSIM_TEST_FMU_DIR;
const std::string kScenarios = std::string(DOBCSIM_SOURCE_DIR) + "/scenarios/";

std::vector<std::string> lines_of(const fs::path& p) {
  std::vector<std::string> out;
  std::istringstream in(t::read_file(p));
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::stringstream in(row);
  for (std::string c; std::getline(in, c, ',');) out.push_back(c);
  if (!row.empty() && row.back() == ',') out.push_back("");
  return out;
}

std::vector<double> numbers(const std::vector<std::string>& text) {
  std::vector<double> v;
  for (const auto& c : text) v.push_back(std::stod(c));
  return v;
}

// max_k |a_k − b_k| / max_k |b_k| over the columns named, the worst of them (docs/fmi.md's measure).
double worst_relative_error(const fs::path& a, const fs::path& b, const std::vector<std::string>& names) {
  const auto ca = t::columns(a), cb = t::columns(b);
  double worst = 0.0;
  for (const auto& name : names) {
    const auto xa = numbers(ca.at(name)), xb = numbers(cb.at(name));
    EXPECT_EQ(xa.size(), xb.size()) << name;
    double peak = 0.0, err = 0.0;
    for (std::size_t k = 0; k < std::min(xa.size(), xb.size()); ++k) {
      peak = std::max(peak, std::abs(xb[k]));
      err = std::max(err, std::abs(xa[k] - xb[k]));
    }
    worst = std::max(worst, err / peak);
  }
  return worst;
}

const std::vector<std::string> kStates = {"x1", "x2", "x3", "x4"};

class FmuSystem : public t::ProcessTest {
 protected:
  FmuSystem() : ProcessTest("fmu-system") {}
  void SetUp() override {
    ProcessTest::SetUp();
    // The FMU is unpacked under $TMPDIR (by the runner's check and by the plant): here, so that a leftover is seen.
    const char* old = std::getenv("TMPDIR");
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

  // A scenario including `includes` (paths under scenarios/), `duration` seconds (metrics over its second half),
  // then `extra` (YAML); with `fmu` the FMU's path set to the built test FMU and `fmu_keys` (lines under plant.fmu).
  std::string scenario(const std::string& name, const std::vector<std::string>& includes, double duration,
                       const std::string& extra = "", bool fmu = true, const std::string& fmu_keys = "") const {
    std::ostringstream text;
    text << "include: [";
    for (std::size_t i = 0; i < includes.size(); ++i) text << (i ? ", " : "") << kScenarios << includes[i];
    text << "]\nname: " << name << "\ntime: {duration: " << duration << "}\nmetrics: {window_start: " << duration / 2
         << ", estimate_window: " << duration / 4 << "}\n";
    if (fmu) text << "plant:\n  fmu:\n    path: " << kFmus << "/StateSpace.fmu\n" << fmu_keys;
    text << extra;
    return write(name + ".yaml", text.str());
  }
  t::Completed run(const std::string& scenario, const std::string& out, std::vector<std::string> extra = {}) const {
    std::vector<std::string> args = {kBin + "/dobcsim-run", scenario, "--out", (dir_ / out).string(), "--no-plots", "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    return t::run(args, dir_ / (out + ".log"), 3min);
  }
  std::string file(const std::string& out, const std::string& name) const { return t::read_file(dir_ / out / name); }
  fs::path csv(const std::string& out) const { return dir_ / out / "recording.csv"; }
  nlohmann::json json(const std::string& out, const std::string& name) const { return nlohmann::json::parse(file(out, name)); }
  // The rows of a recording, header first; every step 0..steps−1 once, in order.
  std::vector<std::string> all_steps(const std::string& out, std::size_t steps) const {
    const auto rows = lines_of(csv(out));
    EXPECT_EQ(rows.size(), steps + 1) << out;
    for (std::size_t k = 1; k < rows.size(); ++k) {
      if (cells(rows[k]).at(0) != std::to_string(k - 1)) {
        ADD_FAILURE() << out << ": row " << k << " is not step " << k - 1 << ": " << rows[k];
        break;
      }
    }
    return rows;
  }

  fs::path tmp_;
  std::optional<std::string> old_tmpdir_;
};

TEST_F(FmuSystem, RerunsAreByteIdenticalAndOneProcessGivesTheBytesOfFourInModelExchangeAndCoSimulation) {
  const auto me = scenario("me", {"fmu/a4d_fmu_dobc.yaml"}, 2);
  for (const char* out : {"me-a", "me-b"}) {
    const auto r = run(me, out, {"--domain", "183"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  const auto ip = run(me, "me-ip", {"--in-process"});
  ASSERT_EQ(ip.exit_code, 0) << ip.output;
  all_steps("me-a", 2000);
  const auto rec = file("me-a", "recording.csv");
  EXPECT_EQ(rec, file("me-b", "recording.csv")) << "a rerun over Fast DDS differs";
  EXPECT_EQ(file("me-a", "metrics.json"), file("me-b", "metrics.json")) << "a rerun's metrics differ";
  EXPECT_EQ(rec, file("me-ip", "recording.csv")) << "in one process differs from four";
  EXPECT_EQ(file("me-a", "metrics.json"), file("me-ip", "metrics.json"));
  EXPECT_NE(file("me-a", "scenario.yaml").find(kFmus + "/StateSpace.fmu"), std::string::npos) << "the FMU is the plant";

  // Co-simulation (10 doSteps a sample): the same, and not the model-exchange numbers (it is another interface).
  const auto cs = scenario("cs", {"fmu/a4d_fmu_dobc_cs.yaml"}, 2);
  const auto a = run(cs, "cs-a", {"--domain", "183"});
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const auto b = run(cs, "cs-ip", {"--in-process"});
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const auto c = run(cs, "cs-ip2", {"--in-process"});
  ASSERT_EQ(c.exit_code, 0) << c.output;
  all_steps("cs-a", 2000);
  EXPECT_EQ(file("cs-a", "recording.csv"), file("cs-ip", "recording.csv")) << "co-simulation: in one process differs from four";
  EXPECT_EQ(file("cs-ip", "recording.csv"), file("cs-ip2", "recording.csv")) << "co-simulation: a rerun differs";
  EXPECT_EQ(file("cs-ip", "metrics.json"), file("cs-ip2", "metrics.json"));
  EXPECT_NE(file("cs-a", "recording.csv"), rec);
  EXPECT_LE(worst_relative_error(csv("cs-a"), csv("me-a"), kStates), 1e-5) << "co-simulation, 10 substeps (docs/fmi.md: 3.1e-6)";
}

// scenarios/a4d/timeline.yaml on the FMU: robust 0–1 s, DOBC started at 1 s (takes over), the exosystem's frequency
// changed at 1.5 s, DOBC killed at 2 s (the robust standby takes over). The built-in reference is the same
// timeline on the linear A4D (the FMU's equations: scenarios/fmu/a4d_linear_dobc.yaml's changes).
TEST_F(FmuSystem, ALiveSwapAtTimelineStepsSwitchesExactlyThereAndGivesTheBuiltInPlantsRecording) {
  const std::string timeline =
      "timeline:\n  - {at: 1.0, start: dobc}\n  - {at: 1.5, disturbance: {W: [[0, 8], [-8, 0]], V: [[25, 0]]}}\n"
      "  - {at: 2.0, kill: dobc}\n";
  const auto fmu = scenario("tl", {"a4d/timeline.yaml", "fmu/statespace.yaml"}, 3, timeline);
  const auto builtin = scenario("tl", {"a4d/timeline.yaml"}, 3, "plant: {F01: null, f01: null, U1: null}\n" + timeline, false);
  const auto cs = scenario("tl-cs", {"a4d/timeline.yaml", "fmu/statespace.yaml"}, 3, timeline, true,
                           "    interface: co-simulation\n    substeps: 10\n");
  const auto d = run(fmu, "fmu", {"--domain", "185"});
  ASSERT_EQ(d.exit_code, 0) << d.output;
  const auto ip = run(fmu, "fmu-ip", {"--in-process"});
  ASSERT_EQ(ip.exit_code, 0) << ip.output;
  const auto b = run(builtin, "builtin", {"--in-process"});
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const auto c = run(cs, "cs", {"--in-process"});
  ASSERT_EQ(c.exit_code, 0) << c.output;

  const auto rows = all_steps("fmu", 3000);
  EXPECT_EQ(file("fmu", "recording.csv"), file("fmu-ip", "recording.csv")) << "in one process differs from four";
  for (const char* out : {"fmu", "fmu-ip", "cs"}) {
    const auto m = json(out, "metrics.json");
    ASSERT_EQ(m["switches"].size(), 2u) << out << ": " << m.dump(1);
    EXPECT_EQ(m["switches"][0]["step"], 1000) << out;
    EXPECT_EQ(m["switches"][0]["from"], "robust") << out;
    EXPECT_EQ(m["switches"][0]["to"], "dobc") << out;
    EXPECT_EQ(m["switches"][1]["step"], 2000) << out;
    EXPECT_EQ(m["switches"][1]["from"], "dobc") << out;
    EXPECT_EQ(m["switches"][1]["to"], "robust") << out;
    EXPECT_LT(double(m["switches"][0]["applied_jump_u"]), 1e-9) << out << ": bumpless";
  }
  const auto controller = [&](std::size_t k) { return cells(rows.at(k + 1)).at(12); };
  ASSERT_EQ(cells(rows[0]).at(12), "controller") << rows[0];
  EXPECT_EQ(controller(999), "robust");
  EXPECT_EQ(controller(1000), "dobc");
  EXPECT_EQ(controller(1999), "dobc");
  EXPECT_EQ(controller(2000), "robust");
  // The disturbance changed at step 1500: d differs from the run without the event from there on, not before.
  const auto plain = scenario("plain", {"a4d/timeline.yaml", "fmu/statespace.yaml"}, 3,
                              "timeline:\n  - {at: 1.0, start: dobc}\n  - {at: 2.0, kill: dobc}\n");
  ASSERT_EQ(run(plain, "plain", {"--in-process"}).exit_code, 0);
  const auto dp = t::columns(csv("plain")).at("d1"), df = t::columns(csv("fmu")).at("d1");
  ASSERT_EQ(dp.size(), 3000u);
  EXPECT_EQ(dp[1500], df[1500]) << "d_k at the event's step is w_k's, propagated under the old W";
  EXPECT_NE(dp[1501], df[1501]);
  EXPECT_TRUE(std::equal(dp.begin(), dp.begin() + 1500, df.begin()));

  // docs/fmi.md: model exchange with the scenario's integrator is the built-in plant (0; the bound is 1e-6 of each
  // state's peak); co-simulation with 10 substeps within its input hold's error (3.1e-6).
  const std::vector<std::string> loop = {"x1", "x2", "x3", "x4", "u1", "ucmd1", "d1"};
  EXPECT_LE(worst_relative_error(csv("fmu"), csv("builtin"), loop), 1e-6);
  EXPECT_EQ(t::columns(csv("fmu")).at("controller"), t::columns(csv("builtin")).at("controller"));
  EXPECT_LE(worst_relative_error(csv("cs"), csv("builtin"), kStates), 1e-5);
  const auto mf = json("fmu", "metrics.json"), mb = json("builtin", "metrics.json");
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(double(mf["states"][i]["peak_abs_all"]), double(mb["states"][i]["peak_abs_all"]),
                1e-6 * double(mb["states"][i]["peak_abs_all"]));
  }
}

TEST_F(FmuSystem, SigkillOfTheActiveControllerFailsOverToTheStandbyAndLosesNoStep) {
  const auto s = scenario("sb", {"a4d/standby.yaml", "fmu/statespace.yaml"}, 2);
  const auto r = run(s, "killed", {"--domain", "186", "--fault", "kill:dobc@800"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("controller 'dobc'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("failed over"), std::string::npos) << r.output;
  const auto clean = run(s, "clean", {"--in-process"});
  ASSERT_EQ(clean.exit_code, 0) << clean.output;

  const auto a = all_steps("killed", 2000), b = all_steps("clean", 2000);
  const auto m = json("killed", "metrics.json");
  ASSERT_EQ(m["switches"].size(), 1u) << m.dump(1);
  EXPECT_EQ(m["switches"][0]["from"], "dobc");
  EXPECT_EQ(m["switches"][0]["to"], "robust");
  const int k = m["switches"][0]["step"];
  EXPECT_GE(k, 800);
  ASSERT_LT(k, 2000);
  EXPECT_TRUE(json("clean", "metrics.json")["switches"].empty());
  // Up to the takeover the rows are the undisturbed run's; at step k the plant waited for a command (x_k the
  // same) and took the standby's.
  for (int j = 1; j <= k; ++j) ASSERT_EQ(a[j], b[j]) << "row of step " << j - 1;
  const auto ca = cells(a[k + 1]), cb = cells(b[k + 1]);
  for (std::size_t i = 0; i <= 5; ++i) EXPECT_EQ(ca[i], cb[i]) << "step " << k << ", column " << i;
  EXPECT_EQ(ca.at(12), "robust");
  EXPECT_EQ(cb.at(12), "dobc");
  for (int i = 0; i < 4; ++i) EXPECT_LT(double(m["states"][i]["peak_abs_all"]), 100.0) << "x" << i + 1 << " bounded";
  const auto rj = json("killed", "run.json");
  EXPECT_EQ(rj["plant_loop"]["owner_switches"], 1);
  EXPECT_GT(double(rj["plant_loop"]["last_takeover_ms"]), 0.0);
}

// A standby observer (observer (13) again, `observer: [dob, dob2]`): SIGKILL the one in use and the controller takes
// the standby's estimate of the same step; both compute the same bits, so the loop's x and u are the undisturbed run's.
TEST_F(FmuSystem, SigkillOfTheObserverInUseFallsOverToTheStandbyObserverAndKeepsTheLoopsBytes) {
  const auto s = scenario("obs", {"fmu/a4d_fmu_dobc.yaml"}, 2,
                          "observers:\n  dob2: {kind: disturbance, L: [[0, 0.1255, 0.0008, 0], [0, 0.6470, -0.0019, 0]]}\n"
                          "controllers:\n  dobc: {observer: [dob, dob2]}\n");
  const auto r = run(s, "killed", {"--domain", "187", "--fault", "kill:dob@800"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("fell over to their standby observers"), std::string::npos) << r.output;
  const auto clean = run(s, "clean", {"--in-process"});
  ASSERT_EQ(clean.exit_code, 0) << clean.output;
  all_steps("killed", 2000);
  const auto a = t::columns(csv("killed")), b = t::columns(csv("clean"));
  for (const char* c : {"x1", "x2", "x3", "x4", "u1", "dob2.dhat1"}) EXPECT_EQ(a.at(c), b.at(c)) << c;
  const auto& dhat = a.at("dob.dhat1");
  const auto first_empty = static_cast<std::size_t>(std::find(dhat.begin(), dhat.end(), "") - dhat.begin());
  EXPECT_GE(first_empty, 800u) << "dob was killed once 800 steps were recorded";
  EXPECT_LT(first_empty, 2000u) << "dob's cells end where it was killed";
  EXPECT_TRUE(std::all_of(dhat.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(first_empty, dhat.size())), dhat.end(),
                          [](const std::string& c) { return c.empty(); }));
}

// dobcsim-sweep over the FMU's A[3][2] (the plant's truth; the nominal A0 that the observer knows stays), FMI 3 and FMI 2.
TEST_F(FmuSystem, ASweepOfAnFmuParameterWritesItIntoEachCaseAndACaseFileRunsAsTheSweepRanIt) {
  scenario("fmi3", {"fmu/a4d_fmu_dobc.yaml"}, 2);
  write("fmi2.yaml", "include: fmi3.yaml\nname: fmi2\nplant:\n  fmu:\n    path: " + kFmus +
                         "/StateSpace2.fmu\n    parameters: {m: null, n: null, r: null}\n");  // FMI 2: no structural parameters
  const auto sweep_file = write("sweep.yaml", "scenarios: [fmi3.yaml, fmi2.yaml]\ngrid:\n  plant.fmu.parameters.A[3][2]: [-34.72, -30]\n");
  const auto out = dir_ / "sweep";
  const auto r = t::run({kBin + "/dobcsim-sweep", sweep_file, "--out", out.string(), "--jobs", "2", "--no-plots", "-q"}, dir_ / "sweep.log");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto results = lines_of(out / "results.csv");
  ASSERT_EQ(results.size(), 5u) << t::read_file(out / "results.csv");
  EXPECT_EQ(t::read_file(out / "results.csv").find(",failed,"), std::string::npos);
  const double values[] = {-34.72, -30};
  for (const char* name : {"fmi3", "fmi2"}) {
    for (int p = 0; p < 2; ++p) {
      const std::string id = std::string(name) + "/" + std::to_string(p) + "-0";
      // The case file and the resolved scenario of its run carry the value, in the FMU's A only.
      for (const auto& path : {out / "cases" / (id + ".yaml"), out / "runs" / id / "scenario.yaml"}) {
        const auto sc = dobcsim::config::load_scenario(path.string());
        ASSERT_TRUE(sc.plant.fmu.has_value()) << path;
        const auto& params = sc.plant.fmu->parameters;
        const auto a = std::find_if(params.begin(), params.end(), [](const auto& q) { return q.name == "A"; });
        ASSERT_NE(a, params.end()) << path;
        EXPECT_EQ(a->value(2, 1), values[p]) << path;
        EXPECT_EQ(a->value(2, 0), -0.0111) << path;
        EXPECT_EQ(sc.plant.model.A0(2, 1), -34.72) << path << ": the nominal model is not varied";
      }
      EXPECT_NE(results[static_cast<std::size_t>(p + (std::string(name) == "fmi2" ? 3 : 1))].find(id + "," + name + "," +
                                                                                                  std::to_string(p) + ",0,ok,"),
                std::string::npos)
          << t::read_file(out / "results.csv");
    }
    // Another A, another response.
    const auto m0 = nlohmann::json::parse(t::read_file(out / "runs" / name / "0-0/metrics.json"));
    const auto m1 = nlohmann::json::parse(t::read_file(out / "runs" / name / "1-0/metrics.json"));
    EXPECT_NE(double(m0["states"][0]["peak_abs_all"]), double(m1["states"][0]["peak_abs_all"])) << name;
    EXPECT_NE(double(m0["states"][2]["rms"]), double(m1["states"][2]["rms"])) << name;
  }
  // FMI 2 (scalar A[i,j]) and FMI 3 (an array) give the same numbers for the same value.
  for (std::size_t p = 1; p <= 2; ++p) {
    const auto a = cells(results[p]), b = cells(results[p + 2]);
    EXPECT_TRUE(std::equal(a.begin() + 5, a.end(), b.begin() + 5, b.end())) << results[p] << "\n" << results[p + 2];
  }
  // The unvaried point is the base scenario's run.
  const auto base = run((dir_ / "fmi3.yaml").string(), "base", {"--in-process"});
  ASSERT_EQ(base.exit_code, 0) << base.output;
  EXPECT_EQ(json("base", "metrics.json")["states"], nlohmann::json::parse(t::read_file(out / "runs/fmi3/0-0/metrics.json"))["states"]);
  // A case is exactly the run of its file, in one process and over Fast DDS.
  for (const auto& [mode, extra] : {std::pair{"direct-ip", std::vector<std::string>{"--in-process"}},
                                    std::pair{"direct-dds", std::vector<std::string>{"--domain", "197"}}}) {
    const auto direct = run((out / "cases/fmi3/1-0.yaml").string(), mode, extra);
    ASSERT_EQ(direct.exit_code, 0) << direct.output;
    EXPECT_EQ(file(mode, "metrics.json"), t::read_file(out / "runs/fmi3/1-0/metrics.json")) << mode;
  }
}

TEST_F(FmuSystem, AnActuatorDelayIsVisibleAndGivesTheSameBytesInOneProcessAndInFour) {
  const auto link = [](const char* delay) { return std::string("network:\n  links:\n    controller->plant: {delay: ") + delay + "}\n"; };
  const auto s = scenario("net", {"fmu/a4d_fmu_dobc.yaml"}, 2, link("0.002"));
  const auto d = run(s, "dds", {"--domain", "188"});
  ASSERT_EQ(d.exit_code, 0) << d.output;
  const auto ip = run(s, "ip", {"--in-process"});
  ASSERT_EQ(ip.exit_code, 0) << ip.output;
  const auto none = run(scenario("none", {"fmu/a4d_fmu_dobc.yaml"}, 2), "none", {"--in-process"});
  ASSERT_EQ(none.exit_code, 0) << none.output;
  all_steps("dds", 2000);
  EXPECT_EQ(file("dds", "recording.csv"), file("ip", "recording.csv")) << "in one process differs from four";
  EXPECT_EQ(file("dds", "network.csv"), file("ip", "network.csv"));
  EXPECT_EQ(file("dds", "metrics.json"), file("ip", "metrics.json"));
  const auto m = json("dds", "metrics.json"), m0 = json("none", "metrics.json");
  ASSERT_TRUE(m["network"].contains("controller->plant")) << m["network"].dump(1);
  EXPECT_EQ(double(m["network"]["controller->plant"]["delay_s"]["max"]), 0.002);
  EXPECT_GT(int(m["network"]["controller->plant"]["delivered"]), 1990);
  // Two steps of actuation delay: the transient's peak of q (x3) rises by about 7 %.
  const double q = m["states"][2]["peak_abs_all"], q0 = m0["states"][2]["peak_abs_all"];
  EXPECT_GT(q, 1.03 * q0) << "with the delay " << q << ", without " << q0;
  for (int i = 0; i < 4; ++i) EXPECT_NE(double(m["states"][i]["peak_abs_all"]), double(m0["states"][i]["peak_abs_all"])) << i;

  // A delay inside a step (2.5 ms): the command arrives mid-interval, the FMU's integration restarts there; the
  // built-in plant does the same (docs/networked.md), and model exchange gives its numbers.
  const auto fmu = run(scenario("sub", {"fmu/a4d_fmu_dobc.yaml"}, 2, link("0.0025")), "sub-fmu", {"--in-process"});
  ASSERT_EQ(fmu.exit_code, 0) << fmu.output;
  const auto bi = run(scenario("sub", {"fmu/a4d_linear_dobc.yaml"}, 2, link("0.0025"), false), "sub-builtin", {"--in-process"});
  ASSERT_EQ(bi.exit_code, 0) << bi.output;
  EXPECT_LE(worst_relative_error(csv("sub-fmu"), csv("sub-builtin"), {"x1", "x2", "x3", "x4", "u1"}), 1e-6);
  EXPECT_NE(file("sub-fmu", "recording.csv"), file("ip", "recording.csv")) << "2.5 ms is not 2 ms";
}

TEST_F(FmuSystem, ARealTimeRunCompletesWithAVerdictAndRecordsEveryStep) {
  const auto s = scenario("rt", {"fmu/a4d_fmu_dobc.yaml"}, 1);
  // Its quality depends on the shared machine: judged and reported; ok or DEGRADED (accepted), never failed.
  const auto r = run(s, "rt", {"--domain", "189", "--realtime", "--accept-degraded"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  all_steps("rt", 1000);
  const auto j = json("rt", "run.json");
  EXPECT_EQ(j["mode"], "realtime");
  const std::string verdict = j["quality"]["verdict"];
  EXPECT_TRUE(verdict == "ok" || verdict == "degraded") << j["quality"].dump(1);
  EXPECT_NE(r.output.find(verdict == "ok" ? "[rt] OK: " : "[rt] DEGRADED (accepted): "), std::string::npos) << r.output;
  EXPECT_EQ(j["rows"], 1000);
  EXPECT_GT(int(j["plant_loop"]["samples"]), 0);
  EXPECT_GT(double(j["wall_seconds"]), 0.95) << "paced by the wall clock at 1/h";
  EXPECT_TRUE(fs::exists(dir_ / "rt" / "metrics.json"));
}

}  // namespace
