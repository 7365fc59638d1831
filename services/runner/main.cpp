// dobcsim-run: runs one or more scenarios, each in its own output folder, then plots them (and, for several,
// their comparison). Thin over services::Runner; see `dobcsim-run --help`.
#include "dobcsim/config/readers.h"
#include "dobcsim/config/scenario.h"
#include "dobcsim/dds/dds_endpoint.h"
#include "dobcsim/dds/pki.h"
#include "dobcsim/orchestrator/make_pki.h"
#include "dobcsim/orchestrator/record_formats.h"
#include "dobcsim/orchestrator/spawn.h"
#include "dobcsim/record/atomic_file.h"
#include "dobcsim/runtime/in_memory_bus.h"
#include "dobcsim/runtime/run_id.h"
#include "dobcsim/sdk/fmu_plant.h"
#include "dobcsim/sdk/stop_signals.h"
#include "dobcsim/orchestrator/launcher.h"
#include "dobcsim/orchestrator/runner.h"
#include "dobcsim/services/service_factory.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/prctl.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <iostream>
#include <cstdio>
#include <system_error>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <fstream>
#include <thread>
#include <map>
#include <memory>
#include <sstream>

namespace fs = std::filesystem;
using namespace dobcsim;

namespace {
fs::path self_dir() {
  std::error_code ec;
  const auto exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : exe.parent_path();
}

constexpr int kTimedOut = -1;  ///< run_program: the program did not end within its timeout and was killed

// Runs argv, waiting; returns its exit status (127 if it could not be started), or kTimedOut if `timeout` (> 0)
// passed first (it is then killed). Throws std::system_error if the runner cannot fork (a setup error, never a
// success).
int run_program(std::vector<std::string> args, std::chrono::milliseconds timeout = std::chrono::milliseconds{0}) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::system_error(errno, std::generic_category(), "cannot fork to run " + args.front());
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // a check still running when the runner is stopped ends with it
    if (::getppid() != parent) ::_exit(127);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, timeout.count() > 0 ? WNOHANG : 0);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) break;
    if (timeout.count() > 0 && std::chrono::steady_clock::now() >= deadline) {
      ::kill(pid, SIGKILL);
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      return kTimedOut;
    }
    if (r == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

struct Options {
  std::vector<std::string> scenarios;
  fs::path out;
  bool in_process = false;
  bool external = false;
  bool realtime = false;
  bool secure = false;  ///< --secure: as run.security: on
  fs::path pki;         ///< --pki: an existing PKI (a lab's, made with dobcsim-pki) instead of one per run
  std::string start_discovery_server;  ///< --start-discovery-server IP:PORT: run fast-discovery-server there
  std::vector<std::string> wraps;      ///< --wrap NAME=COMMAND
  std::map<std::string, std::vector<std::string>> wrap;
  double start_timeout = 0.0;
  bool plots = true;
  bool quiet = false;
  bool accept_degraded = false;  ///< --accept-degraded: a degraded real-time run exits 0 (still reported DEGRADED)
  bool timing = false;           ///< --timing: <out>/timing.json (as run.timing: on)
  fs::path bin_dir = self_dir();
  dds::DdsOptions dds;
  std::string run_id;  ///< --run-id or $DOBCSIM_RUN_ID; empty: a new id per run
  std::vector<fs::path> component_path;  ///< --component-path, then $DOBCSIM_COMPONENT_PATH, bin_dir, $PATH
  std::vector<std::string> include_dirs;  ///< --include-path
  config::IncludePath include_path;       ///< --include-path, then $DOBCSIM_PATH, the default folder (include_path.h)
  bool check_only = false;                ///< --check: load and check, run nothing
  bool keep_recording = true;             ///< !--no-recording: keep recording.csv
  bool serve = false;                     ///< --serve: a sweep's worker, cases from stdin (serve())
  std::vector<std::string> faults;
  std::string record = "csv";  ///< --record: csv,mcap,mat (orchestrator/record_formats.h)
  std::optional<std::vector<orchestrator::RecordFormat>> record_formats;  ///< given: overrides each scenario's run.record
  std::vector<services::InjectedFault> injected;  // parsed from `faults`, checked against every scenario
};

// The id of the run of `s`: the given id (with several scenarios, "<id>.<scenario name>"), else a new one.
std::string run_id_for(const config::Scenario& s, const Options& o, bool several) {
  if (o.run_id.empty()) return runtime::make_run_id(s.name);
  return several ? o.run_id + "." + s.name : o.run_id;
}

// "kill:NAME@STEP" or "stop:NAME@STEP", STEP a whole number of recorded steps written in decimal digits (not
// "1e3", not negative). Whether NAME and STEP fit a scenario is checked by fault_problem once it is loaded.
services::InjectedFault parse_fault(const std::string& text) {
  const auto colon = text.find(':'), at = text.find('@');
  if (colon == std::string::npos || at == std::string::npos || at < colon) {
    throw CLI::ValidationError("expected kill:NAME@STEP or stop:NAME@STEP, got '" + text + "'");
  }
  const std::string action = text.substr(0, colon);
  if (action != "kill" && action != "stop") {
    throw CLI::ValidationError("'" + text + "': action must be kill or stop, got '" + action + "'");
  }
  services::InjectedFault f;
  f.name = text.substr(colon + 1, at - colon - 1);
  if (f.name.empty()) throw CLI::ValidationError("'" + text + "': expected a component name before '@'");
  f.signal = action == "kill" ? SIGKILL : SIGSTOP;
  const std::string step = text.substr(at + 1);
  const char* end = step.data() + step.size();
  const auto [ptr, ec] = std::from_chars(step.data(), end, f.at_step);
  if (step.empty() || step.find_first_not_of("0123456789") != std::string::npos || ec != std::errc() || ptr != end) {
    throw CLI::ValidationError("'" + text + "': step '" + step +
                                              "' is not a whole number of steps (expected decimal digits, 0 up to the "
                                              "scenario's number of steps)");
  }
  return f;
}

// SIGINT, SIGTERM, SIGHUP, SIGQUIT and SIGPIPE (stop_signals.cpp) become a stop request in the runner's inbox while the returned object (declared after the
// endpoint) lives.
sdk::StopSignals::Armed arm(sdk::StopSignals& signals, runtime::Endpoint& ep) {
  return signals.on_signal([&ep](int sig) {
    ep.inbox().push(runtime::LocalEvent{runtime::LocalEvent::Kind::StopRequested, "runner", sig, "signal " + std::to_string(sig) + " (" + sdk::signal_name(sig) + ")"});
  });
}

// User components: found on the component path, and each one's own check of its section and params (on the
// scenario file as the user wrote it, so errors name their file and line). Returns an exit code (0: all fine).
int check_components(const config::Scenario& s, const std::string& file, const Options& o) {
  for (const auto& c : services::plan_components(s)) {
    // An FMU plant is checked in a process of its own too (dobcsim-plant --check opens, instantiates and initializes
    // it), also before an in-process run: an FMU that crashes while loading takes that process, not the runner.
    const bool fmu = c.role == runtime::Role::Plant && s.plant.fmu.has_value();
    if (c.component.empty() && !fmu) continue;
    if (o.in_process && !fmu) {
      std::fprintf(stderr, "dobcsim-run: [%s] %s '%s' is the component '%s', an executable of its own: in-process "
                   "runs take only built-in components; run it without --in-process\n", s.name.c_str(),
                   std::string(runtime::role_name(c.role)).c_str(), c.name.c_str(), c.component.c_str());
      return kExitBadInput;
    }
    if (o.external) continue;  // started elsewhere, with their own files
    fs::path exe;
    try {
      exe = services::executable_for(c, o.bin_dir, o.component_path);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dobcsim-run: [%s] %s\n", s.name.c_str(), e.what());
      return kExitSetup;
    }
    std::vector<std::string> check = {exe.string()};
    for (auto& a : services::component_args(c)) check.push_back(std::move(a));
    check.insert(check.end(), {"--check", "--scenario", file, "--name", c.name});
    // The component loads the same file: it looks for its includes where this runner found them.
    for (auto& a : o.include_path.as_arguments()) check.push_back(std::move(a));
    int code = 0;
    // A check loads the scenario, builds the part and exits: as long as a component may take to start.
    const double limit = o.start_timeout > 0 ? o.start_timeout : s.run.start_timeout;
    const auto check_timeout = std::chrono::milliseconds(static_cast<long long>(limit * 1000.0));
    try {
      code = run_program(check, check_timeout);
    } catch (const std::system_error& e) {
      std::fprintf(stderr, "dobcsim-run: [%s] %s\n", s.name.c_str(), e.what());
      return kExitSetup;
    }
    if (code == kTimedOut || code == 127) {
      const std::string why =
                   code == kTimedOut ? "--check did not finish within " + config::format_double(limit) +
                                           " s (run.start_timeout, --start-timeout) and was killed (a program that never "
                                           "ends, or an endless loop when it loads?)"
                                     : std::string("could not be executed (exit 127: not a program this machine can run?)");
      std::fprintf(stderr, "dobcsim-run: [%s] %s '%s': %s %s\n", s.name.c_str(), std::string(runtime::role_name(c.role)).c_str(),
                   c.name.c_str(), exe.c_str(), why.c_str());
      return kExitSetup;
    }
    if (code != 0) {
      std::fprintf(stderr, "dobcsim-run: [%s] %s '%s' (%s%s) %s (its message is above)\n", s.name.c_str(),
                   std::string(runtime::role_name(c.role)).c_str(), c.name.c_str(), exe.c_str(),
                   fmu ? (", FMU " + s.plant.fmu->path).c_str() : "",
                   code == kExitSetup ? "could not be set up" : code == kExitBadInput ? "refused the scenario" : "failed its check");
      return code == kExitSetup ? kExitSetup : kExitBadInput;
    }
  }
  return 0;
}

// Why `f` (given as `text`) cannot apply to scenario `s`, or "".
std::string fault_problem(const services::InjectedFault& f, const std::string& text, const config::Scenario& s,
                          const std::string& file) {
  std::string names;
  bool known = false;
  for (const auto& c : services::plan_components(s)) {
    names += (names.empty() ? "" : ", ") + c.name;
    known = known || c.name == f.name;
  }
  const std::string head = "--fault '" + text + "': ";
  if (!known) return head + "scenario '" + s.name + "' (" + file + ") has no component '" + f.name + "'; expected one of " + names;
  if (f.at_step > s.time.steps) {
    return head + "step " + std::to_string(f.at_step) + " is past the end of scenario '" + s.name + "' (" + file +
           "); expected 0.." + std::to_string(s.time.steps);
  }
  return {};
}

// "NAME=COMMAND WORDS": the component NAME (or "*": every one) is started as COMMAND WORDS <executable> <args>.
std::pair<std::string, std::vector<std::string>> parse_wrap(const std::string& text) {
  const auto eq = text.find('=');
  std::vector<std::string> words;
  std::istringstream in(eq == std::string::npos ? "" : text.substr(eq + 1));
  for (std::string w; in >> w;) words.push_back(w);
  if (eq == std::string::npos || eq == 0 || words.empty()) {
    throw CLI::ValidationError("--wrap '" + text + "': expected NAME=COMMAND (e.g. plant='ip netns exec lab-a', or *=...)");
  }
  try {  // the wrapper runs here: a missing one is a mistake in the command line, not a component that exits 127
    runtime::find_program(words.front());
  } catch (const std::runtime_error& e) {
    throw CLI::ValidationError("--wrap '" + text + "': the wrapper " + e.what());
  }
  return {text.substr(0, eq), words};
}

// fast-discovery-server (server id 0) for the length of one run, listening on `address` (IPv4:PORT).
class DiscoveryServer {
 public:
  DiscoveryServer(const std::string& address, const fs::path& log) {
    const auto a = dds::parse_server_address(address);
    // UDP only (config/dds/discovery_server.xml, beside the QoS file): nothing of it stays in /dev/shm.
    const fs::path profile = dds::default_qos_file().parent_path() / "discovery_server.xml";
    std::vector<std::string> args = {"fast-discovery-server", "-i", "0", "-l", a.host, "-p", std::to_string(a.port), "-x",
                                     profile.string()};
    pid_ = runtime::spawn(args, log, SIGKILL);
    // It says so once it listens: wait for that, so a bad address fails here, naming the server's log.
    bool running = false;
    for (int i = 0; i < 200 && !running; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
      std::ifstream in(log);
      for (std::string line; !running && std::getline(in, line);) running = line.find("Server is running") != std::string::npos;
    }
    if (!running) {
      ::kill(pid_, SIGKILL);
      throw std::runtime_error("fast-discovery-server did not start within 5 s on " + address + " (see " + log.string() + ")");
    }
  }
  ~DiscoveryServer() {
    ::kill(pid_, SIGTERM);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  DiscoveryServer(const DiscoveryServer&) = delete;
  DiscoveryServer& operator=(const DiscoveryServer&) = delete;

 private:
  pid_t pid_ = -1;
};

// In one process an FMU's crash (a SIGSEGV in its code: an FMU plant's, or an FMU law's) would take the runner with
// it, and no verdict would be written. So an in-process run with an FMU runs in a child dobcsim-run of its own (the same program, on the
// resolved scenario, with $DOBCSIM_IN_PROCESS_CHILD set so that it runs the loop itself), which writes everything a
// run writes; this process only waits, forwards a stop signal, and, if the child dies of a signal, writes the verdict
// and run.json. The recording the child kept (recording.csv.partial) stays. The bytes are those of the run in one
// process: the child is one.
constexpr const char* kInProcessChild = "DOBCSIM_IN_PROCESS_CHILD";

services::RunResult run_isolated(const config::Scenario& s, const fs::path& dir, const Options& o, const std::string& run_id,
                                 sdk::StopSignals& signals) {
  fs::create_directories(dir / "logs");
  const fs::path copy = dir / "logs" / "in-process-scenario.yaml";  // not in --out itself: a run refuses its input's folder
  fs::copy_file(dir / "scenario.yaml", copy, fs::copy_options::overwrite_existing);
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  std::vector<std::string> args = {ec ? (o.bin_dir / "dobcsim-run").string() : self.string(), copy.string(), "--in-process",
                                   "--out", dir.string(), "--no-plots", "--record", "csv", "--run-id", run_id};
  if (o.quiet) args.push_back("-q");
  if (o.accept_degraded) args.push_back("--accept-degraded");
  if (o.timing) args.push_back("--timing");
  for (const auto& f : o.faults) args.insert(args.end(), {"--fault", f});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::system_error(errno, std::generic_category(), "cannot fork the in-process run of " + s.name);
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    ::setenv(kInProcessChild, "1", 1);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  // A stop signal for this process goes to the child, which ends the run with its own verdict.
  const auto armed = signals.on_signal([pid](int sig) { ::kill(pid, sig == SIGINT ? SIGINT : SIGTERM); });
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  services::RunResult r;
  r.headline.clear();  // the child printed its verdict line
  if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status) == 127 ? kExitSetup : WEXITSTATUS(status);
    for (const char* f : {"recording.csv", "metrics.json", "run.json"}) {
      if (fs::exists(dir / f)) r.files.push_back(dir / f);
    }
    if (WEXITSTATUS(status) == 127) {
      r.headline = "FAILED";
      r.verdict = "could not start the in-process run (" + args.front() + ")";
    }
    return r;
  }
  const int sig = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  r.exit_code = kExitFailed;
  r.headline = "FAILED";
  std::string fmus;  // the FMUs that ran in it
  if (s.plant.fmu) fmus = "the FMU plant " + fs::path(s.plant.fmu->path).filename().string();
  for (const auto& c : s.controllers) {
    if (c.law == config::ControllerLaw::Fmu && c.fmu) {
      fmus += (fmus.empty() ? "" : " and ") + ("controller '" + c.name + "''s FMU " + fs::path(c.fmu->path).filename().string());
    }
  }
  r.verdict = "the in-process run (pid " + std::to_string(pid) + ") " + runtime::describe_wait_status(status) + ", with " +
              fmus + " in it; its recording so far is recording.csv.partial (run it without --in-process to keep each "
              "component in a process of its own)";
  nlohmann::ordered_json j;
  j["scenario"] = s.name;
  j["description"] = s.description;
  j["run_id"] = run_id;
  j["status"] = "failed";
  j["verdict"] = r.verdict;
  j["signal"] = sig;
  j["mode"] = s.run.mode == config::RunMode::Lockstep ? "lockstep" : "realtime";
  j["in_process"] = true;
  j["metrics"] = nullptr;
  record::write_file_atomic(dir / "run.json", j.dump(2) + "\n");
  r.files.push_back(dir / "run.json");
  return r;
}

