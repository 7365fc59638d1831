// dobcsim-observer: thin main; the service logic is services::ObserverService in dobcsim::runtime.
#include "../common/service_main.h"

int main(int argc, char** argv) {
  return dobcsim::cli::service_main(argc, argv, dobcsim::runtime::Role::Observer,
                                    "dobcsim observer: the Section 4 disturbance observer (13), sampled exactly, published on dobcsim/estimate");
}
