#include "python_law.h"

#include <pybind11/embed.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstring>
#include <stdexcept>
#include <string>

namespace py = pybind11;
namespace fs = std::filesystem;

namespace dobcsim::python {
namespace {
py::array_t<double> to_numpy(const Eigen::MatrixXd& m, bool vector) {
  if (vector) {
    py::array_t<double> a(static_cast<py::ssize_t>(m.size()));
    std::memcpy(a.mutable_data(), m.data(), sizeof(double) * static_cast<std::size_t>(m.size()));
    return a;
  }
  py::array_t<double> a({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto r = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) r(i, j) = m(i, j);
  }
  return a;
}

// The script's PARAMS as a schema: {"name": {"kind": ..., "unit", "description", "default", "min", "max", "rows", "cols"}}.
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
      case sdk::ParamKind::String: d[s.name.c_str()] = p.string(s.name); break;
      case sdk::ParamKind::Vector: d[s.name.c_str()] = to_numpy(p.vector(s.name), true); break;
      case sdk::ParamKind::Matrix: d[s.name.c_str()] = to_numpy(p.matrix(s.name), false); break;
    }
  }
  return d;
}

// A Python `Law` behind the SDK's interface. Python errors become std::runtime_error with the traceback's message.
class PythonLaw final : public sdk::ControlLaw {
 public:
  explicit PythonLaw(py::object law) : law_(std::move(law)), update_(law_.attr("update")) {}
  Eigen::VectorXd update(const sdk::ControlInput& in) override {
    try {
      const auto u = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(
          update_(in.k, in.t, to_numpy(in.x, true), to_numpy(in.d_hat, true)));
      if (!u || u.ndim() > 1) throw std::runtime_error("Law.update must return a 1-D array of the inputs u_k");
      return Eigen::Map<const Eigen::VectorXd>(u.data(), u.size());
    } catch (const py::error_already_set& e) {
      throw std::runtime_error(std::string("Python: ") + e.what());
    }
  }

 private:
  py::object law_;
  py::object update_;
};

}  // namespace

sdk::ControllerComponent load_python_controller(const fs::path& script) {
  const fs::path file = fs::absolute(script);
  if (!fs::is_regular_file(file)) throw std::runtime_error("no such file");
  py::module_ module;
  try {
    py::module_::import("sys").attr("path").attr("insert")(0, file.parent_path().string());
    module = py::module_::import(file.stem().string().c_str());
  } catch (const py::error_already_set& e) {
    throw std::runtime_error(std::string("Python: ") + e.what());
  }
  if (!py::hasattr(module, "Law")) throw std::runtime_error("it defines no class Law");
  sdk::ControllerComponent c;
  c.name = "python:" + file.string();
  c.description = "Python law " + file.string();
  c.schema = schema_of(module);
  const auto schema = c.schema;
  c.make = [module, schema](const sdk::ControllerContext& ctx) -> std::unique_ptr<sdk::ControlLaw> {
    py::dict context;
    const auto sizes = ctx.sizes();
    context["name"] = ctx.settings.name;
    context["h"] = ctx.scenario.time.step;
    context["n"] = sizes.n;
    context["m"] = sizes.m;
    context["p"] = sizes.p;
    context["q"] = sizes.q;
    context["observer"] = ctx.settings.observer;
    try {
      return std::make_unique<PythonLaw>(module.attr("Law")(params_dict(schema, ctx.params), context));
    } catch (const py::error_already_set& e) {
      throw std::invalid_argument(std::string("Python Law(params, context) failed: ") + e.what());
    }
  };
  return c;
}

}  // namespace dobcsim::python
