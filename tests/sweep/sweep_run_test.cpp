// dobcsim-sweep as a user runs it: local runs, resume, slices and gather, distributed mode, interruption, failures.
#include "../system/process_test.h"

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <sstream>
#include <thread>

namespace dobcsim {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;
const std::string kBin = DOBCSIM_BIN_DIR;

class Sweep : public testing::ProcessTest {
 protected:
  Sweep() : ProcessTest("sweep") {}
  // 2 s runs of the uncertain A4D under both controllers (scenarios/sweeps), `body` appended to the sweep file.
  std::string sweep_file(const std::string& name, const std::string& body) {
    for (const char* law : {"robust", "dobc"}) {
      write(std::string("short-") + law + ".yaml", "include: " + testing::source_dir() + "/scenarios/sweeps/" + law +
                                                        ".yaml\ntime: {duration: 2}\nmetrics: {window_start: 1, estimate_window: 0.5}\n");
    }
    return write(name, "scenarios: [short-robust.yaml, short-dobc.yaml]\n" + body);
  }
  testing::Completed sweep(std::vector<std::string> args, const std::string& log) {
    args.insert(args.begin(), kBin + "/dobcsim-sweep");
    return testing::run(args, dir_ / log);
  }
  static std::string draws(int count) {
    return "seed: 9\nsample:\n  count: " + std::to_string(count) +
           "\n  keys:\n    plant.f01[1].seed: {integers: [1, 1000000]}\n    disturbance.w0[2]: {uniform: [-1, 1]}\n";
  }
};

TEST_F(Sweep, LocalRunsAreTheRunsOfTheirCaseFilesAndAResumeRedoesOnlyWhatIsNew) {
  const auto file = sweep_file("s.yaml", draws(3));
  const auto out = dir_ / "out";
  const auto r = sweep({file, "--out", out.string(), "--jobs", "2", "--no-plots"}, "first.log");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto csv = testing::read_file(out / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7) << csv;
  EXPECT_EQ(csv.find(",failed,"), std::string::npos) << csv;
  EXPECT_FALSE(fs::exists(out / "runs/a4d-dobc/0-1/recording.csv")) << "recordings are not kept by default";
  // A case is exactly the run of its scenario file.
  const auto direct = testing::run({kBin + "/dobcsim-run", (out / "cases/a4d-dobc/0-1.yaml").string(), "--out",
                                    (dir_ / "direct").string(), "--in-process", "--no-plots", "-q"},
                                   dir_ / "direct.log");
  ASSERT_EQ(direct.exit_code, 0) << direct.output;
  EXPECT_EQ(testing::read_file(dir_ / "direct/metrics.json"), testing::read_file(out / "runs/a4d-dobc/0-1/metrics.json"));
  // The seed of F(t) reached the plant: another draw, another response.
  EXPECT_NE(testing::read_file(out / "runs/a4d-robust/0-0/metrics.json"), testing::read_file(out / "runs/a4d-robust/0-1/metrics.json"));

  const auto again = sweep({file, "--out", out.string(), "--jobs", "2", "--no-plots"}, "again.log");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("0/0 runs · 0 failed · 6 resumed"), std::string::npos) << again.output;
  EXPECT_EQ(testing::read_file(out / "results.csv"), csv);

  const auto more = sweep({sweep_file("s.yaml", draws(4)), "--out", out.string(), "--jobs", "2", "--no-plots"}, "more.log");
  ASSERT_EQ(more.exit_code, 0) << more.output;
  EXPECT_NE(more.output.find("2/2 runs · 0 failed · 6 resumed"), std::string::npos) << more.output;
  const auto csv4 = testing::read_file(out / "results.csv");
  EXPECT_EQ(std::count(csv4.begin(), csv4.end(), '\n'), 9);
  EXPECT_NE(csv4.find(csv.substr(csv.find('\n') + 1, 40)), std::string::npos) << "the first draws changed";
}

