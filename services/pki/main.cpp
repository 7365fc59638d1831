// dobcsim-pki: makes the DDS Security PKI of a run (docs/security.md) ahead of time — for a lab whose components
// start on several hosts or in containers, which all need the same CA. dobcsim-run --secure makes one per run by
// itself; dobcsim-run --pki DIR uses one made here (same scenario, domain and run id).
#include "dobcsim/util/exit_codes.h"
#include "dobcsim/config/scenario.h"
#include "dobcsim/dds/pki.h"
#include "dobcsim/orchestrator/make_pki.h"
#include "dobcsim/runtime/run_id.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

using namespace dobcsim;

int main(int argc, char** argv) {
  CLI::App app{"dobcsim-pki: make a CA, a certificate and a least-privilege permissions document for every component of "
               "a scenario's run, and the signed governance (OpenSSL; the CA key is deleted afterwards).\n\nExample: "
               "dobcsim-pki scenarios/a4d/dobc.yaml --run-id lab-1 --domain 7 --out lab-pki"};
  std::string scenario_file, run_id;
  std::string out;
  std::vector<std::string> include_dirs;
  int domain = 0;
  app.add_option("scenario", scenario_file, "Scenario file: its components get identities")->required()->check(CLI::ExistingFile);
  app.add_option("--run-id", run_id, "The run's id (its DDS partition; permissions hold for it only)")->required();
  app.add_option("-d,--domain", domain, "DDS domain id (0..232); permissions hold for it only")->check(CLI::Range(0, 232));
  app.add_option("-o,--out", out, "Folder to write (must not hold a PKI already)")->required();
  app.add_option("--include-path", include_dirs, config::kIncludePathHelp)->type_name("DIR");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  try {
    runtime::require_valid_run_id(run_id);
    const auto scenario = config::load_scenario(scenario_file, config::IncludePath::standard(include_dirs));
    const auto spec = dds::pki_spec_for(scenario, domain, run_id);
    dds::make_pki(out, spec);
    std::printf("PKI of run %s (domain %d) in %s:", run_id.c_str(), domain, out.c_str());
    for (const auto& m : spec.members) std::printf(" %s", m.identity.c_str());
    std::printf("\n");
    return kExitOk;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "dobcsim-pki: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "dobcsim-pki: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dobcsim-pki: %s\n", e.what());
    return kExitSetup;
  }
}
