// Issue 13, "nothing lost, nothing silent", at the dobcsim-run command line: a run that cannot keep its data fails
// and says which file and why; bad options and scenario mistakes are errors (exit 2) naming the option or file,
// the value and what was expected. In-process runs: no DDS domain needed.
#include "../runtime/test_support.h"
#include "subprocess.h"
#include "dobcsim/util/exit_codes.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sys/mount.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace dobcsim {
namespace {
namespace fs = std::filesystem;

const std::string kRun = std::string(DOBCSIM_BIN_DIR) + "/dobcsim-run";

class NothingLost : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::fresh_dir("lost"); }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  /// A scenario in the test folder that includes a4d/<base> and shortens it to `duration` seconds.
  std::string scenario(const std::string& file, const std::string& base, double duration, const std::string& extra = "") {
    const auto path = dir_ / file;
    std::ofstream(path) << "include: " << testing::a4d(base) << "\ntime: {duration: " << duration
                        << "}\nmetrics: {window_start: " << duration / 2 << ", estimate_window: " << duration / 4 << "}\n"
                        << extra;
    return path.string();
  }
  testing::Completed run(std::vector<std::string> args, const std::string& log = "run.log") {
    args.insert(args.begin(), kRun);
    return testing::run(args, dir_ / log);
  }
  fs::path dir_;
};

/// A tmpfs mounted for the test's lifetime (unmounted even when the test fails).
struct Tmpfs {
  fs::path at;
  std::string error;  ///< why it could not be mounted; empty when mounted
  Tmpfs(fs::path dir, const std::string& options) : at(std::move(dir)) {
    fs::create_directories(at);
    if (::geteuid() != 0) {
      error = "not root (mounting a tmpfs needs CAP_SYS_ADMIN)";
    } else if (::mount("tmpfs", at.c_str(), "tmpfs", 0, options.c_str()) != 0) {
      error = std::string("mount -t tmpfs -o ") + options + " failed: " + std::strerror(errno);
    }
  }
  ~Tmpfs() {
    if (error.empty()) ::umount2(at.c_str(), MNT_DETACH);
  }
  Tmpfs(const Tmpfs&) = delete;
  Tmpfs& operator=(const Tmpfs&) = delete;
};