TEST_F(Sweep, SlicesGatheredAndDistributedRunsGiveTheBytesOfOneLocalInProcessSweep) {
  const auto file = sweep_file("s.yaml", draws(2));
  ASSERT_EQ(sweep({file, "--out", (dir_ / "one").string(), "--jobs", "2", "--no-plots", "-q"}, "one.log").exit_code, 0);
  for (const char* slice : {"0/3", "1/3", "2/3"}) {
    const auto r = sweep({file, "--out", (dir_ / "sliced").string(), "--jobs", "1", "--no-gather", "--slice", slice, "-q"},
                         std::string("slice-") + slice[0] + ".log");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "sliced/results.csv"));
  }
  const auto g = sweep({file, "--out", (dir_ / "sliced").string(), "--gather", "--no-plots"}, "gather.log");
  ASSERT_EQ(g.exit_code, 0) << g.output;
  EXPECT_EQ(testing::read_file(dir_ / "sliced/results.csv"), testing::read_file(dir_ / "one/results.csv"));
  EXPECT_EQ(testing::read_file(dir_ / "sliced/summary.csv"), testing::read_file(dir_ / "one/summary.csv"));

  const auto dist = sweep_file("d.yaml", "mode: distributed\n" + draws(2));
  const auto d = sweep({dist, "--out", (dir_ / "dist").string(), "--jobs", "2", "--domain", "170", "--no-plots", "-q"}, "dist.log");
  ASSERT_EQ(d.exit_code, 0) << d.output;
  EXPECT_EQ(testing::read_file(dir_ / "dist/results.csv"), testing::read_file(dir_ / "one/results.csv"))
      << "a distributed lockstep run must give the bytes of the in-process run";

  const auto bad = sweep({file, "--out", (dir_ / "x").string(), "--slice", "3/3"}, "bad-slice.log");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("expected I/N with 0 ≤ I < N"), std::string::npos) << bad.output;
}

TEST_F(Sweep, AnInterruptedSweepKeepsWhatWasDoneAndTheNextOneResumes) {
  const auto file = sweep_file("s.yaml", draws(6));
  const auto out = dir_ / "out";
  {
    testing::Child child({kBin + "/dobcsim-sweep", file, "--out", out.string(), "--jobs", "1", "--no-plots"}, dir_ / "first.log");
    const auto deadline = std::chrono::steady_clock::now() + 120s;
    while (!fs::exists(out / "runs/a4d-robust/0-1/done") && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(20ms);
    ASSERT_TRUE(fs::exists(out / "runs/a4d-robust/0-1/done"));
    ::kill(child.pid(), SIGINT);
    EXPECT_EQ(child.wait(30s), 130) << testing::read_file(dir_ / "first.log");
  }
  const auto log = testing::read_file(dir_ / "first.log");
  EXPECT_NE(log.find("interrupted (signal 2)"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out / "results.csv"));
  const auto r = sweep({file, "--out", out.string(), "--jobs", "2", "--no-plots"}, "second.log");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto at = r.output.find(" resumed");
  ASSERT_NE(at, std::string::npos) << r.output;
  EXPECT_GE(std::stoi(r.output.substr(r.output.rfind(' ', at - 1) + 1)), 2) << r.output;
  const auto csv = testing::read_file(out / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 13);
  EXPECT_EQ(csv.find(",missing,"), std::string::npos) << csv;
}

TEST_F(Sweep, ACaseThatCannotRunIsListedWithItsErrorAndTheOthersComplete) {
  // h = 0.3 s does not divide T = 2 s: those cases are refused by dobcsim-run, naming the key.
  const auto file = sweep_file("s.yaml", "grid:\n  time.step: [0.001, 0.3]\n");
  const auto out = dir_ / "out";
  const auto r = sweep({file, "--out", out.string(), "--jobs", "2"}, "run.log");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("INCOMPLETE: 2 ok, 2 failed, 0 missing"), std::string::npos) << r.output;
  const auto md = testing::read_file(out / "summary.md");
  EXPECT_NE(md.find("a4d-robust/1-0: failed"), std::string::npos) << md;
  // The refused case's line quotes dobcsim-run's own error line from its log, naming the key.
  EXPECT_NE(md.find("no verdict; its log says: \"dobcsim-run: "), std::string::npos) << md;
  EXPECT_NE(md.find("time"), std::string::npos) << md;
  EXPECT_NE(r.output.find("its log says: \"dobcsim-run: "), std::string::npos) << r.output;
  const auto csv = testing::read_file(out / "results.csv");
  EXPECT_NE(csv.find("a4d-dobc/1-0,a4d-dobc,1,0,failed,0.3,"), std::string::npos) << csv;
  // The plots of what did complete are drawn, and the worst case of each scenario is run again with its plots.
  EXPECT_TRUE(fs::exists(out / "distributions.png")) << testing::read_file(out / "plots.log");
  EXPECT_TRUE(fs::exists(out / "worst/a4d-dobc/states.png"));
  EXPECT_TRUE(fs::exists(out / "worst/a4d-robust/recording.csv"));

  const auto bad = sweep({write("bad.yaml", "scenarios: [short-dobc.yaml]\ngrid:\n  plant.B0: [1]\n"), "--out", (dir_ / "b").string()},
                         "bad.log");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("bad.yaml:3:"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir_ / "b")) << "nothing is started or written for a bad sweep file";
  const auto help = sweep({"--help"}, "help.log");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("--executor"), std::string::npos);
}

