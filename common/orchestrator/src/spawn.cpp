#include "dobcsim/orchestrator/spawn.h"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace dobcsim::runtime {

namespace {
// A program named without a '/' is looked up on $PATH here, before fork (the child only calls execve).
std::string resolve(const std::string& program) {
  if (program.find('/') != std::string::npos) return program;
  const char* path = std::getenv("PATH");
  std::string list = path != nullptr ? path : "/usr/sbin:/usr/bin:/sbin:/bin";
  std::size_t from = 0;
  while (from <= list.size()) {
    const auto to = std::min(list.find(':', from), list.size());
    const std::string candidate = list.substr(from, to - from) + "/" + program;
    if (to > from && ::access(candidate.c_str(), X_OK) == 0) return candidate;
    from = to + 1;
  }
  return program;  // execve fails: the child exits with 127
}
}  // namespace

namespace {
// fork + execve with the child's stdin and stdout taken from `in` and `out` (-1: /dev/null and the log).
pid_t spawn_with(const std::vector<std::string>& args, const std::filesystem::path& log, int death_signal, int cpu,
                 const std::vector<std::string>& env, int in, int out) {
  if (cpu >= CPU_SETSIZE) throw std::invalid_argument("spawn: CPU " + std::to_string(cpu) + " is beyond CPU_SETSIZE");
  cpu_set_t pin;
  CPU_ZERO(&pin);
  if (cpu >= 0) CPU_SET(cpu, &pin);
  // Formatted before fork: the child of a threaded process may only make async-signal-safe calls.
  const std::string pin_failed = "spawn: cannot pin " + (args.empty() ? std::string("the child") : args[0]) + " to CPU " +
                                 std::to_string(cpu) + " (sched_setaffinity): ";
  std::vector<std::string> copy = args;
  if (!copy.empty()) copy[0] = resolve(copy[0]);
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The child's environment, built before fork: ours, each NAME in `env` replaced.
  std::vector<std::string> environment;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    const auto name = entry.substr(0, entry.find('=') + 1);
    bool replaced = false;
    for (const auto& o : env) replaced = replaced || o.compare(0, name.size(), name) == 0;
    if (!replaced) environment.push_back(entry);
  }
  environment.insert(environment.end(), env.begin(), env.end());
  std::vector<char*> envp;
  for (auto& e : environment) envp.push_back(e.data());
  envp.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    // Child: die with the parent, write to the log, then become the program.
    ::prctl(PR_SET_PDEATHSIG, death_signal);
    if (::getppid() != parent) ::_exit(127);
    // The parent's stop handler (sdk::StopSignals) writes to the parent's pipe: not this process's until exec.
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGPIPE, SIG_DFL);  // an ignored signal stays ignored across exec (a sweep ignores SIGPIPE)
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (out >= 0 || fd >= 0) ::dup2(out >= 0 ? out : fd, STDOUT_FILENO);
    if (fd >= 0) ::dup2(fd, STDERR_FILENO);
    const int null = in >= 0 ? in : ::open("/dev/null", O_RDONLY);
    if (null >= 0) ::dup2(null, STDIN_FILENO);
    if (cpu >= 0 && ::sched_setaffinity(0, sizeof pin, &pin) != 0) {
      const char* why = ::strerrordesc_np(errno);
      [[maybe_unused]] auto a = ::write(STDERR_FILENO, pin_failed.data(), pin_failed.size());
      [[maybe_unused]] auto b = ::write(STDERR_FILENO, why, std::strlen(why));
      [[maybe_unused]] auto c = ::write(STDERR_FILENO, "\n", 1);
      ::_exit(127);
    }
    ::execve(argv[0], argv.data(), envp.data());
    ::_exit(127);
  }
  return pid;
}
}  // namespace

pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& log, int death_signal, int cpu,
            const std::vector<std::string>& env) {
  return spawn_with(args, log, death_signal, cpu, env, -1, -1);
}

