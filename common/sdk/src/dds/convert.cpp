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
// Assignments into existing storage (Eigen and std::vector reallocate only when the size grows).
void vec(const std::vector<double>& v, Eigen::VectorXd& out) {
  out = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
void seq(const Eigen::VectorXd& v, std::vector<double>& out) { out.assign(v.data(), v.data() + v.size()); }

// A row-major IDL matrix into a column-major one.
void mat(const msg::Matrix& m, const char* what, Eigen::MatrixXd& out) {
  if (static_cast<std::size_t>(m.rows()) * m.cols() != m.data().size()) {
    throw std::invalid_argument(std::string(what) + " has " + std::to_string(m.data().size()) + " entries for a " +
                                std::to_string(m.rows()) + "×" + std::to_string(m.cols()) + " matrix");
  }
  out = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      m.data().data(), static_cast<Eigen::Index>(m.rows()), static_cast<Eigen::Index>(m.cols()));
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
// An enum value from the wire, range-checked: a peer built from another IDL version (or a rogue one) cannot
// smuggle in a value the core has no name for.
template <class E, class W>
E enum_from_wire(W value, E last, const char* what) {
  const auto v = static_cast<long long>(value);
  if (v < 0 || v > static_cast<long long>(last)) throw std::invalid_argument(std::string("unknown ") + what + " " + std::to_string(v));
  return static_cast<E>(v);
}
}  // namespace

void to_core(const msg::PlantOutput& m, PlantOutput& out) {
  out.stamp = stamp(m.stamp());
  vec(m.x(), out.x);
  vec(m.y(), out.y);
  vec(m.u_applied(), out.u_applied);
  out.u_source = m.u_source();
  check_finite(out);
}
void to_dds(const PlantOutput& m, msg::PlantOutput& out) {
  stamp(m.stamp, out.stamp());
  seq(m.x, out.x());
  seq(m.y, out.y());
  seq(m.u_applied, out.u_applied());
  out.u_source(m.u_source);
}

void to_core(const msg::Disturbance& m, Disturbance& d) {
  d.stamp = stamp(m.stamp());
  mat(m.w(), "w", d.w);
  mat(m.d(), "d", d.d);
  mat(m.W_matrix(), "W", d.W);
  mat(m.V_matrix(), "V", d.V);
  if (d.W.rows() != d.W.cols() || d.w.rows() != d.W.rows() || d.V.cols() != d.W.rows() || d.d.rows() != d.V.rows() ||
      d.d.cols() != d.w.cols()) {
    throw std::invalid_argument("the shapes of w, d, W and V do not agree");
  }
  check_finite(d);
}
void to_dds(const Disturbance& m, msg::Disturbance& out) {
  stamp(m.stamp, out.stamp());
  mat(m.w, out.w());
  mat(m.d, out.d());
  mat(m.W, out.W_matrix());
  mat(m.V, out.V_matrix());
}

void to_core(const msg::Estimate& m, Estimate& out) {
  out.stamp = stamp(m.stamp());
  out.observer = m.observer();
  vec(m.d_hat(), out.d_hat);
  vec(m.w_hat(), out.w_hat);
  vec(m.x_hat(), out.x_hat);
  check_finite(out);
}
void to_dds(const Estimate& m, msg::Estimate& out) {
  stamp(m.stamp, out.stamp());
  out.observer(m.observer);
  seq(m.d_hat, out.d_hat());
  seq(m.w_hat, out.w_hat());
  seq(m.x_hat, out.x_hat());
}

void to_core(const msg::ControlCommand& m, ControlCommand& out) {
  out.stamp = stamp(m.stamp());
  out.controller = m.controller();
  out.strength = m.strength();
  vec(m.u(), out.u);
  check_finite(out);
}
void to_dds(const ControlCommand& m, msg::ControlCommand& out) {
  stamp(m.stamp, out.stamp());
  out.controller(m.controller);
  out.strength(m.strength);
  seq(m.u, out.u());
}

// A run command, assigned into `out` element by element: a repeat of the same command (the runner re-sends it while
// members change or a hold lasts) allocates nothing. The enums are checked first, so a bad command leaves no trace.
void to_core(const msg::RunCommand& m, RunCommand& out) {
  const auto kind = enum_from_wire(m.kind(), RunCommandKind::Admit, "run command kind");
  for (const auto* list : {&m.members(), &m.refused()}) {
    for (const auto& b : *list) enum_from_wire(b.role(), Role::Runner, "role");
  }
  out.seq = m.seq();
  out.kind = kind;
  out.until_step = m.until_step();
  out.controllers.resize(m.controllers().size());
  for (std::size_t i = 0; i < m.controllers().size(); ++i) {
    const auto& member = m.controllers()[i];
    out.controllers[i].name = member.name();
    out.controllers[i].strength = member.strength();
    out.controllers[i].supervised = member.supervised();
  }
  out.reason = m.reason();
  auto bindings = [](const std::vector<msg::Binding>& in, std::vector<RunCommand::Binding>& to) {
    to.resize(in.size());
    for (std::size_t i = 0; i < in.size(); ++i) {
      to[i].name = in[i].name();
      to[i].role = static_cast<Role>(in[i].role());
      to[i].identity = in[i].identity();
    }
  };
  bindings(m.members(), out.members);
  bindings(m.refused(), out.refused);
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

void to_core(const msg::ComponentStatus& m, Status& out) {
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
  for (const auto& l : m.links()) {
    s.links.push_back({l.link(), l.sent(), l.delivered(), l.lost(), l.late(), l.unarrived(), l.delay_mean_ms(),
                       l.delay_p50_ms(), l.delay_p99_ms(), l.delay_max_ms(), l.transport_mean_ms()});
  }
  out = std::move(s);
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
  out.links().clear();
  for (const auto& l : m.links) {
    msg::LinkReport lr;
    lr.link(l.link);
    lr.sent(l.sent);
    lr.delivered(l.delivered);
    lr.lost(l.lost);
    lr.late(l.late);
    lr.unarrived(l.unarrived);
    lr.delay_mean_ms(l.delay_mean_ms);
    lr.delay_p50_ms(l.delay_p50_ms);
    lr.delay_p99_ms(l.delay_p99_ms);
    lr.delay_max_ms(l.delay_max_ms);
    lr.transport_mean_ms(l.transport_mean_ms);
    out.links().push_back(lr);
  }
}

void to_core(const msg::RecordBatch& m, RecordBatch& b) {
  b.component = m.source();
  b.role = enum_from_wire(m.role(), Role::Runner, "role");
  b.stamp = stamp(m.stamp());
  mat(m.values(), "values", b.values);
  b.text = m.text();
  if (b.text.size() != b.count()) throw std::invalid_argument("text has " + std::to_string(b.text.size()) + " rows, values " +
                                                              std::to_string(b.count()));
  check_finite(b);
}
void to_dds(const RecordBatch& m, msg::RecordBatch& out) {
  stamp(m.stamp, out.stamp());
  out.source(m.component);
  out.role(static_cast<msg::Role>(m.role));
  mat(m.values, out.values());
  out.text(m.text);
}

}  // namespace dobcsim::dds
