// A control law in Python (`component: python:LAW.py`); the script's contract is in main.cpp.
#include "python_law.h"

#include "python_common.h"

#include <stdexcept>
#include <string>

namespace fs = std::filesystem;

namespace dobcsim::python {
namespace {

// A Python `Law` behind the SDK's interface. Python errors become std::runtime_error with the traceback's message.
class PythonLaw final : public sdk::ControlLaw {
 public:
  explicit PythonLaw(py::object law) : law_(std::move(law)), update_(law_.attr("update")) {}  // holding the GIL
  ~PythonLaw() override {
    const Gil gil;
    update_ = py::object();
    law_ = py::object();
  }
  PythonLaw(const PythonLaw&) = delete;
  PythonLaw& operator=(const PythonLaw&) = delete;
  Eigen::VectorXd update(const sdk::ControlInput& in) override {
    const Gil gil;
    try {
      const py::object result = update_(in.k, in.t, to_numpy(in.x, true), to_numpy(in.d_hat, true));
      // numpy turns None into NaN, which would be reported as a non-finite input: say what happened instead.
      if (result.is_none()) throw std::runtime_error("Law.update returned None (no `return u`?); expected a 1-D array of the inputs u_k");
      const auto u = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(result);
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
  const auto module = import_script(script, "Law");
  sdk::ControllerComponent c;
  c.name = "python:" + fs::absolute(script).string();
  c.description = "Python law " + fs::absolute(script).string();
  c.schema = schema_of(module);
  const auto schema = c.schema;
  c.make = [module = share(module), schema](const sdk::ControllerContext& ctx) -> std::unique_ptr<sdk::ControlLaw> {
    const Gil gil;
    auto context = loop_context(ctx.scenario, ctx.settings.name);
    context["observer"] = ctx.settings.observer;
    try {
      return std::make_unique<PythonLaw>(module->attr("Law")(params_dict(schema, ctx.params), context));
    } catch (const py::error_already_set& e) {
      throw std::invalid_argument(std::string("Python Law(params, context) failed: ") + e.what());
    }
  };
  return c;
}

}  // namespace dobcsim::python
