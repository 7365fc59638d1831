#pragma once
// An observer written in Python behind the SDK's Observer (dobcsim-py-observer). The interpreter must be running.
#include "dobcsim/sdk/observer.h"

#include <filesystem>

namespace dobcsim::python {

/// The observer component of the Python file `script` (class Observer, optional PARAMS; see python_observer.cpp),
/// named "python:<absolute path>". Throws std::runtime_error if the file cannot be imported or defines no Observer.
sdk::ObserverComponent load_python_observer(const std::filesystem::path& script);

}  // namespace dobcsim::python