services::RunResult run_one(const config::Scenario& s, const fs::path& dir, Options o, const std::string& run_id,
                            sdk::StopSignals& signals) {
  o.dds.run_id = run_id;
  services::RunnerOptions ropt;
  ropt.out_dir = dir;
  ropt.run_id = run_id;
  ropt.domain = o.dds.domain;
  ropt.progress = !o.quiet;
  ropt.faults = o.injected;
  ropt.accept_degraded = o.accept_degraded;
  ropt.timing = o.timing;
  ropt.record = o.keep_recording;
  if (s.run.security && !o.in_process) {
    if (!o.dds.discovery_server.empty() || !o.start_discovery_server.empty()) {
      throw std::runtime_error("a secure run cannot use a discovery server: Fast DDS 2.9.1 does not relay secure endpoint "
                               "discovery through one (added in 2.10); use --peers IP,IP,… (docs/hosts.md)");
    }
    // A CA and certificates for this run only (docs/security.md), unless a lab's PKI was given.
    fs::path pki = o.pki;
    if (pki.empty()) {
      pki = dir / "pki";
      fs::remove_all(pki);  // a previous run's in the same folder
      dds::make_pki(pki, dds::pki_spec_for(s, o.dds.domain, run_id));
    }
    o.dds.pki_dir = fs::absolute(pki);
    o.dds.identity = dds::identity_of(runtime::Role::Runner, "runner");
    ropt.pki_dir = o.dds.pki_dir;
  }
  std::unique_ptr<DiscoveryServer> discovery;
  if (!o.start_discovery_server.empty() && !o.in_process) {
    fs::create_directories(dir / "logs");
    discovery = std::make_unique<DiscoveryServer>(o.start_discovery_server, dir / "logs" / "discovery-server.log");
    o.dds.discovery_server = o.start_discovery_server;
  }
  ropt.discovery_server = o.dds.discovery_server;  // named by a start timeout
  for (const auto& c : services::plan_components(s)) {
    if (c.cpu >= 0 && (o.in_process || o.external)) {
      std::fprintf(stderr, "[%s] note: %s's cpu: %d does not apply %s\n", s.name.c_str(), c.name.c_str(), c.cpu,
                   o.in_process ? "in process (every component runs on the runner's thread)"
                                : "with --external (whoever starts the component pins it, e.g. taskset -c N)");
    }
  }
  if (o.external) {
    auto ep = dds::make_dds_endpoint(runtime::endpoint_spec(runtime::Role::Runner, "runner"), o.dds);
    const auto armed = arm(signals, *ep);
    services::ExternalLauncher launcher;
    return services::Runner(s, *ep, launcher, ropt).run();
  }
  const bool has_fmu = s.plant.fmu || std::any_of(s.controllers.begin(), s.controllers.end(), [](const config::ControllerSettings& c) {
                        return c.law == config::ControllerLaw::Fmu;
                      });
  if (o.in_process && has_fmu && std::getenv(kInProcessChild) == nullptr) return run_isolated(s, dir, o, run_id, signals);
  if (o.in_process) {
    runtime::InMemoryBus bus;
    auto ep = bus.connect(runtime::endpoint_spec(runtime::Role::Runner, "runner"));
    const auto armed = arm(signals, *ep);
    services::InlineLauncher launcher(s, bus, ep->inbox());
    return services::Runner(s, *ep, launcher, ropt).run();
  }
  auto ep = dds::make_dds_endpoint(runtime::endpoint_spec(runtime::Role::Runner, "runner"), o.dds);
  const auto armed = arm(signals, *ep);
  services::ProcessOptions popt{o.bin_dir, dir / "scenario.yaml", o.dds.domain, run_id, o.dds.qos_file, o.dds.pki_dir,
                                o.dds.participant_profile, o.dds.discovery_server, o.dds.peers, o.wrap, dir / "logs", o.component_path};
  services::ProcessLauncher launcher(std::move(popt),
                                     services::plan_components(s), ep->inbox());
  return services::Runner(s, *ep, launcher, ropt).run();
}