PipedChild spawn_piped(const std::vector<std::string>& args, const std::filesystem::path& log, int death_signal) {
  int to[2], from[2];  // [read end, write end], close-on-exec: dup2 gives the child its own copies without the flag
  if (::pipe2(to, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe failed: ") + std::strerror(errno));
  if (::pipe2(from, O_CLOEXEC) != 0) {
    const int e = errno;
    ::close(to[0]);
    ::close(to[1]);
    throw std::runtime_error(std::string("pipe failed: ") + std::strerror(e));
  }
  PipedChild c;
  try {
    c.pid = spawn_with(args, log, death_signal, -1, {}, to[0], from[1]);
  } catch (...) {
    for (int fd : {to[0], to[1], from[0], from[1]}) ::close(fd);
    throw;
  }
  ::close(to[0]);
  ::close(from[1]);
  c.to_child = to[1];
  c.from_child = from[0];
  return c;
}

std::vector<int> allowed_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> out;
  if (::sched_getaffinity(0, sizeof set, &set) != 0) return out;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &set)) out.push_back(c);
  }
  return out;
}

std::string cpu_list(const std::vector<int>& cpus) {
  std::string out;
  for (std::size_t i = 0; i < cpus.size();) {
    std::size_t j = i;
    while (j + 1 < cpus.size() && cpus[j + 1] == cpus[j] + 1) ++j;
    out += (out.empty() ? "" : ",") + std::to_string(cpus[i]) + (j > i ? "-" + std::to_string(cpus[j]) : std::string());
    i = j + 1;
  }
  return out;
}

int spawn_and_wait(const std::vector<std::string>& args, const std::filesystem::path& log) {
  const pid_t pid = spawn(args, log);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid failed: ") + std::strerror(errno));
  }
  return status;
}

std::string describe_wait_status(int status) {
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* abbrev = sigabbrev_np(sig);
    return "was killed by signal " + std::to_string(sig) + (abbrev ? std::string(" (SIG") + abbrev + ")" : std::string());
  }
  return "ended with status " + std::to_string(status);
}

std::string program_problem(const std::filesystem::path& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) return "does not exist";
  if (std::filesystem::is_directory(st)) return "is a folder, not a program";
  if (::access(path.c_str(), X_OK) != 0) return "is not executable (chmod +x?)";
  return "";
}

std::filesystem::path find_program(const std::string& name) {
  if (name.find('/') != std::string::npos) {
    if (const auto why = program_problem(name); !why.empty()) throw std::runtime_error("'" + name + "' " + why);
    return name;
  }
  const char* path = std::getenv("PATH");
  const std::string dirs = path != nullptr ? path : "";
  std::size_t begin = 0;
  while (begin <= dirs.size()) {
    const auto end = std::min(dirs.find(':', begin), dirs.size());
    const std::filesystem::path dir = end > begin ? dirs.substr(begin, end - begin) : ".";
    if (program_problem(dir / name).empty()) return dir / name;
    begin = end + 1;
  }
  throw std::runtime_error("'" + name + "' is not a program on $PATH (" + dirs + ")");
}

namespace {
constexpr std::size_t kMaxQuote = 400;  // bytes of a quoted line

// A line as quoted: without escape sequences (ESC [ … final byte, or ESC and one byte), control characters and
// surrounding blanks; cut at kMaxQuote bytes (not inside a UTF-8 sequence).
std::string clean_line(std::string_view line) {
  std::string out;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const auto c = static_cast<unsigned char>(line[i]);
    if (c == 0x1b) {
      if (i + 1 < line.size() && line[i + 1] == '[') {
        i += 2;
        while (i < line.size() && !(line[i] >= 0x40 && line[i] <= 0x7e)) ++i;
      } else {
        ++i;
      }
      continue;
    }
    if (c == '\t') {
      out += ' ';
    } else if (c >= 0x20 && c != 0x7f) {
      out += static_cast<char>(c);
    }
  }
  const auto first = out.find_first_not_of(' ');
  if (first == std::string::npos) return {};
  out = out.substr(first, out.find_last_not_of(' ') + 1 - first);
  if (out.size() > kMaxQuote) {
    std::size_t cut = kMaxQuote;
    while (cut > 0 && (static_cast<unsigned char>(out[cut]) & 0xc0) == 0x80) --cut;
    out = out.substr(0, cut) + "…";
  }
  return out;
}

