#include "python_common.h"

#include "dobcsim/runtime/component.h"
#include "dobcsim/sdk/main.h"
#include "python_law.h"
#include "python_observer.h"

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace fs = std::filesystem;

namespace dobcsim::python {

SharedObject share(py::object object) {
  return SharedObject(new py::object(std::move(object)), [](const py::object* o) {
    const Gil gil;
    delete o;
  });
}

py::array_t<double> to_numpy(const Eigen::MatrixXd& m, bool vector) {
  if (vector) {
    py::array_t<double> a(static_cast<py::ssize_t>(m.size()));
    // An empty vector (an empty param) has no data pointer: memcpy must not see it (UBSan: nonnull argument).
    if (m.size() > 0) std::memcpy(a.mutable_data(), m.data(), sizeof(double) * static_cast<std::size_t>(m.size()));
    return a;
  }
  py::array_t<double> a({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto r = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) r(i, j) = m(i, j);
  }
  return a;
}

Eigen::VectorXd to_vector(const py::handle& value, Eigen::Index size, const std::string& what) {
  // numpy turns None into NaN, which would be reported later as a non-finite number: say what happened instead.
  if (value.is_none()) throw std::runtime_error(what + " is None (no `return`?); expected a 1-D array of " + std::to_string(size) + " numbers");
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a || a.ndim() > 1) throw std::runtime_error(what + " must be a 1-D array of " + std::to_string(size) + " numbers");
  if (a.size() != size) {
    throw std::runtime_error(what + " has " + std::to_string(a.size()) + " entries, expected " + std::to_string(size));
  }
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.size());
}

sdk::ParamSchema schema_of(const py::module_& script) {
  sdk::ParamSchema schema;
  if (!py::hasattr(script, "PARAMS")) return schema;
  for (const auto& [key, value] : script.attr("PARAMS").cast<py::dict>()) {
    const auto name = key.cast<std::string>();
    const auto spec = value.cast<py::dict>();
    auto get = [&](const char* k, std::string fallback = {}) { return spec.contains(k) ? py::str(spec[k]).cast<std::string>() : fallback; };
    const std::string kind = get("kind", "number");
    const std::string unit = get("unit"), description = get("description");
    sdk::ParamRange range;
    if (spec.contains("min")) range.min = spec["min"].cast<double>();
    if (spec.contains("max")) range.max = spec["max"].cast<double>();
    if (kind == "number") {
      schema.number(name, unit, description, range, spec.contains("default") ? std::optional(spec["default"].cast<double>()) : std::nullopt);
    } else if (kind == "integer") {
      schema.integer(name, description, range, spec.contains("default") ? std::optional(spec["default"].cast<std::int64_t>()) : std::nullopt);
    } else if (kind == "bool") {
      schema.boolean(name, description, spec.contains("default") ? std::optional(spec["default"].cast<bool>()) : std::nullopt);
    } else if (kind == "string") {
      schema.string(name, description, spec.contains("default") ? std::optional(spec["default"].cast<std::string>()) : std::nullopt);
    } else if (kind == "vector") {
      schema.vector(name, get("size"), unit, description, !spec.contains("optional"));
    } else if (kind == "matrix") {
      schema.matrix(name, get("rows"), get("cols"), unit, description, !spec.contains("optional"));
    } else {
      throw std::invalid_argument("PARAMS['" + name + "']: kind '" + kind + "' is not one of number, integer, bool, string, vector, matrix");
    }
  }
  return schema;
}

py::dict params_dict(const sdk::ParamSchema& schema, const sdk::Params& p) {
  py::dict d;
  for (const auto& s : schema.specs()) {
    switch (s.kind) {
      case sdk::ParamKind::Number: d[s.name.c_str()] = p.number(s.name); break;
      case sdk::ParamKind::Integer: d[s.name.c_str()] = p.integer(s.name); break;
      case sdk::ParamKind::Bool: d[s.name.c_str()] = p.boolean(s.name); break;
      case sdk::ParamKind::String:
      case sdk::ParamKind::Choice: d[s.name.c_str()] = p.string(s.name); break;
      case sdk::ParamKind::Vector: d[s.name.c_str()] = to_numpy(p.vector(s.name), true); break;
      case sdk::ParamKind::Matrix: d[s.name.c_str()] = to_numpy(p.matrix(s.name), false); break;
    }
  }
  return d;
}

