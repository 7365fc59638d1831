// dobcsim-plant: model (1) of the paper, on the same plant SDK as a user's plant.
#include "dobcsim/sdk/main.h"

int main(int argc, char** argv) {
  return dobcsim::sdk::plant_main(argc, argv, dobcsim::sdk::builtin_plants(),
                                  "dobcsim plant: integrates model (1) sample by sample (CVODE) and publishes dobcsim/plant/output");
}
