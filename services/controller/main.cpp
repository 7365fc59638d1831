// dobcsim-controller: the built-in control laws (dobc, robust, state_feedback), on the same SDK as a user's.
#include "dobcsim/sdk/main.h"

int main(int argc, char** argv) {
  return dobcsim::sdk::controller_main(argc, argv, dobcsim::sdk::builtin_controllers(),
                                       "dobcsim controller: DOBC u = -d_hat + K x, or robust u = K x, published on dobcsim/control");
}
