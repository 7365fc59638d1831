#include "dobcsim/sdk/main.h"

#include "dobcsim/config/scenario.h"
#include "dobcsim/dds/dds_endpoint.h"
#include "dobcsim/dds/pki.h"
#include "dobcsim/runtime/realtime.h"
#include "dobcsim/runtime/run_id.h"
#include "dobcsim/sdk/stop_signals.h"
#include "dobcsim/services/service_factory.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>

namespace dobcsim::sdk {
namespace {

int component_main(int argc, char** argv, runtime::Role role, const std::string& description,
                   const services::Catalog& catalog) {
  StopSignals signals(argc > 0 ? argv[0] : "dobcsim component");  // first: a signal while loading ends it with a message
  CLI::App app{description};
  std::string scenario_file;
  std::string name = role == runtime::Role::Plant ? runtime::kPlantName : runtime::kDisturbanceName;
  dds::DdsOptions dds;
  bool check = false;
  bool list_params = false;
  std::vector<std::string> include_dirs;
  std::string timing_file;
  const bool named = role == runtime::Role::Observer || role == runtime::Role::Controller;
  auto* scenario_opt = app.add_option("-s,--scenario", scenario_file, "Scenario file (YAML), usually the resolved one the runner wrote")
                           ->check(CLI::ExistingFile);
  app.add_option("--include-path", include_dirs, std::string(config::kIncludePathHelp) +
                                                 " (a resolved scenario has no includes; dobcsim-run passes its own to --check)")
      ->type_name("DIR");
  CLI::Option* name_opt = nullptr;
  if (named) {
    name_opt = app.add_option("-n,--name", name, "Which of the scenario's " + std::string(runtime::role_name(role)) + "s to run");
  } else {
    app.add_option("-n,--name", name, "Its name (always '" + name + "'; accepted so every component takes the same options)")
        ->check(CLI::IsMember({name}));
  }
  const bool checkable = true;
  app.add_option("-d,--domain", dds.domain, "DDS domain id (0..232); every component of a run uses the same one")
      ->check(CLI::Range(0, 232));
  app.add_option("--run-id", dds.run_id, "The run to join (the runner prints its id; default: $DOBCSIM_RUN_ID)");
  app.add_option("--qos", dds.qos_file, "Fast DDS XML profile file (default: the installed config/dds/dobcsim_qos.xml)");
  app.add_option("--dds-profile", dds.participant_profile, "Participant profile: dobcsim.loopback or dobcsim.network");
  app.add_option("--discovery-server", dds.discovery_server, "IPv4:PORT of a Fast DDS discovery server to discover the "
                                                             "run through (no multicast needed; docs/hosts.md)");
  app.add_option("--peers", dds.peers, "IPv4 addresses of the other participants' hosts, comma-separated: unicast "
                                       "discovery (no multicast, no server; docs/hosts.md)");
  app.add_option("--timing", timing_file, "Measure this component's compute time per step (steady clock; not the wait "
                                          "for messages) and write its statistics to FILE (JSON) when it ends; "
                                          "dobcsim-run --timing passes <out>/timing/<name>.json and merges them into "
                                          "timing.json. Changes no result")
      ->type_name("FILE");
  app.add_option("--pki", dds.pki_dir, "DDS Security: the run's PKI folder (dobcsim-run --secure writes <out>/pki; "
                                       "docs/security.md). The component authenticates as its role and name");
  if (checkable) {
    const std::string r(runtime::role_name(role));
    app.add_flag("--check", check, "Load the scenario, build the named " + r + " (checking its params) and exit: 0 if it "
                                   "is runnable, 64 with the error otherwise. Joins no DDS domain");
    app.add_flag("--params", list_params, "Print the parameters of each " + r + " this executable provides and exit");
  }
  try {
    app.parse(argc, argv);
    if (list_params) {
      const auto print = [](const auto& c) {
        std::printf("## %s\n\n%s\n\n%s\n", c.name.c_str(), c.description.c_str(),
                    c.schema.specs().empty() ? "(no params: it takes the scenario's keys)\n" : c.schema.markdown().c_str());
      };
      if (role == runtime::Role::Controller) std::for_each(catalog.controllers.begin(), catalog.controllers.end(), print);
      if (role == runtime::Role::Observer) std::for_each(catalog.observers.begin(), catalog.observers.end(), print);
      if (role == runtime::Role::Plant) std::for_each(catalog.plants.begin(), catalog.plants.end(), print);
      if (role == runtime::Role::Disturbance) std::for_each(catalog.disturbances.begin(), catalog.disturbances.end(), print);
      return kExitOk;
    }
    if (scenario_opt->count() == 0) throw CLI::RequiredError("--scenario");
    if (name_opt != nullptr && name_opt->count() == 0) throw CLI::RequiredError("--name");
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;
  }
  const std::string prog = argv[0];
  try {
    const auto scenario = config::load_scenario(scenario_file, config::IncludePath::standard(include_dirs));
    const auto planned = services::find_component(scenario, role, name);
    if (check) {
      if (role == runtime::Role::Controller) sdk::make_control_law(catalog.controllers, scenario, scenario.controller(name));
      if (role == runtime::Role::Observer) sdk::make_observer(catalog.observers, scenario, scenario.observer(name));
      if (role == runtime::Role::Plant) sdk::make_plant_simulator(catalog.plants, scenario);  // an FMU: opened, initialized
      if (role == runtime::Role::Disturbance) sdk::make_disturbance(catalog.disturbances, scenario);
      return kExitOk;
    }
    dds.run_id = runtime::run_id_or_env(dds.run_id);
    runtime::require_valid_run_id(dds.run_id);
    if (scenario.run.security && dds.pki_dir.empty()) {
      throw std::invalid_argument("the run is secure (run.security: on): pass --pki with the run's PKI folder (<out>/pki)");
    }
    if (scenario.run.mode == config::RunMode::Realtime) {  // before the participant: its threads inherit the policy
      const auto rt = runtime::enter_realtime(static_cast<int>(scenario.run.priority), scenario.run.lock_memory);
      if (!rt.text.empty()) std::fprintf(stderr, "%s: real time: %s\n", prog.c_str(), rt.text.c_str());
    }
    dds.identity = dds::identity_of(role, planned.name);
    dds.defer_data = true;  // no data topic is matched until the runner admits this process (docs/protocol.md)
    auto endpoint = dds::make_dds_endpoint(planned.endpoint(), dds);
    auto options = services::component_options(scenario);
    options.timing_file = timing_file;
    auto service = services::make_service(scenario, planned, *endpoint, std::move(options), catalog);
    const auto armed = signals.on_signal([&service](int) { service->request_stop(); });
    const int code = service->run();
    if (code == kExitFailed) std::fprintf(stderr, "%s: '%s' failed (see its status)\n", prog.c_str(), name.c_str());
    return code;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "%s: %s\n", prog.c_str(), e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {  // a bad run id or name
    std::fprintf(stderr, "%s: %s\n", prog.c_str(), e.what());
    return kExitBadInput;
  } catch (const sdk::PlantSetupError& e) {  // an FMU that cannot be loaded
    std::fprintf(stderr, "%s: %s\n", prog.c_str(), e.what());
    return kExitSetup;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", prog.c_str(), e.what());
    return kExitFailed;
  }
}

}  // namespace

int controller_main(int argc, char** argv, std::vector<ControllerComponent> components, const std::string& description) {
  services::Catalog catalog;
  catalog.controllers = std::move(components);
  return component_main(argc, argv, runtime::Role::Controller, description, catalog);
}

int observer_main(int argc, char** argv, std::vector<ObserverComponent> components, const std::string& description) {
  services::Catalog catalog;
  catalog.observers = std::move(components);
  return component_main(argc, argv, runtime::Role::Observer, description, catalog);
}

int plant_main(int argc, char** argv, std::vector<PlantComponent> components, const std::string& description) {
  services::Catalog catalog;
  catalog.plants = std::move(components);
  return component_main(argc, argv, runtime::Role::Plant, description, catalog);
}

int disturbance_main(int argc, char** argv, std::vector<DisturbanceComponent> components, const std::string& description) {
  services::Catalog catalog;
  catalog.disturbances = std::move(components);
  return component_main(argc, argv, runtime::Role::Disturbance, description, catalog);
}

}  // namespace dobcsim::sdk