py::module_ import_script(const fs::path& script, const char* cls) {
  const fs::path file = fs::absolute(script);
  if (!fs::is_regular_file(file)) throw std::runtime_error("no such file");
  py::module_ module;
  try {
    py::module_::import("sys").attr("path").attr("insert")(0, file.parent_path().string());
    module = py::module_::import(file.stem().string().c_str());
  } catch (const py::error_already_set& e) {
    throw std::runtime_error(std::string("Python: ") + e.what());
  }
  if (!py::hasattr(module, cls)) throw std::runtime_error(std::string("it defines no class ") + cls);
  return module;
}

py::dict loop_context(const config::Scenario& s, const std::string& name) {
  const auto& m = s.plant.model;
  py::dict c;
  c["name"] = name;
  c["h"] = s.time.step;
  c["n"] = m.states();
  c["m"] = m.inputs();
  c["p"] = m.outputs();
  c["q"] = s.disturbance.W.rows();
  c["A0"] = to_numpy(m.A0, false);
  c["B0"] = to_numpy(m.B0, false);
  c["C0"] = to_numpy(m.C0, false);
  c["D0"] = to_numpy(m.D0, false);
  c["F01"] = to_numpy(m.F01.cols() > 0 ? m.F01 : Eigen::MatrixXd::Zero(m.states(), 0), false);
  c["W"] = to_numpy(s.disturbance.W, false);
  c["V"] = to_numpy(s.disturbance.V, false);
  const auto f01 = m.f01;  // f01(x, t) of model (1): the nonlinearity the model knows (empty if none)
  const auto n = m.states();
  c["f01"] = py::cpp_function([f01, n](const py::object& x, double t) {
    if (f01.dimension() == 0) return to_numpy(Eigen::VectorXd(0), true);
    return to_numpy(f01(t, to_vector(x, n, "f01's x")), true);
  });
  return c;
}

int python_main(int argc, char** argv, runtime::Role role) {
  const bool observer = role == runtime::Role::Observer;
  const std::string cls = observer ? "Observer" : "Law";
  // --script FILE is this executable's own option; the rest goes to controller_main / observer_main.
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
  const std::string description =
      observer ? "dobcsim-py-observer --script OBS.py: an observer written in Python (class Observer with initial() and "
                 "update(k, t, x, y, u_previous) -> (d_hat, w_hat, x_hat)), run as an observer of the loop; the scenario "
                 "names it component: python:OBS.py"
               : "dobcsim-py-controller --script LAW.py: a control law written in Python (class Law with "
                 "update(k, t, x, d_hat) -> u), run as a controller of the loop; the scenario names it "
                 "component: python:LAW.py";
  if (script.empty() && !help) {
    std::fprintf(stderr, "%s: --script FILE.py is required (the Python file that defines class %s)\n", argv[0], cls.c_str());
    return kExitBadInput;
  }
  py::scoped_interpreter interpreter;
  const int n = static_cast<int>(rest.size());
  try {
    // Loaded holding the GIL; run without it (python_common.h: each call into Python takes it).
    if (observer) {
      std::vector<sdk::ObserverComponent> components;
      if (!script.empty()) components.push_back(load_python_observer(script));
      const py::gil_scoped_release nogil;
      return sdk::observer_main(n, rest.data(), std::move(components), description);
    }
    std::vector<sdk::ControllerComponent> components;
    if (!script.empty()) components.push_back(load_python_controller(script));
    const py::gil_scoped_release nogil;
    return sdk::controller_main(n, rest.data(), std::move(components), description);
  } catch (const std::exception& e) {  // loading the script (the mains map their own errors to exit codes)
    std::fprintf(stderr, "%s: cannot load %s: %s\n", argv[0], script.c_str(), e.what());
    return kExitBadInput;
  }
}

}  // namespace dobcsim::python
