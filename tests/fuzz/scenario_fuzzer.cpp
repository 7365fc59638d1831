// libFuzzer target for the scenario loader (scripts/fuzz.sh): any bytes, read as a scenario file, must end in a
// scenario or in an error that says what is wrong (ConfigError, or another std::exception with a message): no crash,
// no sanitizer report (ASan, UBSan), no hang past libFuzzer's -timeout. Includes resolve relative to the working
// directory (the script runs it in scenarios/a4d, so mutated includes of the A4D files load).
#include "dobcsim/config/config_node.h"
#include "dobcsim/config/scenario.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto scenario = dobcsim::config::parse_scenario(dobcsim::config::ConfigNode::parse(text, "fuzz.yaml"), "fuzz.yaml");
    std::ostringstream resolved;  // what loaded must also be written back out
    dobcsim::config::write_scenario(scenario, resolved);
  } catch (const std::exception& e) {
    if (e.what() == nullptr || e.what()[0] == '\0') {
      std::fprintf(stderr, "an error without a message\n");
      std::abort();
    }
  }
  return 0;
}
