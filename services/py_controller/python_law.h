#pragma once
// A control law written in Python behind the SDK's ControlLaw (dobcsim-py-controller, and the benchmark of its
// cost per step). The interpreter must be running (py::scoped_interpreter) on the thread that calls these.
#include "dobcsim/sdk/controller.h"

#include <filesystem>

namespace dobcsim::python {

/// The controller component of the Python file `script` (class Law, optional PARAMS; see main.cpp), named
/// "python:<absolute path>". Throws std::runtime_error if the file cannot be imported or defines no Law.
sdk::ControllerComponent load_python_controller(const std::filesystem::path& script);

}  // namespace dobcsim::python
