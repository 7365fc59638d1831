#pragma once
// The body shared by the four service executables (dobcsim-plant, -disturbance, -observer, -controller):
// arguments → scenario → DDS endpoint → service object → run() → exit code.
//
// Exit codes: 0 done; 1 failed at run time (the status topic says why); 2 stopped by Abort or a signal;
// 64 bad arguments or scenario (the message names file, key and value).
#include "dobcsim/runtime/messages.h"

namespace dobcsim::cli {

int service_main(int argc, char** argv, runtime::Role role, const char* description);

}  // namespace dobcsim::cli
