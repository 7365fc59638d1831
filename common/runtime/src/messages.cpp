#include "dobcsim/runtime/messages.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dobcsim::runtime {

std::string_view topic_name(Topic topic) {
  switch (topic) {
    case Topic::PlantOutput: return "dobcsim/plant/output";
    case Topic::Disturbance: return "dobcsim/disturbance";
    case Topic::Estimate: return "dobcsim/estimate";
    case Topic::Control: return "dobcsim/control";
    case Topic::RunCommand: return "dobcsim/run/command";
    case Topic::Status: return "dobcsim/run/status";
    case Topic::Record: return "dobcsim/record";
  }
  return "?";
}

std::string_view role_name(Role role) {
  switch (role) {
    case Role::Plant: return "plant";
    case Role::Disturbance: return "disturbance";
    case Role::Observer: return "observer";
    case Role::Controller: return "controller";
    case Role::Runner: return "runner";
  }
  return "?";
}

std::string_view state_name(ComponentState state) {
  switch (state) {
    case ComponentState::Starting: return "starting";
    case ComponentState::Ready: return "ready";
    case ComponentState::Running: return "running";
    case ComponentState::Paused: return "paused";
    case ComponentState::Done: return "done";
    case ComponentState::Failed: return "failed";
  }
  return "?";
}

Topic topic_of(const Message& message) {
  struct Visitor {
    Topic operator()(const PlantOutput&) const { return Topic::PlantOutput; }
    Topic operator()(const Disturbance&) const { return Topic::Disturbance; }
    Topic operator()(const Estimate&) const { return Topic::Estimate; }
    Topic operator()(const ControlCommand&) const { return Topic::Control; }
    Topic operator()(const RunCommand&) const { return Topic::RunCommand; }
    Topic operator()(const Status&) const { return Topic::Status; }
    Topic operator()(const RecordBatch&) const { return Topic::Record; }
  };
  return std::visit(Visitor{}, message);
}

namespace {
void check(const Eigen::MatrixXd& m, const char* field) {
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    if (!std::isfinite(m.data()[i])) {
      std::ostringstream os;
      os << field << "[" << i + 1 << "] = " << m.data()[i] << " is not finite";
      throw std::invalid_argument(os.str());
    }
  }
}
void check_t(const StepStamp& s) {
  if (!std::isfinite(s.t)) throw std::invalid_argument("t is not finite");
}
}  // namespace

void require_finite(const Message& message) {
  struct Visitor {
    void operator()(const PlantOutput& m) const {
      check_t(m.stamp);
      check(m.x, "x");
      check(m.y, "y");
      check(m.u_applied, "u_applied");
    }
    void operator()(const Disturbance& m) const {
      check_t(m.stamp);
      check(m.w, "w");
      check(m.d, "d");
      check(m.W, "W");
      check(m.V, "V");
    }
    void operator()(const Estimate& m) const {
      check_t(m.stamp);
      check(m.d_hat, "d_hat");
      check(m.w_hat, "w_hat");
      check(m.x_hat, "x_hat");
    }
    void operator()(const ControlCommand& m) const {
      check_t(m.stamp);
      check(m.u, "u");
    }
    void operator()(const RunCommand&) const {}
    void operator()(const Status&) const {}
    void operator()(const RecordBatch& m) const {
      check_t(m.stamp);
      check(m.values, "values");
    }
  };
  std::visit(Visitor{}, message);
}

}  // namespace dobcsim::runtime