std::size_t lines(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

TEST_F(NothingLost, AFullDiskFailsTheRunNamesTheFileAndLeavesNoCompleteLookingRecording) {
  const Tmpfs tiny(dir_ / "tiny", "size=300k");
  if (!tiny.error.empty()) GTEST_SKIP() << "skipped: " << tiny.error;
  // 3000 rows of about 300 bytes: about 1 MB, far more than the 300 kB of the file system.
  const auto s = scenario("full.yaml", "dobc.yaml", 3.0);
  const auto out = tiny.at / "out";
  const auto r = run({s, "--out", out.string(), "--in-process", "--no-plots", "-q"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("FAILED"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(std::strerror(ENOSPC)), std::string::npos) << r.output;
  EXPECT_NE(r.output.find((out / "recording.csv.partial").string()), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "recording.csv")) << "a cut recording carries the final name";
  EXPECT_FALSE(fs::exists(out / "metrics.json")) << "metrics of a recording that was not kept";
  if (fs::exists(out / "recording.csv.partial")) {
    const auto csv = testing::read_file(out / "recording.csv.partial");
    EXPECT_LT(lines(csv), 3001u);
    if (!csv.empty()) {
      EXPECT_EQ(csv.back(), '\n') << "a torn row was left";
    }
  }
  if (fs::exists(out / "run.json")) {  // it may fit in the space a cut-off row gave back
    EXPECT_EQ(nlohmann::json::parse(testing::read_file(out / "run.json"))["status"], "failed");
  }
  for (const auto& e : fs::directory_iterator(out)) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
}

TEST_F(NothingLost, APlottingFailureListsOnlyTheDataFilesVerifiedWritten) {
  // In one process no service executable is needed; --bin-dir points dobcsim-plot at nothing.
  const auto r = run({scenario("plot.yaml", "dobc.yaml", 0.5), "--out", (dir_ / "p").string(), "--in-process", "-q",
                      "--bin-dir", (dir_ / "nowhere").string()});
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("plotting failed (verified written: recording.csv, metrics.json, run.json)"), std::string::npos)
      << r.output;
  EXPECT_EQ(lines(testing::read_file(dir_ / "p/recording.csv")), 501u);
  // The loader's size limit relies on an upper estimate of this file: it must not be below the real size.
  const auto real = fs::file_size(dir_ / "p/recording.csv");
  const auto estimate = config::estimated_recording_bytes(config::load_scenario((dir_ / "plot.yaml").string()));
  EXPECT_LE(real, estimate);
  EXPECT_GT(2 * real, estimate) << "so loose an estimate refuses runs that would fit";
  EXPECT_EQ(nlohmann::json::parse(testing::read_file(dir_ / "p/run.json"))["status"], "ok");
}

struct BadFault {
  const char* value;
  const char* expected;  // what the message must say was expected
};

TEST_F(NothingLost, BadFaultValuesAreErrorsNamingTheOptionTheValueAndWhatWasExpected) {
  const auto s = scenario("f.yaml", "dobc.yaml", 0.5);  // 500 steps
  for (const auto& [value, expected] : {BadFault{"kill:dob@x", "not a whole number of steps"},
                                        BadFault{"kill:dob@1e3", "not a whole number of steps"},
                                        BadFault{"stop:dob@-5", "not a whole number of steps"},
                                        BadFault{"kill:dob@", "not a whole number of steps"},
                                        BadFault{"kill:nobody@10", "no component 'nobody'; expected one of plant, disturbance, dob, dobc"},
                                        BadFault{"kill:dob@501", "past the end of scenario 'a4d-dobc'"},
                                        BadFault{"kill:dob@501", "expected 0..500"}}) {
    const auto out = dir_ / "out";
    const auto r = run({s, "--out", out.string(), "--in-process", "--no-plots", "-q", "--fault", value});
    EXPECT_EQ(r.exit_code, 2) << value << "\n" << r.output;
    EXPECT_NE(r.output.find("--fault"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(std::string("'") + value + "'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << value << ": a run was started";
  }
}

TEST_F(NothingLost, OutputFolderMistakesAreErrorsAndNothingIsWritten) {
  const auto a = scenario("a.yaml", "dobc.yaml", 0.5);
  const auto before = testing::read_file(a);

  const auto empty = run({a, "--out", "", "--in-process", "--no-plots", "-q"}, "empty.log");
  EXPECT_EQ(empty.exit_code, 2) << empty.output;
  EXPECT_NE(empty.output.find("--out '': expected a folder"), std::string::npos) << empty.output;

  const auto here = run({a, "--out", dir_.string() + "/", "--in-process", "--no-plots", "-q"}, "here.log");
  EXPECT_EQ(here.exit_code, 2) << here.output;
  EXPECT_NE(here.output.find("is the folder of the input scenario " + a), std::string::npos) << here.output;
  EXPECT_FALSE(fs::exists(dir_ / "scenario.yaml"));
  EXPECT_FALSE(fs::exists(dir_ / "recording.csv.partial"));

  // Both are named a4d-dobc: with several scenarios each run writes <out>/<name>.
  const auto b = scenario("b.yaml", "dobc.yaml", 1.0);
  const auto twice = run({a, b, "--out", (dir_ / "cmp").string(), "--in-process", "--no-plots", "-q"}, "twice.log");
  EXPECT_EQ(twice.exit_code, 2) << twice.output;
  EXPECT_NE(twice.output.find(a + " and " + b + " both have name 'a4d-dobc'"), std::string::npos) << twice.output;
  EXPECT_FALSE(fs::exists(dir_ / "cmp"));
  EXPECT_EQ(testing::read_file(a), before);
}

TEST_F(NothingLost, TooManyStepsAreRefusedBeforeAnythingRuns) {
  // h = 1 ns for 10^7 s: 10^16 steps, which used to run until killed.
  const auto s = dir_ / "long.yaml";
  std::ofstream(s) << "include: " << testing::a4d("dobc.yaml") << "\ntime: {step: 1e-9, duration: 1e7}\n";
  const auto r = testing::run({kRun, s.string(), "--out", (dir_ / "long").string(), "--in-process", "--no-plots", "-q"},
                              dir_ / "long.log", std::chrono::seconds(60));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("long.yaml:2:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("time.duration"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("at most 100000000"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "long"));
}

// dobcsim-design: a decay rate that is not a finite number ≥ 0 is a usage error (exit 2) saying what was expected,
// not a solver's exit code with a 309-digit bound, and NaN is not silently ignored.
TEST_F(NothingLost, BadDecayRatesOfTheDesignToolAreErrorsSayingWhatWasExpected) {
  const std::string design = std::string(DOBCSIM_BIN_DIR) + "/dobcsim-design";
  for (const char* opt : {"--alpha-k", "--alpha-l"}) {
    for (const char* value : {"-1", "inf", "nan", "1e400", "x"}) {
      const auto r = testing::run({design, testing::a4d("dobc.yaml"), opt, value}, dir_ / "design.log");
      EXPECT_EQ(r.exit_code, 2) << opt << " " << value << "\n" << r.output;
      EXPECT_NE(r.output.find(std::string("'") + value + "' is not a decay rate: expected a finite number α with 0 ≤ α ≤ 1e6"),
                std::string::npos)
          << r.output;
      EXPECT_EQ(r.output.find("179769313486231570814527423731704356798070567525844996598917476803157260780028538760589558632766878171540458953514382464234321326889464182768467546703537516986049910576551282076245490090389328944075868508455133942304583236903222948165808559332123348274797826204144723168738177180919299881250404026184124858368"),
                std::string::npos);
    }
  }
}

// A loop that diverges fails at the step where the plant finds it; the recording keeps every step before it, the rows
// of the components' last partial batches included (they are sent as the components stop, after the verdict), in
// one process and over Fast DDS alike.
TEST_F(NothingLost, ADivergedRunKeepsEveryStepBeforeTheFailure) {
  const auto s = scenario("diverging.yaml", "dobc.yaml", 20.0,
                          "network:\n  links:\n    controller->plant: {delay: 0.011}\nrun: {divergence_limit: 1000}\n");
  for (const std::string mode : {"in-process", "distributed"}) {
    std::vector<std::string> args = {s, "--out", (dir_ / mode).string(), "--no-plots", "-q"};
    if (mode == "in-process") args.push_back("--in-process");
    else args.insert(args.end(), {"--domain", "190"});
    const auto r = run(args, mode + ".log");
    ASSERT_EQ(r.exit_code, kExitFailed) << r.output;
    const auto j = nlohmann::json::parse(testing::read_file(dir_ / mode / "run.json"));
    const auto failed_at = j["failed_at"]["step"].get<std::uint64_t>();
    // Row k holds u_k, which the plant reports with sample k + 1: the last complete row is failed_at − 1.
    EXPECT_EQ(j["rows"].get<std::uint64_t>(), failed_at) << j.dump(1);
    const auto csv = testing::read_file(dir_ / mode / "recording.csv");
    EXPECT_EQ(static_cast<std::uint64_t>(std::count(csv.begin(), csv.end(), '\n')), failed_at + 1) << "header and rows 0.." << failed_at - 1;
    EXPECT_NE(j["verdict"].get<std::string>().find("the recording keeps steps 0–" + std::to_string(failed_at - 1) + " of 20000"),
              std::string::npos) << j.dump(1);
  }
  EXPECT_EQ(testing::read_file(dir_ / "in-process/recording.csv"), testing::read_file(dir_ / "distributed/recording.csv"));
}

}  // namespace
}  // namespace dobcsim
