// dobcsim-observer: thin main; the service logic is services::ObserverService in dobcsim::runtime.
#include "dobcsim/sdk/main.h"

int main(int argc, char** argv) {
  return dobcsim::sdk::observer_main(argc, argv, dobcsim::sdk::builtin_observers(),
                                     "dobcsim observer: the paper's observers (Section 4 (13), Section 3 (4)), sampled exactly, "
                                     "published on dobcsim/estimate");
}
