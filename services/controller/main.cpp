// dobcsim-controller: thin main; the service logic is services::ControllerService in dobcsim::runtime.
#include "../common/service_main.h"

int main(int argc, char** argv) {
  return dobcsim::cli::service_main(argc, argv, dobcsim::runtime::Role::Controller,
                                    "dobcsim controller: DOBC u = -d_hat + K x, or robust u = K x, published on dobcsim/control");
}
