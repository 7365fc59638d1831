#include "service_main.h"

#include "dobcsim/config/scenario.h"
#include "dobcsim/dds/dds_endpoint.h"
#include "dobcsim/services/service_factory.h"
#include "signals.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

namespace dobcsim::cli {

int service_main(int argc, char** argv, runtime::Role role, const char* description) {
  StopSignals signals;  // first: block SIGINT/SIGTERM before any thread exists
  CLI::App app{description};
  std::string scenario_file;
  std::string name = role == runtime::Role::Plant ? "plant" : "disturbance";
  dds::DdsOptions dds;
  app.add_option("-s,--scenario", scenario_file, "Scenario file (YAML), usually the resolved one the runner wrote")
      ->required()
      ->check(CLI::ExistingFile);
  if (role == runtime::Role::Observer || role == runtime::Role::Controller) {
    app.add_option("-n,--name", name, "Which of the scenario's " + std::string(runtime::role_name(role)) + "s to run")
        ->required();
  }
  app.add_option("-d,--domain", dds.domain, "DDS domain id (0..232); every component of a run uses the same one")
      ->check(CLI::Range(0, 232));
  app.add_option("--qos", dds.qos_file, "Fast DDS XML profile file (default: the installed config/dds/dobcsim_qos.xml)");
  app.add_option("--dds-profile", dds.participant_profile, "Participant profile: dobcsim.loopback or dobcsim.network");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : runtime::kExitUsage;
  }
  const char* prog = argv[0];
  try {
    const auto scenario = config::load_scenario(scenario_file);
    const auto planned = services::find_component(scenario, role, name);
    auto endpoint = dds::make_dds_endpoint(planned.endpoint(), dds);
    auto service = services::make_service(scenario, planned, *endpoint, services::component_options(scenario));
    signals.on_signal([&service](int) { service->request_stop(); });
    const int code = service->run();
    if (code == runtime::kExitFailed) std::fprintf(stderr, "%s: '%s' failed (see its status)\n", prog, name.c_str());
    return code;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "%s: %s\n", prog, e.what());
    return runtime::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", prog, e.what());
    return runtime::kExitFailed;
  }
}

}  // namespace dobcsim::cli
