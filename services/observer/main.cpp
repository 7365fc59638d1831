// dobcsim-observer: thin main; the service logic is services::ObserverService in dobcsim::runtime.
#include "dobcsim/sdk/main.h"

int main(int argc, char** argv) {
  return dobcsim::sdk::service_main(argc, argv, dobcsim::runtime::Role::Observer,
                                    "dobcsim observer: the Section 4 disturbance observer (13), sampled exactly, published on dobcsim/estimate");
}
