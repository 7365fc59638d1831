#pragma once
// Running the project's executables from tests: with a timeout, stdout+stderr captured to a file, and a check
// that nothing they started is left behind.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace dobcsim::testing {

struct Completed {
  int exit_code = -1;  ///< 128 + signal if killed; -2 on timeout
  std::string output;  ///< stdout and stderr
};

/// A child process; killed (SIGKILL) and reaped when destroyed if still running.
class Child {
 public:
  /// own_group: in a process group of its own (killed as a group at the end); else in the test's, as a process
  /// started from a script without job control is.
  Child(std::vector<std::string> args, const std::filesystem::path& log, bool own_group = true) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    own_group_ = own_group;
    pid_ = ::fork();
    if (pid_ == 0) {
      if (own_group) ::setpgid(0, 0);
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !reaped_) {
      if (own_group_) ::kill(-pid_, SIGKILL);
      ::kill(pid_, SIGKILL);
      wait(std::chrono::seconds(10));
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  pid_t pid() const { return pid_; }
  /// Exit code, or -2 if still running after `timeout`.
  int wait(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        reaped_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -2;
  }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  bool own_group_ = true;
};

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs args to completion (SIGKILL after `timeout`, exit_code -2).
inline Completed run(std::vector<std::string> args, const std::filesystem::path& log,
                     std::chrono::milliseconds timeout = std::chrono::minutes(3)) {
  Completed c;
  {
    Child child(std::move(args), log);
    c.exit_code = child.wait(timeout);
  }
  c.output = read_file(log);
  return c;
}

/// Processes whose command line mentions `marker` (e.g. a run's output folder).
inline std::vector<std::string> processes_mentioning(const std::string& marker) {
  std::vector<std::string> found;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const auto name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos || std::stoi(name) == ::getpid()) continue;
    std::string cmd = read_file(entry.path() / "cmdline");
    for (auto& ch : cmd) {
      if (ch == '\0') ch = ' ';
    }
    if (cmd.find(marker) != std::string::npos) found.push_back(name + ": " + cmd);
  }
  return found;
}

/// Fast DDS shared-memory files in /dev/shm (dobcsim uses none; a leftover means a transport leaked).
inline std::vector<std::string> fastdds_shm_files() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm", ec)) {
    const auto n = e.path().filename().string();
    if (n.find("fastrtps") != std::string::npos || n.find("fast_datasharing") != std::string::npos) out.push_back(n);
  }
  return out;
}

}  // namespace dobcsim::testing
