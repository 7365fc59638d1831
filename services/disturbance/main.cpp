// dobcsim-disturbance: thin main; the service logic is services::DisturbanceService in dobcsim::runtime.
#include "dobcsim/sdk/main.h"

int main(int argc, char** argv) {
  return dobcsim::sdk::service_main(argc, argv, dobcsim::runtime::Role::Disturbance,
                                    "dobcsim disturbance generator: the exosystem (2), published on dobcsim/disturbance ahead of the plant");
}