// A one-key grid of a variable written into two entries of W (set:), with draws: the case files have both entries,
// by_point.csv has each point's statistics over its draws, summary.md says along the key which is smaller, and
// dobcsim-plot draws lines.png with the key and its unit on the x axes.
TEST_F(Sweep, AOneKeyGridOfATiedVariableAnswersAlongItsKeyInTablesAndALinePlot) {
  const auto file = sweep_file("s.yaml", draws(2) + "grid:\n  omega: [2, 5]\nset:\n  disturbance.W[1][2]: omega\n"
                                                    "  disturbance.W[2][1]: -omega\nunits: {omega: rad/s}\n");
  const auto out = dir_ / "out";
  const auto r = sweep({file, "--out", out.string(), "--jobs", "2", "-q"}, "s.log");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto case_text = testing::read_file(out / "cases/a4d-dobc/0-1.yaml");
  EXPECT_NE(case_text.find("  W:\n    - [0, 2]\n    - [-2, 0]\n"), std::string::npos) << case_text;
  const auto points = testing::read_file(out / "by_point.csv");
  EXPECT_EQ(points.substr(0, points.find('\n')), "scenario,point,omega,metric,runs,n,mean,q05,q50,q95");
  EXPECT_NE(points.find("\na4d-dobc,1,5,x1.peak,2,2,"), std::string::npos) << points;
  const auto results = testing::read_file(out / "results.csv");
  EXPECT_NE(results.find(",status,omega,plant.f01[1].seed,disturbance.w0[2],disturbance.W[1][2],disturbance.W[2][1],"), std::string::npos) << results;
  const auto paired = testing::read_file(out / "by_point_paired.csv");
  EXPECT_NE(paired.find("\na4d-robust,a4d-dobc,0,2,x1.peak,2,"), std::string::npos) << paired;
  const auto md = testing::read_file(out / "summary.md");
  EXPECT_NE(md.find("x1.peak vs `a4d-dobc` along `omega` [rad/s]: `a4d-dobc` smaller at every value (2 … 5)"), std::string::npos) << md;
  ASSERT_TRUE(fs::exists(out / "lines.png")) << testing::read_file(out / "plots.log");
  const auto described = testing::read_file(out / "plots.json");
  EXPECT_NE(described.find("\"xlabel\": \"omega [rad/s]\""), std::string::npos) << described;
  EXPECT_NE(described.find("q05\u2013q95"), std::string::npos) << "the band over the draws is in the legend: " << described;
  EXPECT_NE(testing::read_file(out / "sweep.json").find("\"key\": \"omega\""), std::string::npos);
}

