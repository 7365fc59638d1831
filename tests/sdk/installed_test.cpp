// The package as installed (test sdk.install: `cmake --install` of this build to DOBCSIM_STAGE): an example's
// scenarios copied out of the tree, unchanged, load with the installed dobcsim-run, which finds their
// `include: [a4d/dobc.yaml]` in its own share/dobcsim/scenarios, also when the prefix is moved; the networked study
// runs from bin/dobcsim-networked-study on the installed data.
#include "../system/process_test.h"

#include <gtest/gtest.h>

#include <cstdlib>

namespace dobcsim {
namespace {
namespace fs = std::filesystem;

const fs::path kStage = DOBCSIM_STAGE;
const fs::path kExamplesBin = DOBCSIM_EXAMPLES_BIN;

class Installed : public testing::ProcessTest {
 protected:
  Installed() : ProcessTest("installed", false) {}
  void SetUp() override {
    ProcessTest::SetUp();
    ::unsetenv("DOBCSIM_PATH");  // the installed default alone, whatever the environment of the test says
    ASSERT_TRUE(fs::exists(kStage / "bin/dobcsim-run")) << "not installed (test sdk.install)";
  }
  testing::Completed run(std::vector<std::string> args, const std::string& log) {
    return testing::run(std::move(args), dir_ / (log + ".log"));
  }
  // A 0.5 s A4D DOBC scenario in dir_/<folder>/<name>.yaml that includes `include` by the search path.
  std::string short_scenario(const std::string& folder, const std::string& name, const std::string& include) {
    fs::create_directories(dir_ / folder);
    return write(folder + "/" + name + ".yaml", "include: [" + include + "]\nname: " + name + "\ntime: {duration: 0.5}\n"
                                                "metrics: {window_start: 0.25, estimate_window: 0.125}\n");
  }
};

TEST_F(Installed, TheExamplesAndTheStudyAreInstalled) {
  for (const char* f : {"share/dobcsim/examples/saturated_dobc/scenarios/a4d_saturated.yaml",
                        "share/dobcsim/examples/saturated_dobc/saturated_dobc.cpp", "share/dobcsim/scenarios/a4d/dobc.yaml",
                        "share/dobcsim/scenarios/networked/delay_sensor.yaml"}) {
    EXPECT_TRUE(fs::is_regular_file(kStage / f)) << f;
  }
  const auto study = fs::status(kStage / "bin/dobcsim-networked-study");
  EXPECT_TRUE(fs::is_regular_file(study)) << "bin/dobcsim-networked-study";
  EXPECT_NE(study.permissions() & fs::perms::owner_exec, fs::perms::none) << "bin/dobcsim-networked-study is not executable";
}

// The saturated-DOBC example's scenarios, copied as they are to a folder of their own: the installed runner loads
// them, and the user's component (its --check) loads them with the runner's include path.
TEST_F(Installed, AnExampleCopiedOutOfTheTreeLoadsWithTheInstalledRunner) {
  ASSERT_TRUE(fs::exists(kExamplesBin / "saturated_dobc/saturated-dobc")) << "not built (test sdk.example.saturated_dobc.build)";
  const fs::path copied = dir_ / "copied";
  fs::create_directories(copied);
  std::vector<std::string> args = {(kStage / "bin/dobcsim-run").string(), "--check"};
  for (const char* f : {"a4d_saturated.yaml", "a4d_swap.yaml"}) {
    fs::copy_file(fs::path(DOBCSIM_SOURCE_DIR) / "examples/saturated_dobc/scenarios" / f, copied / f);
    ASSERT_NE(testing::read_file(copied / f).find("\ninclude: [a4d/dobc.yaml]"), std::string::npos)
        << f << " does not include a4d/dobc.yaml by the search path";
    args.push_back((copied / f).string());
  }
  args.insert(args.end(), {"--component-path", (kExamplesBin / "saturated_dobc").string()});
  const auto r = run(args, "check");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("[a4d-saturated-dobc] OK: " + (copied / "a4d_saturated.yaml").string() +
                          " loads and its components pass their checks"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("[a4d-swap-to-saturated] OK: "), std::string::npos) << r.output;
}

// From any folder: include: [a4d/dobc.yaml] runs (in process, 0.5 s); a missing one names the installed folder.
TEST_F(Installed, AnIncludeOfTheInstalledScenariosWorksFromAnyFolder) {
  const auto mine = short_scenario("anywhere", "mine", "a4d/dobc.yaml");
  const auto r = run({(kStage / "bin/dobcsim-run").string(), mine, "--out", (dir_ / "out").string(), "--in-process",
                      "--no-plots", "-q"},
                     "run");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("[mine] OK: completed 500 steps"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "out/metrics.json"));