// A message for bad input on the command line: said, and exit code 2.
int bad_input(const std::string& message) {
  std::fprintf(stderr, "dobcsim-run: %s\n", message.c_str());
  return kExitBadInput;
}

// The command line, declared: every option with its help (dobcsim-run --help). Returns the scenarios' option.
CLI::Option* declare_options(CLI::App& app, Options& o, bool& key_reference) {
  auto* scenarios_opt = app.add_option("scenarios", o.scenarios, "Scenario files (YAML); several are run one after the other "
                                                                 "and compared")
                           ->check(CLI::ExistingFile);
  app.add_flag("--scenario-keys", key_reference, "Print the reference of every scenario section and key (kind, unit, "
                                                 "default, range) as Markdown, as docs/scenarios.md holds it, and exit");
  app.add_option("-o,--out", o.out, "Output folder (default: ./dobcsim-out). With several scenarios each run gets <out>/<name>; "
                                    "with one, <out> itself when given");
  app.add_option("-d,--domain", o.dds.domain, "DDS domain id (0..232), unique per concurrent run")->check(CLI::Range(0, 232));
  app.add_flag("--in-process", o.in_process, "Run every component as a thread of this process over an in-memory bus");
  app.add_flag("--external", o.external, "Start no component: wait for them to join the domain (containers, other "
                                          "terminals), then run and record as usual")
      ->excludes("--in-process");
  app.add_flag("--realtime", o.realtime, "Pace the plant by the wall clock at 1/h instead of the lockstep: a late "
                                          "command is a deadline miss and the last input is held. Not with --external: "
                                          "components started elsewhere read their own scenario (set run.mode: realtime there)")
      ->excludes("--external");
  app.add_option("--start-timeout", o.start_timeout, "Seconds to wait for every component to start and match "
                                                     "(default: the scenario's run.start_timeout)")
      ->check(CLI::PositiveNumber);
  app.add_option("--run-id", o.run_id, "Id of the run (default: $DOBCSIM_RUN_ID, else a new one per run). Runs on one "
                                      "domain with different ids never see each other; components started by hand or "
                                      "in containers join with the same --run-id. With several scenarios: ID.NAME each");
  app.add_option("--component-path", o.component_path, "Folder to look in for user components (component: NAME), "
                                                      "before $DOBCSIM_COMPONENT_PATH, the --bin-dir and $PATH; repeatable");
  app.add_option("--include-path", o.include_dirs, config::kIncludePathHelp)->type_name("DIR");
  app.add_flag("--check", o.check_only, "Load the scenarios and check them as a run would (includes, keys, the components' "
                                        "own --check, --fault and --wrap names), then exit: 0 if they would run, 2 or 3 "
                                        "with the error otherwise. Runs nothing and writes nothing");
  app.add_option("--bin-dir", o.bin_dir, "Folder of the dobcsim-* service executables (default: beside dobcsim-run)");
  app.add_option("--qos", o.dds.qos_file, "Fast DDS XML profile file (default: the installed config/dds/dobcsim_qos.xml)");
  app.add_option("--dds-profile", o.dds.participant_profile, "Participant profile: dobcsim.loopback or dobcsim.network");
  app.add_flag("--secure", o.secure, "DDS Security (as run.security: on): a CA and per-component certificates and "
                                      "least-privilege permissions for this run in <out>/pki; data encrypted (docs/security.md)")
      ->excludes("--in-process");
  app.add_option("--pki", o.pki, "DDS Security with an existing PKI folder (a lab's, made with dobcsim-pki for the same "
                                 "scenario, domain and run id) instead of a new one per run; implies --secure")
      ->check(CLI::ExistingDirectory)
      ->excludes("--in-process");
  auto* ds = app.add_option("--discovery-server", o.dds.discovery_server, "IPv4:PORT of a running Fast DDS discovery server "
                                                   "(fast-discovery-server -i 0): the runner and its components discover "
                                                   "each other through it, no multicast needed (docs/hosts.md)");
  app.add_option("--start-discovery-server", o.start_discovery_server, "Start fast-discovery-server listening on IPv4:PORT "
                                                                      "for each run and use it (as --discovery-server)")
      ->excludes(ds);
  app.add_option("--peers", o.dds.peers, "IPv4 addresses of the hosts of the run's participants, comma-separated "
                                         "(the runner's and its components'): unicast discovery, no multicast or "
                                         "server needed; what a secure run across hosts uses (docs/hosts.md)");
  app.add_option("--wrap", o.wraps, "NAME=COMMAND: start component NAME (* for all) under COMMAND, e.g. "
                                    "--wrap 'plant=ip netns exec lab-a' (a network namespace per component); repeatable")
      ->each([](const std::string& w) { parse_wrap(w); });
  app.add_flag("!--no-plots", o.plots, "Do not draw the PNG plots");
  app.add_option("--record", o.record,
                 "Recording formats beside recording.csv (always written): csv,mcap,mat — recording.mcap (Foxglove, "
                 "PlotJuggler) and recording.mat (MATLAB, scipy), converted when a run ends (overrides the scenario's run.record)")
      ->each([&o](const std::string& v) {
        try {
          o.record_formats = orchestrator::parse_record_formats(v);
        } catch (const std::invalid_argument& e) {
          throw CLI::ValidationError(e.what());
        }
      });
  app.add_flag("--accept-degraded", o.accept_degraded, "A real-time run below the scenario's run.quality thresholds "
                                                      "(misses, held inputs, latency) exits 0 instead of 5; it is still "
                                                      "reported DEGRADED (as run.quality.accept: on)");
  app.add_flag("--timing", o.timing, "Measure each component's compute time per step (steady clock, around the plant's "
                                      "integrator step incl. an FMU's, the observer's update, the control law incl. a "
                                      "Python law, the disturbance source; never the wait for messages) and write "
                                      "<out>/timing.json: per component role, steps, mean, p50, p99, min, max, total "
                                      "in seconds (as run.timing: on). recording.csv and metrics.json stay the same "
                                      "bytes, and run.json gains nothing. Not with --external")
      ->excludes("--external");
  app.add_flag("-q,--quiet", o.quiet, "No progress line");
  app.add_flag("!--no-recording", o.keep_recording, "Keep no recording.csv (nor other formats or plots, which are drawn from it): "
                                            "the metrics are still computed as the rows are joined, and written. What a "
                                            "sweep's runs use unless --keep-recordings");
  app.add_flag("--serve", o.serve, "A sweep's worker (dobcsim-sweep starts it): run in-process cases one after the other, "
                                   "each read from stdin as a line SCENARIO<TAB>OUT<TAB>RUN_ID and run as 'dobcsim-run "
                                   "SCENARIO --out OUT --run-id RUN_ID' with the other options given here, its messages "
                                   "in OUT/run.log; each run's exit code is answered on stdout, a line each. Needs "
                                   "--in-process; no scenario on the command line")
      ->needs("--in-process");
  app.add_option("--fault", o.faults, "Inject a fault to test supervision: kill:NAME@STEP (SIGKILL) or stop:NAME@STEP "
                                     "(SIGSTOP) once STEP steps are recorded; NAME a component of the scenario, STEP 0..N in decimal digits")
      ->each([](const std::string& f) { parse_fault(f); });
  // An option given with an empty value ('' from an unset shell variable) is a mistake, never "use the default".
  const CLI::Validator not_empty(
      [](const std::string& v) { return v.empty() ? std::string("an empty value; give one, or leave the option out") : std::string(); },
      "NOT EMPTY");
  for (const char* name : {"--run-id", "--component-path", "--include-path", "--bin-dir", "--qos", "--dds-profile", "--pki",
                           "--discovery-server", "--start-discovery-server", "--peers", "--wrap", "--fault", "--record"}) {
    app.get_option(name)->check(not_empty);
  }
  return scenarios_opt;
}

