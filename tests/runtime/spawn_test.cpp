// spawn() and CPU pinning (a component's `cpu:`), checked against what Linux itself reports for the child
// (/proc/self/status, Cpus_allowed_list), and the launcher's refusal of a CPU the runner may not use.
#include "dobcsim/orchestrator/spawn.h"
#include "dobcsim/orchestrator/launcher.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <fstream>
#include <sstream>

namespace dobcsim {
namespace {
namespace fs = std::filesystem;

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The child's Cpus_allowed_list line, as the kernel writes it, and its wait status.
std::pair<std::string, int> allowed_list_of_child(int cpu, const fs::path& log) {
  const pid_t pid = runtime::spawn({"/bin/sh", "-c", "grep Cpus_allowed_list /proc/self/status"}, log, SIGTERM, cpu);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return {read_all(log), status};
}

TEST(Spawn, CpuListsAreWrittenAsLinuxWritesThem) {
  EXPECT_EQ(runtime::cpu_list({0, 1, 2, 5, 7, 8}), "0-2,5,7-8");
  EXPECT_EQ(runtime::cpu_list({3}), "3");
  EXPECT_EQ(runtime::cpu_list({}), "");
  const auto dir = testing::fresh_dir("spawn-list");
  const auto [text, status] = allowed_list_of_child(-1, dir / "free.log");
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << runtime::describe_wait_status(status) << ": " << text;
  EXPECT_EQ(text, "Cpus_allowed_list:\t" + runtime::cpu_list(runtime::allowed_cpus()) + "\n") << "not pinned: it inherits ours";
}

TEST(Spawn, APinnedChildRunsOnItsCpuOnlyAndAnImpossibleOneSaysWhy) {
  const auto cpus = runtime::allowed_cpus();
  ASSERT_FALSE(cpus.empty());
  const auto dir = testing::fresh_dir("spawn-pin");
  for (const int cpu : {cpus.front(), cpus.back()}) {
    const auto [text, status] = allowed_list_of_child(cpu, dir / ("cpu" + std::to_string(cpu) + ".log"));
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << runtime::describe_wait_status(status) << ": " << text;
    EXPECT_EQ(text, "Cpus_allowed_list:\t" + std::to_string(cpu) + "\n");
  }
  // A CPU this machine does not have (below CPU_SETSIZE): the kernel refuses it, the child says so and exits 127.
  const auto [text, status] = allowed_list_of_child(1000, dir / "none.log");
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 127) << runtime::describe_wait_status(status);
  EXPECT_EQ(text, "spawn: cannot pin /bin/sh to CPU 1000 (sched_setaffinity): Invalid argument\n");
  EXPECT_THROW(runtime::spawn({"/bin/true"}, dir / "big.log", SIGTERM, CPU_SETSIZE), std::invalid_argument);
}

TEST(Spawn, TheLauncherRefusesACpuTheRunnerMayNotUseNamingTheComponent) {
  services::ProcessOptions o;
  o.bin_dir = DOBCSIM_BIN_DIR;
  o.log_dir = testing::fresh_dir("spawn-launcher");
  services::PlannedComponent c;
  c.role = runtime::Role::Controller;
  c.name = "dobc";
  c.cpu = 1000;
  runtime::Inbox events;
  try {
    services::ProcessLauncher launcher(o, {c}, events);
    ADD_FAILURE() << "a launcher was made for CPU 1000";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("controller 'dobc' has cpu: 1000, but the runner may use CPUs " +
                       runtime::cpu_list(runtime::allowed_cpus()) + " only"), std::string::npos) << msg;
  }
}

