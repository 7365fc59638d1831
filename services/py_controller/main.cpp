// dobcsim-py-controller: a control law written in Python, as a controller of the distributed loop.
//
//   dobcsim-py-controller --script my_law.py --scenario S --name N --domain D --run-id ID   (the runner does this
//   for `component: python:my_law.py`; every other option is controller_main's, see --help)
//
// The script defines `PARAMS` (optional: its declared parameters) and a class `Law`:
//   PARAMS = {"K": {"kind": "matrix", "rows": "m", "cols": "n", "description": "gain"},
//             "u_max": {"kind": "number", "unit": "deg", "min": 0, "default": 20, "description": "input limit"}}
//   class Law:
//       def __init__(self, params, context): ...       # params: dict (numpy arrays, floats, ints, bools, str)
//       def update(self, k, t, x, d_hat): return u     # numpy arrays in and out; u has m entries
// context: {"name", "h", "n", "m", "p", "q", "observer", "K"} (K: the scenario's gain of a built-in law, if any).
// Python runs on the component's own thread, one update per sample, so no locking is needed in the law.
#include "dobcsim/sdk/main.h"
#include "python_law.h"

#include <pybind11/embed.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

using namespace dobcsim;

int main(int argc, char** argv) {
  // --script FILE is this executable's own option; the rest goes to controller_main.
  std::string script;
  std::vector<char*> rest = {argv[0]};
  bool help = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--script") == 0 && i + 1 < argc) {
      script = argv[++i];
    } else {
      help = help || std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0;
      rest.push_back(argv[i]);
    }
  }
  const std::string description = "dobcsim-py-controller --script LAW.py: a control law written in Python (class Law with "
                                  "update(k, t, x, d_hat) -> u), run as a controller of the loop; the scenario names it "
                                  "component: python:LAW.py";
  if (script.empty() && !help) {
    std::fprintf(stderr, "%s: --script LAW.py is required (the Python file that defines class Law)\n", argv[0]);
    return 64;
  }
  pybind11::scoped_interpreter interpreter;
  std::vector<sdk::ControllerComponent> components;
  if (!script.empty()) {
    try {
      components.push_back(python::load_python_controller(script));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: cannot load %s: %s\n", argv[0], script.c_str(), e.what());
      return 64;
    }
  }
  return sdk::controller_main(static_cast<int>(rest.size()), rest.data(), std::move(components), description);
}