// What the parser cannot check: values that depend on each other, and the environment ($DOBCSIM_RUN_ID,
// $DOBCSIM_COMPONENT_PATH, $PATH). Returns an exit code on an error.
std::optional<int> finish_options(Options& o, const CLI::App& app) {
  if (app.count("--out") > 0 && o.out.empty()) return bad_input("--out '': expected a folder name");
  for (const auto& f : o.faults) o.injected.push_back(parse_fault(f));  // each was checked by the parser
  for (const auto& w : o.wraps) o.wrap.insert(parse_wrap(w));
  if ((o.secure || !o.pki.empty()) && !(o.dds.discovery_server.empty() && o.start_discovery_server.empty())) {
    return bad_input("--secure with a discovery server: Fast DDS 2.9.1 cannot relay secure endpoint discovery through a "
                     "server (added in Fast DDS 2.10); use --peers IP,IP,… instead (docs/hosts.md)");
  }
  for (const auto* address : {&o.dds.discovery_server, &o.start_discovery_server}) {
    try {
      if (!address->empty()) dds::parse_server_address(*address);
    } catch (const std::invalid_argument& e) {
      return bad_input(e.what());
    }
  }

  if (!o.keep_recording) o.plots = false;  // the plots are drawn from recording.csv
  if (!o.keep_recording && o.record_formats &&
      std::any_of(o.record_formats->begin(), o.record_formats->end(), [](auto f) { return f != config::RecordFormat::Csv; })) {
    return bad_input("--no-recording with --record " + o.record + ": the other formats are converted from recording.csv; "
                     "leave out one of the two");
  }
  if (o.serve && !o.scenarios.empty()) {
    return bad_input("--serve reads its cases from stdin: expected no scenario on the command line (got " + o.scenarios.front() + ")");
  }
  o.run_id = runtime::run_id_or_env(o.run_id);
  if (!o.run_id.empty() && !runtime::is_valid_run_id(o.run_id)) {
    try {
      runtime::require_valid_run_id(o.run_id);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "dobcsim-run: --run-id: %s\n", e.what());
      return kExitBadInput;
    }
  }
  if (const char* list = std::getenv("DOBCSIM_COMPONENT_PATH")) {
    for (const auto& d : services::split_path_list(list)) o.component_path.push_back(d);
  }
  o.component_path.push_back(o.bin_dir);
  if (const char* path = std::getenv("PATH")) {
    for (const auto& d : services::split_path_list(path)) o.component_path.push_back(d);
  }
  return std::nullopt;
}