bool has_error(std::string_view line) {
  for (std::size_t i = 0; i + 5 <= line.size(); ++i) {
    bool same = true;
    for (std::size_t k = 0; k < 5 && same; ++k) same = std::tolower(static_cast<unsigned char>(line[i + k])) == "error"[k];
    if (same) return true;
  }
  return false;
}

// A program's report of why it stops: "<program>: …" (or its file name), or a dobcsim executable's "dobcsim-x: …"
// (also after a folder: "/usr/bin/dobcsim-x: …").
bool reports(std::string_view line, std::string_view program) {
  const auto starts = [&](std::string_view name) {
    return !name.empty() && line.size() > name.size() + 1 && line.substr(0, name.size()) == name && line.substr(name.size(), 2) == ": ";
  };
  if (!program.empty()) {
    const auto slash = program.rfind('/');
    if (starts(program) || (slash != std::string_view::npos && starts(program.substr(slash + 1)))) return true;
  }
  const auto colon = line.find(": ");
  if (colon == std::string_view::npos) return false;
  std::string_view name = line.substr(0, colon);
  if (name.find(' ') != std::string_view::npos) return false;
  if (const auto slash = name.rfind('/'); slash != std::string_view::npos) name = name.substr(slash + 1);
  constexpr std::string_view prefix = "dobcsim-";
  if (name.size() <= prefix.size() || name.substr(0, prefix.size()) != prefix) return false;
  return std::all_of(name.begin(), name.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'; });
}

// The three candidates of error_line() in `text`, as they are found line by line.
struct Candidates {
  std::string report, error, last;
  void take(std::string_view text, std::string_view program) {
    std::size_t from = 0;
    while (from < text.size()) {
      const auto to = std::min(text.find('\n', from), text.size());
      std::string line = clean_line(text.substr(from, to - from));
      from = to + 1;
      if (line.empty()) continue;
      if (reports(line, program)) report = line;
      else if (error.empty() && has_error(line)) error = line;
      last = std::move(line);
    }
  }
  std::string best() const { return !report.empty() ? report : !error.empty() ? error : last; }
};
}  // namespace

std::string error_line(std::string_view text, std::string_view program) {
  Candidates c;
  c.take(text, program);
  return c.best();
}

std::string log_error_line(const std::filesystem::path& log, std::string_view program) {
  constexpr std::size_t kHead = 1 << 20, kTail = 64 << 10;
  std::ifstream in(log, std::ios::binary);
  if (!in) return {};
  std::string head(kHead, '\0');
  in.read(head.data(), static_cast<std::streamsize>(kHead));
  head.resize(static_cast<std::size_t>(in.gcount()));
  Candidates c;
  c.take(head, program);
  if (!in.eof()) {  // longer than kHead: its tail too (a report there is the later one; its last line is the last)
    in.clear();
    in.seekg(0, std::ios::end);
    const auto size = static_cast<std::size_t>(in.tellg());
    std::string tail(std::min(kTail, size - head.size()), '\0');
    in.seekg(static_cast<std::streamoff>(size - tail.size()));
    in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
    tail.resize(static_cast<std::size_t>(in.gcount()));
    const auto nl = tail.find('\n');  // the first line of the tail may be cut
    Candidates t;
    t.take(nl == std::string::npos ? std::string_view() : std::string_view(tail).substr(nl + 1), program);
    if (!t.report.empty()) c.report = t.report;
    if (c.error.empty()) c.error = t.error;
    if (!t.last.empty()) c.last = t.last;
  }
  return c.best();
}

}  // namespace dobcsim::runtime
