// An observer in Python (`component: python:OBS.py`). The script defines PARAMS (optional, as for a law) and
//
//   class Observer:
//       def __init__(self, params, context): ...          # context: python_common.h's loop_context
//       def initial(self): return d_hat, w_hat, x_hat      # before any sample has arrived
//       def update(self, k, t, x, y, u_previous): return d_hat, w_hat, x_hat
//       def predict(self, k, t): return d_hat, w_hat, x_hat   # optional: a lost sample; None → hold
//
// numpy arrays in and out; w_hat may be None (an observer with no exosystem model). The equations are the SDK's
// (sdk/observer.h); u_previous is empty at the first sample. Python errors fail the component with their message.
#include "python_observer.h"

#include "python_common.h"

#include <stdexcept>
#include <string>

namespace fs = std::filesystem;

namespace dobcsim::python {
namespace {

class PythonObserver final : public sdk::Observer {
 public:
  PythonObserver(py::object observer, sdk::LoopSizes sizes) : obj_(std::move(observer)), sizes_(sizes) {  // holding the GIL
    has_predict_ = py::hasattr(obj_, "predict");
  }
  ~PythonObserver() override {
    const Gil gil;
    obj_ = py::object();
  }
  PythonObserver(const PythonObserver&) = delete;
  PythonObserver& operator=(const PythonObserver&) = delete;
  sdk::EstimateValue initial() const override {
    const Gil gil;
    return call("initial", [&] { return obj_.attr("initial")(); });
  }
  sdk::EstimateValue update(const sdk::ObserverInput& in) override {
    const Gil gil;
    return call("update", [&] {
      return obj_.attr("update")(in.k, in.t, to_numpy(in.x, true), to_numpy(in.y, true), to_numpy(in.u_previous, true));
    });
  }
  std::optional<sdk::EstimateValue> predict(std::uint64_t k, double t) override {
    if (!has_predict_) return std::nullopt;
    const Gil gil;
    std::optional<sdk::EstimateValue> out;
    try {
      const py::object r = obj_.attr("predict")(k, t);
      if (!r.is_none()) out = value_of(r, "predict");
    } catch (const py::error_already_set& e) {
      throw std::runtime_error(std::string("Python: ") + e.what());
    }
    return out;
  }

 private:
  template <class F>
  sdk::EstimateValue call(const char* method, F&& f) const {
    try {
      return value_of(f(), method);
    } catch (const py::error_already_set& e) {
      throw std::runtime_error(std::string("Python: ") + e.what());
    }
  }
  // (d_hat, w_hat or None, x_hat), sizes checked here (the service checks them again, with the step).
  sdk::EstimateValue value_of(const py::object& r, const char* method) const {
    const std::string who = std::string("Observer.") + method;
    if (r.is_none()) throw std::runtime_error(who + " returned None (no `return`?); expected (d_hat, w_hat, x_hat)");
    if (!py::isinstance<py::tuple>(r) || py::len(r) != 3) throw std::runtime_error(who + " must return (d_hat, w_hat, x_hat)");
    const auto t = r.cast<py::tuple>();
    sdk::EstimateValue v;
    v.d_hat = to_vector(t[0], sizes_.m, who + "'s d_hat");
    if (!t[1].is_none()) v.w_hat = to_vector(t[1], sizes_.q, who + "'s w_hat");
    v.x_hat = to_vector(t[2], sizes_.n, who + "'s x_hat");
    return v;
  }

  py::object obj_;
  sdk::LoopSizes sizes_;
  bool has_predict_ = false;
};

}  // namespace

sdk::ObserverComponent load_python_observer(const fs::path& script) {
  const auto module = import_script(script, "Observer");
  sdk::ObserverComponent c;
  c.name = "python:" + fs::absolute(script).string();
  c.description = "Python observer " + fs::absolute(script).string();
  c.schema = schema_of(module);
  const auto schema = c.schema;
  c.make = [module = share(module), schema](const sdk::ObserverContext& ctx) -> std::unique_ptr<sdk::Observer> {
    const Gil gil;
    const auto context = loop_context(ctx.scenario, ctx.settings.name);
    try {
      return std::make_unique<PythonObserver>(module->attr("Observer")(params_dict(schema, ctx.params), context), ctx.sizes());
    } catch (const py::error_already_set& e) {
      throw std::invalid_argument(std::string("Python Observer(params, context) failed: ") + e.what());
    }
  };
  return c;
}

}  // namespace dobcsim::python