// The output folder of `s`'s run: <out>/<name> with several scenarios or without --out, else <out> itself.
fs::path run_dir_of(const config::Scenario& s, const Options& o, bool several) {
  const fs::path base = o.out.empty() ? fs::current_path() / "dobcsim-out" : o.out;
  return (several || o.out.empty()) ? base / s.name : base;
}

bool same_folder(const fs::path& a, const fs::path& b) {
  std::error_code ea, eb;
  auto folder = [](const fs::path& p, std::error_code& ec) {  // absolute, symlinks resolved, no trailing '/'
    auto c = fs::weakly_canonical(fs::absolute(p), ec).lexically_normal();
    return c.has_filename() ? c : c.parent_path();
  };
  const auto ca = folder(a, ea), cb = folder(b, eb);
  return !ea && !eb && ca == cb;
}

// How the options fit scenario `i` of `all` (given as o.scenarios[i]): its faults and wraps name its components, its
// name is its own among several, its output folder is no input's folder, a lab's PKI is made for it.
std::optional<int> fits(const std::vector<config::Scenario>& all, std::size_t i, const Options& o) {
  const auto& s = all[i];
  const std::string& file = o.scenarios[i];
  const bool several = all.size() > 1;
  for (std::size_t k = 0; k < o.injected.size(); ++k) {
    if (const auto why = fault_problem(o.injected[k], o.faults[k], s, file); !why.empty()) return bad_input(why);
  }
  for (const auto& [name, command] : o.wrap) {
    bool known = name == "*";
    for (const auto& c : services::plan_components(s)) known = known || c.name == name;
    if (!known) return bad_input("--wrap " + name + "=…: scenario '" + s.name + "' (" + file + ") has no component '" + name + "'");
  }
  for (std::size_t j = 0; j < i; ++j) {
    if (several && all[j].name == s.name) {
      return bad_input(o.scenarios[j] + " and " + file + " both have name '" + s.name +
                       "', and each run writes to <out>/<name>: the second would overwrite the first; give them different names");
    }
  }
  for (std::size_t j = 0; j < all.size(); ++j) {
    const fs::path input_dir = fs::path(o.scenarios[j]).parent_path();
    if (same_folder(run_dir_of(s, o, several), input_dir.empty() ? fs::path(".") : input_dir)) {
      return bad_input("--out '" + o.out.string() + "': the output folder " + run_dir_of(s, o, several).string() +
                       " is the folder of the input scenario " + o.scenarios[j] +
                       " (the run writes scenario.yaml and its results there); expected another folder");
    }
  }
  if (!o.pki.empty()) {  // a lab's PKI must be this run's: said here, not left to Fast DDS's log and a start timeout
    try {
      dds::check_pki(o.pki, dds::pki_spec_for(s, o.dds.domain, o.run_id.empty() ? "" : run_id_for(s, o, several)));
    } catch (const std::invalid_argument& e) {
      return bad_input(e.what());
    }
  }
  return std::nullopt;
}

