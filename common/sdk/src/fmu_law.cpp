// A co-simulation FMU as the control law (sdk/fmu_law.h has the order of the calls).
#include "dobcsim/sdk/fmu_law.h"

#include "dobcsim/config/readers.h"
#include "dobcsim/fmi/fmu.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dobcsim::sdk {
namespace {

using config::ConfigError;

bool real_type(fmi::VarType t) { return t == fmi::VarType::Float64 || t == fmi::VarType::Float32; }

class FmuLaw final : public ControlLaw {
 public:
  explicit FmuLaw(const ControllerContext& c)
      : settings_(*c.settings.fmu),
        name_(c.settings.name),
        key_("controllers." + c.settings.name + ".fmu"),
        n_(c.scenario.plant.model.states()),
        m_(c.scenario.plant.model.inputs()),
        h_(c.scenario.time.step),
        stop_(c.scenario.time.duration),
        fmu_(open()),
        inst_(instantiate()) {
    set_parameters();
    state_ = gather(settings_.state, settings_.where_state, key_ + ".state", n_, "x", fmi::Causality::Input);
    output_ = gather(settings_.output, settings_.where_output, key_ + ".output", m_, "u", fmi::Causality::Output);
  }

  Eigen::VectorXd update(const ControlInput& in) override {
    Eigen::VectorXd u;
    update_into(in, u);
    return u;
  }

  void update_into(const ControlInput& in, Eigen::VectorXd& u) override {
    if (in.x.size() != n_) throw std::invalid_argument("FMU law '" + name_ + "': x has the wrong size");
    if (!t_previous_) {
      inst_.enter_initialization(in.t, std::nullopt, stop_);
      inst_.exit_initialization();
    } else {
      inst_.do_step(*t_previous_, h_);  // the FMU's state from t_{k−1} to t_k, with the inputs set at t_{k−1}
    }
    t_previous_ = in.t;
    Eigen::Index at = 0;
    for (const auto& b : state_) {  // x_k into the state inputs
      inst_.set_float64(b, {in.x.data() + at, b.size()});
      at += static_cast<Eigen::Index>(b.size());
    }
    u.resize(m_);
    at = 0;
    for (const auto& b : output_) {  // u_k from the outputs (computed from the x just set)
      inst_.get_float64(b, {u.data() + at, b.size()});
      at += static_cast<Eigen::Index>(b.size());
    }
  }

 private:
  fmi::Fmu open() const {
    try {
      return fmi::Fmu::open(settings_.path, fmi::Kind::CoSimulation);
    } catch (const fmi::UsageError& e) {  // no co-simulation interface
      throw ConfigError(settings_.where, key_, e.what());
    }
  }

  fmi::Instance instantiate() const {
    fmi::InstanceOptions o;
    o.name = name_;
    const std::string who = name_, file = fmu_.file_name();
    const bool all = settings_.logging;
    o.log = [who, file, all](fmi::Status status, std::string_view category, std::string_view message) {
      if (status == fmi::Status::Ok && !all) return;
      std::fprintf(stderr, "controller %s: FMU %s %s [%.*s]: %.*s\n", who.c_str(), file.c_str(), fmi::to_string(status),
                   static_cast<int>(category.size()), category.data(), static_cast<int>(message.size()), message.data());
    };
    o.logging_on = true;
    return fmu_.instantiate(o);
  }

  fmi::Binding bind(const std::string& name, const config::SourceLocation& where, const std::string& key) const {
    try {
      return inst_.bind(name);
    } catch (const fmi::UsageError& e) {
      throw ConfigError(where, key, e.what());
    }
  }

  void set_parameters() {
    std::vector<const config::FmuSettings::Parameter*> structural, rest;
    for (const auto& p : settings_.parameters) {
      const auto b = bind(p.name, p.where, key_ + ".parameters." + p.name);
      (b.causality() == fmi::Causality::StructuralParameter ? structural : rest).push_back(&p);
    }
    if (!structural.empty()) {
      inst_.enter_configuration_mode();
      for (const auto* p : structural) set_parameter(*p);
      inst_.exit_configuration_mode();
    }
    for (const auto* p : rest) set_parameter(*p);
  }

  void set_parameter(const config::FmuSettings::Parameter& p) {
    const std::string key = key_ + ".parameters." + p.name;
    const auto b = bind(p.name, p.where, key);
    if (static_cast<std::size_t>(p.value.size()) != b.size()) {
      throw ConfigError(p.where, key, "the FMU's '" + p.name + "' has " + std::to_string(b.size()) + " values; the scenario gives " +
                                          std::to_string(p.value.size()));
    }
    std::vector<double> v;  // row-major, as FMI serialises arrays
    for (Eigen::Index r = 0; r < p.value.rows(); ++r) {
      for (Eigen::Index c = 0; c < p.value.cols(); ++c) v.push_back(p.value(r, c));
    }
    try {
      if (real_type(b.type())) {
        inst_.set_float64(b, v);
      } else if (b.type() == fmi::VarType::Boolean) {
        const auto flags = std::make_unique<bool[]>(v.size());
        for (std::size_t i = 0; i < v.size(); ++i) flags[i] = v[i] != 0.0;
        inst_.set_boolean(b, {flags.get(), v.size()});
      } else if (b.type() != fmi::VarType::String && b.type() != fmi::VarType::Binary && b.type() != fmi::VarType::Clock) {
        std::vector<std::int64_t> iv;
        for (double e : v) {
          if (e != std::floor(e) || std::abs(e) > 9.0e15) {
            throw ConfigError(p.where, key, "the FMU's '" + p.name + "' is an integer; " + config::format_double(e) + " is not one");
          }
          iv.push_back(static_cast<std::int64_t>(e));
        }
        inst_.set_int64(b, iv);
      } else {
        throw ConfigError(p.where, key, "the FMU's '" + p.name + "' is not a number (it cannot be set from the scenario)");
      }
    } catch (const fmi::UsageError& e) {
      throw ConfigError(p.where, key, e.what());
    }
  }

  std::vector<fmi::Binding> gather(const std::vector<std::string>& names, const config::SourceLocation& where,
                                   const std::string& key, Eigen::Index want, const char* what, fmi::Causality causality) const {
    std::vector<fmi::Binding> out;
    Eigen::Index total = 0;
    for (const auto& name : names) {
      auto b = bind(name, where, key);
      if (!real_type(b.type())) throw ConfigError(where, key, "the FMU's '" + name + "' is not a real number");
      if (b.causality() != causality) {
        throw ConfigError(where, key, "the FMU's '" + name + "' is not an " + fmi::to_string(causality) + " (its causality is " +
                                          fmi::to_string(b.causality()) + ")");
      }
      total += static_cast<Eigen::Index>(b.size());
      out.push_back(std::move(b));
    }
    if (total != want) {
      throw ConfigError(where, key, "the FMU variables named give " + std::to_string(total) + " values; " + what + " has " +
                                        std::to_string(want) + " (the plant section's size)");
    }
    return out;
  }

  const config::ControllerFmuSettings& settings_;
  std::string name_, key_;
  Eigen::Index n_, m_;
  double h_, stop_;
  fmi::Fmu fmu_;
  fmi::Instance inst_;
  std::vector<fmi::Binding> state_, output_;
  std::optional<double> t_previous_;  // t_{k−1}: the FMU has been initialized
};

}  // namespace

std::unique_ptr<ControlLaw> make_fmu_law(const ControllerContext& context) {
  if (!context.settings.fmu) throw std::invalid_argument("controller '" + context.settings.name + "' has no fmu section");
  return std::make_unique<FmuLaw>(context);
}

}  // namespace dobcsim::sdk