// --worst-metric is checked for its form before anything runs, and one no run has is a problem, not a silent OK.
TEST_F(Sweep, AWorstMetricThatNoRunHasIsAnErrorNotASilentOk) {
  const auto file = sweep_file("s.yaml", "grid:\n  disturbance.w0[1]: [1]\n");
  const auto form = sweep({file, "--out", (dir_ / "a").string(), "--worst-metric", "x1"}, "a.log");
  EXPECT_EQ(form.exit_code, 2) << form.output;
  EXPECT_NE(form.output.find("--worst-metric 'x1': expected SIGNAL.peak"), std::string::npos) << form.output;
  const auto none = sweep({file, "--out", (dir_ / "b").string(), "--worst-metric", "x9.peak", "-q"}, "b.log");
  EXPECT_EQ(none.exit_code, 1) << none.output;
  EXPECT_NE(none.output.find("--worst-metric 'x9.peak' is no metric of these runs (they have: x1.peak"), std::string::npos) << none.output;
  EXPECT_EQ(none.output.find("] OK:"), std::string::npos) << none.output;
}

// The pids of `parent`'s children whose command line has `word` (a sweep's workers: "--serve").
std::vector<pid_t> children_with(pid_t parent, const std::string& word) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = testing::read_file(e.path() / "stat");
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    std::string cmdline = testing::read_file(e.path() / "cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (ppid == parent && cmdline.find(word) != std::string::npos) out.push_back(static_cast<pid_t>(std::stoi(name)));
  }
  return out;
}