// Everything loaded and checked before anything runs: the scenarios (includes, keys), the user components' own
// checks (not in run_isolated's child: its parent did them) and how the options fit each scenario.
std::optional<int> load_and_check(Options& o, std::vector<config::Scenario>& scenarios, bool child) {
  try {
    o.include_path = config::IncludePath::standard(o.include_dirs);
    for (const auto& f : o.scenarios) scenarios.push_back(config::load_scenario(f, o.include_path));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dobcsim-run: %s\n", e.what());
    return kExitBadInput;
  }
  for (std::size_t i = 0; i < scenarios.size() && !child; ++i) {
    if (const int code = check_components(scenarios[i], o.scenarios[i], o); code != 0) return code;
  }
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    if (const auto code = fits(scenarios, i, o)) return code;
  }
  return std::nullopt;
}

// The run folder before the run: the resolved scenario (scenario.yaml), and gains.yaml when gains were designed at
// load (the numbers and their LMI certificates). An FMU plant's units reach the plots when `signals:` names none.
void prepare_run_folder(config::Scenario& s, const fs::path& dir) {
  try {
    if (const auto note = sdk::complete_signals_from_fmu(s); !note.empty()) std::fprintf(stderr, "[%s] note: %s\n", s.name.c_str(), note.c_str());
  } catch (const std::exception& e) {  // never fatal: the names stay x1, x2, …; the plant's check judges the FMU
    std::fprintf(stderr, "[%s] note: the FMU's units could not be read (%s); the plots name x1, x2, … without units\n",
                 s.name.c_str(), e.what());
  }
  fs::create_directories(dir);
  std::ostringstream resolved;
  config::write_scenario(s, resolved);
  record::write_file_atomic(dir / "scenario.yaml", resolved.str());
  bool designed = false;
  for (const auto& c : s.controllers) designed = designed || c.designed.has_value();
  for (const auto& ob : s.observers) designed = designed || ob.designed.has_value();
  if (designed) {
    std::ostringstream gains;
    config::write_gains(s, gains);
    record::write_file_atomic(dir / "gains.yaml", gains.str());
  }
}

