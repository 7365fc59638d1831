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
// context: {"name", "h", "n", "m", "p", "q", "A0", "B0", "C0", "D0", "F01", "f01", "W", "V", "observer"}
// (python_common.h). Python runs on the component's own thread, one update per sample, so no locking is needed.
#include "python_common.h"

int main(int argc, char** argv) { return dobcsim::python::python_main(argc, argv, dobcsim::runtime::Role::Controller); }
