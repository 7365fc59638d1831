// dobcsim-plant: thin main; the service logic is services::PlantService in dobcsim::runtime.
#include "dobcsim/sdk/main.h"

int main(int argc, char** argv) {
  return dobcsim::sdk::service_main(argc, argv, dobcsim::runtime::Role::Plant,
                                    "dobcsim plant: integrates model (1) sample by sample (CVODE) and publishes dobcsim/plant/output");
}