// The worst exit code decides: interrupted, failed, degraded, a plot failed, ok (util/exit_codes.h).
int worst(int a, int b) {
  const auto rank = [](int code) {
    return code == kExitOk ? 0 : code == kExitPlotFailed ? 1 : code == kExitDegraded ? 2 : code == kExitFailed ? 3 : 4;
  };
  return rank(b) > rank(a) ? b : a;
}

// After a run: its recording in the other formats (a complete recording only: a failed run's stays
// recording.csv.partial) and its plots. A failed or degraded run is still plotted: its traces up to the failure,
// its verdict and its partial metrics. Returns the run's exit code, made worse by what failed here.
int keep_and_plot(const config::Scenario& s, const fs::path& dir, const Options& o, const services::RunResult& r) {
  int code = r.exit_code;
  if (r.exit_code != kExitFailed && o.keep_recording) {
    try {
      for (const auto& f : orchestrator::write_recording_formats(s, dir, o.record_formats ? *o.record_formats : s.run.record)) {
        if (!o.quiet) std::fprintf(stderr, "[%s] wrote %s\n", s.name.c_str(), f.c_str());
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dobcsim-run: [%s] could not write the recording formats: %s\n", s.name.c_str(), e.what());
      code = worst(code, kExitFailed);
    }
  }
  if (o.plots && run_program({(o.bin_dir / "dobcsim-plot").string(), "run", dir.string()}) != 0) {
    std::string kept;  // only what the runner wrote, fsync'd and renamed (a successful run has all three)
    for (const auto& f : r.files) kept += (kept.empty() ? "" : ", ") + f.filename().string();
    std::fprintf(stderr, "dobcsim-run: [%s] plotting failed (%s)\n", s.name.c_str(),
                 kept.empty() ? "no data file was verified written" : ("verified written: " + kept).c_str());
    code = worst(code, kExitPlotFailed);
  }
  return code;
}

// Each scenario's run, one after the other, then the comparison of several. Returns the worst exit code.
int run_all(std::vector<config::Scenario>& scenarios, const Options& o, sdk::StopSignals& signals, bool child) {
  const bool several = scenarios.size() > 1;
  int exit_code = kExitOk;
  std::vector<fs::path> done;
  for (auto& s : scenarios) {
    if (o.start_timeout > 0) s.run.start_timeout = o.start_timeout;
    if (o.realtime) s.run.mode = config::RunMode::Realtime;
    if (o.secure || !o.pki.empty()) s.run.security = true;
    const fs::path dir = run_dir_of(s, o, several);
    services::RunResult r;
    try {
      prepare_run_folder(s, dir);
      const std::string run_id = run_id_for(s, o, several);
      if (!o.quiet && !child) {
        std::fprintf(stderr, "[%s] run %s, %s%s, domain %d, output %s\n", s.name.c_str(), run_id.c_str(),
                     o.in_process ? "in one process"
                     : o.external ? "waiting for externally started components over Fast DDS"
                                  : "separate processes over Fast DDS",
                     s.run.security && !o.in_process ? " with DDS Security" : "", o.dds.domain, dir.c_str());
      }
      r = run_one(s, dir, o, run_id, signals);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dobcsim-run: [%s] %s\n", s.name.c_str(), e.what());
      return kExitSetup;
    }
    if (!r.headline.empty()) std::fprintf(stderr, "[%s] %s: %s\n", s.name.c_str(), r.headline.c_str(), r.verdict.c_str());
    exit_code = worst(exit_code, keep_and_plot(s, dir, o, r));
    done.push_back(dir);
  }
  if (o.plots && done.size() > 1) {
    const fs::path base = o.out.empty() ? fs::current_path() / "dobcsim-out" : o.out;
    std::vector<std::string> args = {(o.bin_dir / "dobcsim-plot").string(), "compare", "--out", base.string()};
    for (const auto& d : done) args.push_back(d.string());
    if (run_program(args) != 0) {
      std::fprintf(stderr, "dobcsim-run: the comparison plot failed\n");
      if (exit_code == 0) exit_code = kExitPlotFailed;
    }
  }
  return exit_code;
}
// One case of --serve: "SCENARIO<TAB>OUT<TAB>RUN_ID" run as `dobcsim-run SCENARIO --out OUT --run-id RUN_ID` with
// `base`'s other options, its stdout and stderr in OUT/run.log. Returns the run's exit code.
int serve_case(const std::string& line, const Options& base, sdk::StopSignals& signals) {
  const auto tab1 = line.find('\t'), tab2 = tab1 == std::string::npos ? tab1 : line.find('\t', tab1 + 1);
  if (tab2 == std::string::npos || tab2 + 1 >= line.size()) {
    std::fprintf(stderr, "dobcsim-run --serve: the case line '%s': expected SCENARIO<TAB>OUT<TAB>RUN_ID\n", line.c_str());
    return kExitBadInput;
  }
  Options o = base;
  o.scenarios = {line.substr(0, tab1)};
  o.out = line.substr(tab1 + 1, tab2 - tab1 - 1);
  o.run_id = line.substr(tab2 + 1);
  std::error_code ec;
  fs::create_directories(o.out, ec);
  const int log = ::open((o.out / "run.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log < 0) {
    std::fprintf(stderr, "dobcsim-run --serve: cannot write %s: %s\n", (o.out / "run.log").c_str(), std::strerror(errno));
    return kExitSetup;
  }
  // The case's messages go to its run.log, as they would from a dobcsim-run of its own (fd 1 too: a component that
  // prints); the worker's own log gets them back afterwards.
  std::fflush(stdout);
  std::fflush(stderr);
  const int worker_log = ::dup(STDERR_FILENO);
  ::dup2(log, STDOUT_FILENO);
  ::dup2(log, STDERR_FILENO);
  ::close(log);
  int code = kExitSetup;
  try {
    if (!runtime::is_valid_run_id(o.run_id)) runtime::require_valid_run_id(o.run_id);
    std::vector<config::Scenario> scenarios;
    const auto refused = load_and_check(o, scenarios, false);
    code = refused ? *refused : run_all(scenarios, o, signals, false);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dobcsim-run: %s\n", e.what());
  }
  std::fflush(stdout);
  std::fflush(stderr);
  ::dup2(worker_log, STDOUT_FILENO);
  ::dup2(worker_log, STDERR_FILENO);
  ::close(worker_log);
  return code;
}

// --serve: cases from stdin until it ends, each run's exit code answered on the original stdout (nothing else is
// written there). Exit 0 at the end of stdin; a case a stop signal interrupted ends the worker with its code.
int serve(const Options& base, sdk::StopSignals& signals) {
  const int answers = ::dup(STDOUT_FILENO);
  ::dup2(STDERR_FILENO, STDOUT_FILENO);  // nobody else writes to the answers
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.empty()) continue;
    const int code = serve_case(line, base, signals);
    const std::string reply = std::to_string(code) + "\n";
    if (::write(answers, reply.data(), reply.size()) != static_cast<ssize_t>(reply.size())) return kExitSetup;  // the sweep is gone
    if (code == kExitInterrupted) return code;
  }
  return kExitOk;
}
}  // namespace

