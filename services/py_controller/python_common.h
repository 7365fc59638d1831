#pragma once
// What the Python components share (dobcsim-py-controller, dobcsim-py-observer): numpy ↔ Eigen, the script's
// PARAMS as a schema, params as a dict, importing the script, the loop's context, and the whole main. The
// interpreter must be running (py::scoped_interpreter) and the caller must hold the GIL.
//
// Threads: while the loop runs, the main thread does not hold the GIL, because a component handles samples in
// the DDS thread that received them (runtime::Component, one call at a time). Every entry into Python from the
// SDK's interfaces (make, update, initial, predict, destruction) therefore takes the GIL itself.
#include "dobcsim/config/scenario.h"
#include "dobcsim/runtime/messages.h"
#include "dobcsim/sdk/params.h"

#include <pybind11/embed.h>
#include <pybind11/numpy.h>

#include <Eigen/Core>

#include <filesystem>
#include <memory>
#include <string>

namespace dobcsim::python {
namespace py = pybind11;

/// Holds the GIL for its scope, on any thread. The first one on a thread Python did not start keeps that thread's
/// Python thread state for the thread's life (pybind11's gil_scoped_acquire alone makes and deletes one per call):
/// a DDS thread that calls a law at every sample keeps one state, so its thread-local Python state (numpy's error
/// settings, threading.local) persists between calls. It is not the state of the main thread, where the script was
/// imported and the object made.
class __attribute__((visibility("hidden"))) Gil {  // hidden, as pybind11's types are
 public:
  Gil() {
    thread_local bool kept = false;
    if (!kept) {
      acquire_.inc_ref();
      kept = true;
    }
  }
  Gil(const Gil&) = delete;
  Gil& operator=(const Gil&) = delete;

 private:
  py::gil_scoped_acquire acquire_;
};

/// A Python object that may be copied and destroyed on any thread, holding the GIL or not (a component's `make`
/// keeps the script's module so).
using SharedObject = std::shared_ptr<const py::object>;
SharedObject share(py::object object);

/// A vector (1-D array) or a matrix (2-D array, row by row).
py::array_t<double> to_numpy(const Eigen::MatrixXd& m, bool vector);
/// A 1-D array of `size` numbers (a Python list or tuple is taken too); `what` names it in the error.
Eigen::VectorXd to_vector(const py::handle& value, Eigen::Index size, const std::string& what);
/// The script's PARAMS as a schema: {"name": {"kind": ..., "unit", "description", "default", "min", "max", "rows", "cols"}}.
sdk::ParamSchema schema_of(const py::module_& script);
py::dict params_dict(const sdk::ParamSchema& schema, const sdk::Params& params);
/// Imports `script` (its folder first on sys.path); throws std::runtime_error if it cannot, or if it defines no `cls`.
py::module_ import_script(const std::filesystem::path& script, const char* cls);
/// {"name", "h", "n", "m", "p", "q", "A0", "B0", "C0", "D0", "F01", "W", "V", "f01"}: the nominal model (1), its known
/// nonlinearity as a function f01(x, t) → array, and the scenario's exosystem model (2).
py::dict loop_context(const config::Scenario& scenario, const std::string& name);

/// The main of dobcsim-py-<role>: --script FILE is its own option, the rest is controller_main's or observer_main's.
int python_main(int argc, char** argv, runtime::Role role);

}  // namespace dobcsim::python
