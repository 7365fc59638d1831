// dobcsim-disturbance: the exosystem (2), on the same disturbance SDK as a user's source.
#include "dobcsim/sdk/main.h"

int main(int argc, char** argv) {
  return dobcsim::sdk::disturbance_main(argc, argv, dobcsim::sdk::builtin_disturbances(),
                                        "dobcsim disturbance generator: the exosystem (2), published on dobcsim/disturbance ahead of the plant");
}
