#include "convert.h"

#include <stdexcept>
#include <string>

namespace dobcsim::dds {
using namespace runtime;

// The IDL enums mirror the core's, value for value.
static_assert(static_cast<int>(msg::STATE_FAILED) == static_cast<int>(ComponentState::Failed));
static_assert(static_cast<int>(msg::ROLE_RUNNER) == static_cast<int>(Role::Runner));
static_assert(static_cast<int>(msg::ABORT) == static_cast<int>(RunCommandKind::Abort));
static_assert(static_cast<int>(msg::ADMIT) == static_cast<int>(RunCommandKind::Admit));

namespace {
Eigen::VectorXd vec(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
std::vector<double> seq(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

Eigen::MatrixXd mat(const msg::Matrix& m, const char* what) {
  if (static_cast<std::size_t>(m.rows()) * m.cols() != m.data().size()) {
    throw std::invalid_argument(std::string(what) + " has " + std::to_string(m.data().size()) + " entries for a " +
                                std::to_string(m.rows()) + "×" + std::to_string(m.cols()) + " matrix");
  }
  Eigen::MatrixXd out(m.rows(), m.cols());
  for (std::uint32_t r = 0; r < m.rows(); ++r) {
    for (std::uint32_t c = 0; c < m.cols(); ++c) out(r, c) = m.data()[static_cast<std::size_t>(r) * m.cols() + c];
  }
  return out;
}
void mat(const Eigen::MatrixXd& m, msg::Matrix& out) {
  out.rows(static_cast<std::uint32_t>(m.rows()));
  out.cols(static_cast<std::uint32_t>(m.cols()));
  out.data().resize(static_cast<std::size_t>(m.size()));
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) out.data()[static_cast<std::size_t>(r * m.cols() + c)] = m(r, c);
  }
}
StepStamp stamp(const msg::StepStamp& s) { return {s.step(), s.t()}; }
void stamp(const StepStamp& s, msg::StepStamp& out) {
  out.step(s.step);
  out.t(s.t);
}
template <class T>
T checked(T m) {
  check_finite(m);
  return m;
}
// An enum value from the wire, range-checked: a peer built from another IDL version (or a rogue one) cannot
// smuggle in a value the core has no name for.
template <class E, class W>
E enum_from_wire(W value, E last, const char* what) {
  const auto v = static_cast<long long>(value);
  if (v < 0 || v > static_cast<long long>(last)) throw std::invalid_argument(std::string("unknown ") + what + " " + std::to_string(v));
  return static_cast<E>(v);
}
}  // namespace

PlantOutput to_core(const msg::PlantOutput& m) {
  return checked(PlantOutput{stamp(m.stamp()), vec(m.x()), vec(m.y()), vec(m.u_applied()), m.u_source()});
}
void to_dds(const PlantOutput& m, msg::PlantOutput& out) {
  stamp(m.stamp, out.stamp());
  out.x(seq(m.x));
  out.y(seq(m.y));
  out.u_applied(seq(m.u_applied));
  out.u_source(m.u_source);
}

Disturbance to_core(const msg::Disturbance& m) {
  Disturbance d{stamp(m.stamp()), mat(m.w(), "w"), mat(m.d(), "d"), mat(m.W_matrix(), "W"), mat(m.V_matrix(), "V")};
  if (d.W.rows() != d.W.cols() || d.w.rows() != d.W.rows() || d.V.cols() != d.W.rows() || d.d.rows() != d.V.rows() ||
      d.d.cols() != d.w.cols()) {
    throw std::invalid_argument("the shapes of w, d, W and V do not agree");
  }
  return checked(std::move(d));
}
void to_dds(const Disturbance& m, msg::Disturbance& out) {
  stamp(m.stamp, out.stamp());
  mat(m.w, out.w());
  mat(m.d, out.d());
  mat(m.W, out.W_matrix());
  mat(m.V, out.V_matrix());
}

Estimate to_core(const msg::Estimate& m) {
  return checked(Estimate{stamp(m.stamp()), m.observer(), vec(m.d_hat()), vec(m.w_hat()), vec(m.x_hat())});
}
void to_dds(const Estimate& m, msg::Estimate& out) {
  stamp(m.stamp, out.stamp());
  out.observer(m.observer);
  out.d_hat(seq(m.d_hat));
  out.w_hat(seq(m.w_hat));
  out.x_hat(seq(m.x_hat));
}

ControlCommand to_core(const msg::ControlCommand& m) {
  return checked(ControlCommand{stamp(m.stamp()), m.controller(), m.strength(), vec(m.u())});
}
void to_dds(const ControlCommand& m, msg::ControlCommand& out) {
  stamp(m.stamp, out.stamp());
  out.controller(m.controller);
  out.strength(m.strength);
  out.u(seq(m.u));
}

RunCommand to_core(const msg::RunCommand& m) {
  RunCommand c;
  c.seq = m.seq();
  c.kind = enum_from_wire(m.kind(), RunCommandKind::Admit, "run command kind");
  c.until_step = m.until_step();
  for (const auto& member : m.controllers()) c.controllers.push_back({member.name(), member.strength(), member.supervised()});
  c.reason = m.reason();
  for (const auto& b : m.members()) c.members.push_back({b.name(), enum_from_wire(b.role(), Role::Runner, "role"), b.identity()});
  for (const auto& b : m.refused()) c.refused.push_back({b.name(), enum_from_wire(b.role(), Role::Runner, "role"), b.identity()});
  return c;
}
void to_dds(const RunCommand& m, msg::RunCommand& out) {
  out.seq(m.seq);
  out.kind(static_cast<msg::RunCommandKind>(m.kind));
  out.until_step(m.until_step);
  out.controllers().clear();
  for (const auto& member : m.controllers) {
    msg::ControllerMember cm;
    cm.name(member.name);
    cm.strength(member.strength);
    cm.supervised(member.supervised);
    out.controllers().push_back(cm);
  }
  out.reason(m.reason);
  auto bindings = [](const std::vector<RunCommand::Binding>& in, std::vector<msg::Binding>& to) {
    to.clear();
    for (const auto& b : in) {
      msg::Binding mb;
      mb.name(b.name);
      mb.role(static_cast<msg::Role>(b.role));
      mb.identity(b.identity);
      to.push_back(mb);
    }
  };
  bindings(m.members, out.members());
  bindings(m.refused, out.refused());
}

Status to_core(const msg::ComponentStatus& m) {
  Status s;
  s.name = m.name();
  s.role = enum_from_wire(m.role(), Role::Runner, "role");
  s.state = enum_from_wire(m.state(), ComponentState::Failed, "component state");
  s.step = m.step();
  s.strength = m.strength();
  s.pid = m.pid();
  for (const auto& e : m.matches()) {
    const auto topic = topic_from_name(e.topic());
    if (!topic) throw std::invalid_argument("unknown topic '" + e.topic() + "' in the endpoint matches");
    s.matches.push_back({*topic, e.writer(), e.matched()});
  }
  s.message = m.message();
  const auto& st = m.stats();
  s.stats = {st.samples(), st.latency_p50_ms(), st.latency_p99_ms(), st.latency_max_ms(), st.deadline_misses(),
             st.owner_switches(), st.last_takeover_ms()};
  for (const auto& d : m.drops()) {
    const auto topic = topic_from_name(d.topic());
    if (!topic) throw std::invalid_argument("unknown topic '" + d.topic() + "' in the drop counts");
    s.drops.push_back({*topic, d.unbound(), d.malformed()});
  }
  return s;
}
void to_dds(const Status& m, msg::ComponentStatus& out) {
  out.name(m.name);
  out.role(static_cast<msg::Role>(m.role));
  out.state(static_cast<msg::ComponentState>(m.state));
  out.step(m.step);
  out.strength(m.strength);
  out.pid(m.pid);
  out.matches().clear();
  for (const auto& e : m.matches) {
    msg::EndpointMatch em;
    em.topic(std::string(topic_name(e.topic)));
    em.writer(e.writer);
    em.matched(e.matched);
    out.matches().push_back(em);
  }
  out.message(m.message);
  auto& st = out.stats();
  st.samples(m.stats.samples);
  st.latency_p50_ms(m.stats.latency_p50_ms);
  st.latency_p99_ms(m.stats.latency_p99_ms);
  st.latency_max_ms(m.stats.latency_max_ms);
  st.deadline_misses(m.stats.deadline_misses);
  st.owner_switches(m.stats.owner_switches);
  st.last_takeover_ms(m.stats.last_takeover_ms);
  out.drops().clear();
  for (const auto& d : m.drops) {
    msg::TopicDrops td;
    td.topic(std::string(topic_name(d.topic)));
    td.unbound(d.unbound);
    td.malformed(d.malformed);
    out.drops().push_back(td);
  }
}

RecordBatch to_core(const msg::RecordBatch& m) {
  RecordBatch b{m.source(), enum_from_wire(m.role(), Role::Runner, "role"), stamp(m.stamp()), mat(m.values(), "values"), m.text()};
  if (b.text.size() != b.count()) throw std::invalid_argument("text has " + std::to_string(b.text.size()) + " rows, values " +
                                                              std::to_string(b.count()));
  return checked(std::move(b));
}
void to_dds(const RecordBatch& m, msg::RecordBatch& out) {
  stamp(m.stamp, out.stamp());
  out.source(m.component);
  out.role(static_cast<msg::Role>(m.role));
  mat(m.values, out.values());
  out.text(m.text);
}

}  // namespace dobcsim::dds