  const auto bad = short_scenario("anywhere", "bad", "a4d/nope.yaml");
  const auto e = run({(kStage / "bin/dobcsim-run").string(), "--check", bad, "--include-path", (dir_ / "lib").string()}, "bad");
  EXPECT_EQ(e.exit_code, 2) << e.output;
  EXPECT_NE(e.output.find(bad + ":1:11: include[1]: included file 'a4d/nope.yaml' does not exist; looked in, in order: " +
                          (dir_ / "anywhere").string() + " (the including file's folder), " + (dir_ / "lib").string() +
                          " (--include-path), " + (kStage / "share/dobcsim/scenarios").string() + " (the installed scenarios);"),
            std::string::npos)
      << e.output;
}

// The prefix moved elsewhere (bin/dobcsim-run and share/dobcsim/scenarios only): it finds the scenarios relative to
// itself, not where it was installed.
TEST_F(Installed, AMovedPrefixFindsItsOwnScenarios) {
  const fs::path moved = dir_ / "moved";
  fs::create_directories(moved / "bin");
  std::error_code ec;
  fs::create_hard_link(kStage / "bin/dobcsim-run", moved / "bin/dobcsim-run", ec);  // 175 MB: linked where it can be
  if (ec) fs::copy_file(kStage / "bin/dobcsim-run", moved / "bin/dobcsim-run");
  fs::create_directories(moved / "share/dobcsim");
  fs::copy(kStage / "share/dobcsim/scenarios", moved / "share/dobcsim/scenarios", fs::copy_options::recursive);

  const auto mine = short_scenario("anywhere", "mine", "a4d/dobc.yaml");
  const auto r = run({(moved / "bin/dobcsim-run").string(), "--check", mine}, "moved");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto bad = short_scenario("anywhere", "bad", "a4d/nope.yaml");
  const auto e = run({(moved / "bin/dobcsim-run").string(), "--check", bad}, "moved-bad");
  EXPECT_EQ(e.exit_code, 2) << e.output;
  EXPECT_NE(e.output.find(", " + (moved / "share/dobcsim/scenarios").string() + " (the installed scenarios);"), std::string::npos)
      << e.output;
  EXPECT_EQ(e.output.find(kStage.string()), std::string::npos) << "looked in the old prefix:\n" << e.output;
}

// bin/dobcsim-networked-study takes the dobcsim-sweep beside it and the installed sweep files, and builds nothing
// (--list: each sweep's cases, nothing run).
TEST_F(Installed, TheNetworkedStudyRunsFromTheInstalledPackage) {
  const auto r = run({(kStage / "bin/dobcsim-networked-study").string(), "--list"}, "study");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("sweep: " + (kStage / "bin/dobcsim-sweep").string() + "\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sweeps: " + (kStage / "share/dobcsim/scenarios/networked").string() + "\n"), std::string::npos)
      << r.output;
  for (const char* source : {"/scenarios/", "/build/bin/"}) {
    EXPECT_EQ(r.output.find(std::string(DOBCSIM_SOURCE_DIR) + source), std::string::npos) << "used the source tree:\n" << r.output;
  }
}

}  // namespace
}  // namespace dobcsim
