#pragma once
// Starting a child process the way every dobcsim supervisor does (the runner's components, the sweep's runs):
// it dies with its parent (PR_SET_PDEATHSIG = `death_signal`), has no blocked signals, reads /dev/null and writes
// stdout and stderr to `log` (created or truncated). SIGTERM lets a child that has children of its own stop them
// (a sweep's dobcsim-run); SIGKILL also ends a child that is stopped (SIGSTOP), which would never act on a SIGTERM
// (the runner's components: the runner keeps the data, and they use no shared memory that could be left behind).
#include <sys/types.h>

#include <csignal>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace dobcsim::runtime {

/// fork + execv(args[0], args); an args[0] without '/' is looked up on $PATH first. Returns the child's pid; throws
/// std::runtime_error if fork fails. A child that cannot exec exits with 127. `cpu` ≥ 0 pins the child to that CPU
/// (sched_setaffinity before exec, so the program and every thread it makes run there); a child that cannot be
/// pinned says why in its log and exits with 127. `env` entries "NAME=VALUE" replace or add to this process's
/// environment in the child's.
pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& log, int death_signal = SIGTERM, int cpu = -1,
            const std::vector<std::string>& env = {});

/// A child that talks through pipes: it reads `to_child` on its stdin and writes its stdout to `from_child`
/// (stderr still goes to the log). Both are this process's ends, close-on-exec, -1 when closed.
struct PipedChild {
  pid_t pid = -1;
  int to_child = -1;
  int from_child = -1;
};
/// spawn() with stdin and stdout as pipes to this process (a sweep's `dobcsim-run --serve` worker). Throws
/// std::runtime_error if the pipes or fork fail.
PipedChild spawn_piped(const std::vector<std::string>& args, const std::filesystem::path& log, int death_signal = SIGTERM);

/// The CPUs this process may run on (sched_getaffinity), ascending.
std::vector<int> allowed_cpus();

/// "0-1", "0,2-3": a CPU list as Linux writes one (/proc/self/status Cpus_allowed_list).
std::string cpu_list(const std::vector<int>& cpus);

/// spawn(), then waits for the child to end (retrying on EINTR). Returns its wait status (see describe_wait_status).
int spawn_and_wait(const std::vector<std::string>& args, const std::filesystem::path& log);

/// "exited with code 3", "was killed by signal 9 (SIGKILL)".
std::string describe_wait_status(int status);

/// Why `path` cannot be started as a program, or "" if it can: "does not exist", "is a folder, not a program",
/// "is not executable (chmod +x?)".
std::string program_problem(const std::filesystem::path& path);

/// Where exec would find the program `name`: a name with a '/' is a path (checked with program_problem), any
/// other is looked for in each folder of $PATH. Throws std::runtime_error saying what is wrong, or where it looked.
std::filesystem::path find_program(const std::string& name);

/// The line of a child's log that a verdict quotes when the child ends with an error (a component, or the wrapper
/// it was started under, that exits non-zero or dies of a signal other than SIGKILL and SIGTERM). In this order:
///  1. the last line in which the program reports why it stops, as every dobcsim executable and SDK component does
///     (`<argv[0]>: <message>`): a line that starts with `program` or its file name and ": ", or with a dobcsim
///     executable's name ("dobcsim-plant: …", also after a folder: "/usr/bin/dobcsim-plant: …");
///  2. else the first line that has "error" in it, in any case (Fast DDS's "[SECURITY Error] …", "ValueError: …");
///  3. else the last line that is not blank (a wrapper's complaint: "ssh: Could not resolve hostname …").
/// Escape sequences (Fast DDS's colours), control characters and surrounding blanks are removed, and a line longer
/// than 400 bytes is cut there ("…"). "" if the text has no line that is not blank.
std::string error_line(std::string_view log_text, std::string_view program = {});

/// error_line() of the log file `log`: of its first MiB, and of its last 64 KiB if it is longer (a report or an
/// error line in the head, else the tail's); "" if it cannot be read.
std::string log_error_line(const std::filesystem::path& log, std::string_view program = {});

}  // namespace dobcsim::runtime