int main(int argc, char** argv) {
  sdk::StopSignals signals("dobcsim-run");
  CLI::App app{"dobcsim-run: run scenarios as separate processes over Fast DDS (or in one process), record every step, "
               "compute the metrics and plot.\n\nExample: dobcsim-run scenarios/a4d/robust.yaml scenarios/a4d/dobc.yaml --out out/a4d"};
  Options o;
  bool key_reference = false;
  auto* scenarios_opt = declare_options(app, o, key_reference);
  try {
    app.parse(argc, argv);
    if (key_reference) {
      std::fputs(config::scenario_key_reference().c_str(), stdout);
      return 0;
    }
    if (scenarios_opt->count() == 0 && app.count("--serve") == 0) throw CLI::RequiredError("scenarios");
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;
  }
  if (const auto code = finish_options(o, app)) return *code;
  if (o.serve) return serve(o, signals);
  const bool child = std::getenv(kInProcessChild) != nullptr;  // run_isolated's child
  std::vector<config::Scenario> scenarios;
  if (const auto code = load_and_check(o, scenarios, child)) return *code;
  if (o.check_only) {
    for (std::size_t i = 0; i < scenarios.size(); ++i) {
      std::fprintf(stderr, "[%s] OK: %s loads and its components pass their checks\n", scenarios[i].name.c_str(), o.scenarios[i].c_str());
    }
    return kExitOk;
  }
  return run_all(scenarios, o, signals, child);
}