// In-process sweeps run their cases in --jobs workers (dobcsim-run --serve): the same bytes as a dobcsim-run per
// case, with no recording.csv written unless --keep-recordings (then the same bytes as the run's own).
TEST_F(Sweep, WorkersGiveTheBytesOfAProcessPerRunAndKeepRecordingsOnlyWhenAsked) {
  const auto file = sweep_file("s.yaml", draws(3));
  ASSERT_EQ(sweep({file, "--out", (dir_ / "ppr").string(), "--jobs", "2", "--no-plots", "-q", "--process-per-run"}, "ppr.log").exit_code, 0);
  ASSERT_EQ(sweep({file, "--out", (dir_ / "nr").string(), "--jobs", "2", "--no-plots", "-q"}, "nr.log").exit_code, 0);
  const auto w = sweep({file, "--out", (dir_ / "w").string(), "--jobs", "2", "--no-plots", "--keep-recordings"}, "w.log");
  ASSERT_EQ(w.exit_code, 0) << w.output;
  for (const char* f : {"results.csv", "summary.csv", "summary.md", "by_point.csv"}) {
    EXPECT_EQ(testing::read_file(dir_ / "w" / f), testing::read_file(dir_ / "ppr" / f)) << f;
    EXPECT_EQ(testing::read_file(dir_ / "nr" / f), testing::read_file(dir_ / "ppr" / f)) << f << ": without recordings";
  }
  for (const char* c : {"a4d-robust/0-0", "a4d-dobc/0-2"}) {
    EXPECT_EQ(testing::read_file(dir_ / "w/runs" / c / "metrics.json"), testing::read_file(dir_ / "ppr/runs" / c / "metrics.json")) << c;
    EXPECT_EQ(testing::read_file(dir_ / "nr/runs" / c / "metrics.json"), testing::read_file(dir_ / "ppr/runs" / c / "metrics.json")) << c;
    EXPECT_FALSE(fs::exists(dir_ / "ppr/runs" / c / "recording.csv")) << c;
    EXPECT_FALSE(fs::exists(dir_ / "nr/runs" / c / "recording.csv")) << c;
    EXPECT_FALSE(fs::exists(dir_ / "nr/runs" / c / "recording.csv.partial")) << c;
    const auto direct = testing::run({kBin + "/dobcsim-run", (dir_ / "w/cases" / (std::string(c) + ".yaml")).string(), "--out",
                                      (dir_ / "direct" / c).string(), "--in-process", "--no-plots", "-q"},
                                     dir_ / "direct.log");
    ASSERT_EQ(direct.exit_code, 0) << direct.output;
    EXPECT_EQ(testing::read_file(dir_ / "w/runs" / c / "recording.csv"), testing::read_file(dir_ / "direct" / c / "recording.csv")) << c;
    // Each case's messages are in its own run.log, as from a dobcsim-run of its own.
    EXPECT_NE(testing::read_file(dir_ / "w/runs" / c / "run.log").find("OK: completed"), std::string::npos) << c;
  }
  // Two workers ran the 6 cases, and ended with the sweep.
  EXPECT_TRUE(fs::exists(dir_ / "w/workers/worker-1.log"));
  EXPECT_FALSE(fs::exists(dir_ / "w/workers/worker-2.log"));
  // A worker answers a line it cannot read with exit code 2, and says why on its own stderr.
  const auto bad = testing::run({"/bin/sh", "-c", "printf 'no tabs here\\n' | " + kBin + "/dobcsim-run --serve --in-process"},
                                dir_ / "bad-line.log");
  EXPECT_EQ(bad.exit_code, 0) << bad.output;
  EXPECT_NE(bad.output.find("2\n"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("the case line 'no tabs here': expected SCENARIO<TAB>OUT<TAB>RUN_ID"), std::string::npos) << bad.output;
  const auto alone = testing::run({kBin + "/dobcsim-run", "--serve"}, dir_ / "serve-alone.log");
  EXPECT_EQ(alone.exit_code, 2) << alone.output;
  EXPECT_NE(alone.output.find("--in-process"), std::string::npos) << alone.output;
}

// A worker killed in the middle of a case: that case fails saying so, a new worker runs the rest.
TEST_F(Sweep, AWorkerThatDiesFailsItsCaseSayingHowAndANewOneRunsTheRest) {
  for (const char* law : {"robust", "dobc"}) {  // 40 s runs: time to find the worker and kill it mid-case
    write(std::string("long-") + law + ".yaml", "include: " + testing::source_dir() + "/scenarios/sweeps/" + law +
                                                    ".yaml\ntime: {duration: 40}\nmetrics: {window_start: 1, estimate_window: 0.5}\n");
  }
  const auto file = write("s.yaml", "scenarios: [long-robust.yaml, long-dobc.yaml]\n" + draws(2));
  const auto out = dir_ / "out";
  testing::Child child({kBin + "/dobcsim-sweep", file, "--out", out.string(), "--jobs", "1", "--no-plots"}, dir_ / "sweep.log");
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  std::vector<pid_t> workers;
  while ((workers.empty() || !fs::exists(out / "runs/a4d-robust/0-0/run.log")) && std::chrono::steady_clock::now() < deadline) {
    workers = children_with(child.pid(), "--serve");
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_EQ(workers.size(), 1u) << testing::read_file(dir_ / "sweep.log");
  ::kill(workers.front(), SIGKILL);
  EXPECT_EQ(child.wait(300s), 1) << testing::read_file(dir_ / "sweep.log");
  const auto log = testing::read_file(dir_ / "sweep.log");
  EXPECT_NE(log.find("INCOMPLETE: 3 ok, 1 failed, 0 missing"), std::string::npos) << log;
  EXPECT_NE(log.find("run a4d-robust/0-0 failed (dobcsim-run worker " + std::to_string(workers.front()) +
                     " was killed by signal 9 (SIGKILL) while running it"), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(out / "workers/worker-1.log")) << "a second worker took the rest";
  EXPECT_TRUE(children_with(child.pid(), "--serve").empty());
}

}  // namespace
}  // namespace dobcsim