// The one rule for the line a verdict quotes from a component's (or its wrapper's) log (runtime::error_line): the
// program's own last report, else the first line with "error", else the last line that is not blank.
TEST(ErrorLine, TheProgramsReportElseTheFirstErrorElseTheLastLineThatIsNotBlank) {
  // Fast DDS's errors (coloured, one without a message) come before the component's report, which is quoted.
  const std::string dds = "2026-12-18 10:00:00.1 \x1b[31;1m[\x1b[37;1mSECURITY\x1b[31;1m Error]\x1b[m  -> Function validate_local_identity\n"
                          "2026-12-18 10:00:00.1 [RTPS_PARTICIPANT Error] Cannot create participant -> Function createParticipant\n";
  EXPECT_EQ(runtime::error_line(dds + "/opt/bin/dobcsim-plant: cannot create the DDS participant for plant\n"),
            "/opt/bin/dobcsim-plant: cannot create the DDS participant for plant") << "a dobcsim executable's report";
  EXPECT_EQ(runtime::error_line(dds + "sat: cannot create the DDS participant for sat\n", "/home/u/build-sat/sat"),
            "sat: cannot create the DDS participant for sat") << "the program's file name";
  EXPECT_EQ(runtime::error_line(dds + "sat: giving up\n", "/elsewhere/other"),
            "2026-12-18 10:00:00.1 [SECURITY Error]  -> Function validate_local_identity")
      << "another program's line is no report: the first error line, colours removed";
  // The last report: a note at the start is not why it stopped.
  EXPECT_EQ(runtime::error_line("dobcsim-plant: real time: SCHED_FIFO refused\nstep 1\ndobcsim-plant: s.yaml:3:1: plant.x0: "
                                "expected 4 entries\nbye\n"),
            "dobcsim-plant: s.yaml:3:1: plant.x0: expected 4 entries");
  EXPECT_EQ(runtime::error_line("Traceback (most recent call last):\n  File \"law.py\", line 3\nValueError: gain < 0\n"),
            "ValueError: gain < 0") << "any case of 'error'";
  // Neither: the last line that is not blank (a wrapper's complaint), surrounding blanks and colours removed.
  EXPECT_EQ(runtime::error_line("ssh: Could not resolve hostname host-b: Name or service not known\r\n\n   \n"),
            "ssh: Could not resolve hostname host-b: Name or service not known");
  EXPECT_EQ(runtime::error_line("  \x1b[31mfailed to open gains.csv\x1b[0m\t \n"), "failed to open gains.csv");
  // Not reports: no ": " after the name, a name with a blank, a name that is not dobcsim's.
  EXPECT_EQ(runtime::error_line("dobcsim-plant started\nthe dobcsim-x: y\nmine: cannot go on\n"), "mine: cannot go on");
  EXPECT_EQ(runtime::error_line(""), "");
  EXPECT_EQ(runtime::error_line("\n \n\t\n"), "");
  // A long line is cut at 400 bytes, never inside a UTF-8 sequence.
  const std::string longer = "error " + std::string(393, 'x') + "\xce\xb1 tail";  // α straddles byte 400
  EXPECT_EQ(runtime::error_line(longer), "error " + std::string(393, 'x') + "…");
}

TEST(ErrorLine, ALogFileIsReadHeadFirstThenItsTailAndTheLauncherQuotesIt) {
  const auto dir = testing::fresh_dir("error-line");
  EXPECT_EQ(runtime::log_error_line(dir / "none.log"), "");
  {  // more than a MiB without an error: the last line of the tail
    std::ofstream big(dir / "big.log");
    for (int i = 0; i < 40000; ++i) big << "step " << i << " of a long run, all well\n";
    big << "the end: gave up\n";
  }
  EXPECT_EQ(runtime::log_error_line(dir / "big.log"), "the end: gave up");
  {  // an error line in the head stays the first; a report in the tail is the last
    std::ofstream big(dir / "big.log", std::ios::app);
    big << "dobcsim-plant: stopping\n";
  }
  EXPECT_EQ(runtime::log_error_line(dir / "big.log"), "dobcsim-plant: stopping");
  const pid_t pid = runtime::spawn({"/bin/sh", "-c", "echo starting; echo 'mine: error: no gains file' >&2; echo bye; exit 3"},
                                   dir / "mine.log");
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  EXPECT_EQ(services::exit_text(status, dir / "mine.log"),
            "exited with code 3; its log says: \"mine: error: no gains file\" (" + (dir / "mine.log").string() + ")");
  std::ofstream(dir / "empty.log");
  EXPECT_EQ(services::exit_text(1 << 8, dir / "empty.log"), "exited with code 1; its log " + (dir / "empty.log").string() + " is empty");
  // An end the runner asks for quotes nothing: 0, kExitStopped, SIGKILL, SIGTERM.
  EXPECT_EQ(services::exit_text(0, dir / "mine.log"), "exited with code 0");
  EXPECT_EQ(services::exit_text(kExitStopped << 8, dir / "mine.log"), "exited with code 6");
  EXPECT_EQ(services::exit_text(SIGKILL, dir / "mine.log"), "was killed by signal 9 (SIGKILL)");
  EXPECT_EQ(services::exit_text(SIGTERM, dir / "mine.log"), "was killed by signal 15 (SIGTERM)");
  EXPECT_NE(services::exit_text(SIGSEGV, dir / "mine.log").find("(SIGSEGV); its log says: \"mine: error"), std::string::npos);
}

}  // namespace
}  // namespace dobcsim
