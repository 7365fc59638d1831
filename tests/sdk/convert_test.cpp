// The one conversion per message and direction between the IDL types and the core's (common/sdk/src/dds/convert.h):
// every field survives core → IDL → core, IDL matrices are row-major on the wire (checked against a layout written
// by hand, not against to_dds), and what to_core refuses it names: the field, the value, what was expected.
#include "dds/convert.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace dobcsim::dds {
namespace {
using namespace runtime;

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(Convert, ThePlantOutputSurvivesARoundTrip) {
  PlantOutput p;
  p.stamp = {17, 0.017};
  p.x = Eigen::Vector4d(1, -2, 3.5, 1e-300);
  p.y = Eigen::Vector2d(0.25, -0.5);
  p.u_applied = Eigen::VectorXd::Constant(1, -7.0);
  p.u_source = "dobc";
  msg::PlantOutput wire;
  to_dds(p, wire);
  EXPECT_EQ(wire.x(), (std::vector<double>{1, -2, 3.5, 1e-300}));
  const auto back = to_core(wire);
  EXPECT_EQ(back.stamp.step, 17u);
  EXPECT_EQ(back.stamp.t, 0.017);
  EXPECT_EQ(back.x, p.x);
  EXPECT_EQ(back.y, p.y);
  EXPECT_EQ(back.u_applied, p.u_applied);
  EXPECT_EQ(back.u_source, "dobc");
  wire.x()[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_of([&] { to_core(wire); }).find("x[3] = nan is not finite"), std::string::npos) << error_of([&] { to_core(wire); });
}

// msg::Matrix is row-major (dobcsim.idl): rows = 2, cols = 3, data 1..6 is [[1, 2, 3], [4, 5, 6]].
TEST(Convert, MatricesAreRowMajorOnTheWireAndTheirShapesAreChecked) {
  msg::Disturbance wire;
  wire.stamp().step(40);
  wire.w().rows(2);
  wire.w().cols(3);
  wire.w().data({1, 2, 3, 4, 5, 6});
  wire.d().rows(1);
  wire.d().cols(3);
  wire.d().data({10, 20, 30});
  wire.W_matrix().rows(2);
  wire.W_matrix().cols(2);
  wire.W_matrix().data({0, 5, -5, 0});
  wire.V_matrix().rows(1);
  wire.V_matrix().cols(2);
  wire.V_matrix().data({25, 0});
  const auto d = to_core(wire);
  EXPECT_EQ(d.w(0, 1), 2.0);
  EXPECT_EQ(d.w(1, 0), 4.0);
  EXPECT_EQ(d.W(0, 1), 5.0);
  EXPECT_EQ(d.W(1, 0), -5.0);
  EXPECT_EQ(d.count(), 3u);
  EXPECT_TRUE(d.covers(42));
  EXPECT_FALSE(d.covers(43));
  msg::Disturbance again;
  to_dds(d, again);
  EXPECT_EQ(again.w().data(), wire.w().data());
  EXPECT_EQ(again.W_matrix().data(), wire.W_matrix().data());
  EXPECT_EQ(again.w().rows(), 2u);

  auto bad = wire;
  bad.w().data({1, 2, 3, 4, 5});
  EXPECT_EQ(error_of([&] { to_core(bad); }), "w has 5 entries for a 2×3 matrix");
  bad = wire;
  bad.V_matrix().cols(1);
  bad.V_matrix().data({25});
  EXPECT_EQ(error_of([&] { to_core(bad); }), "the shapes of w, d, W and V do not agree");
}

TEST(Convert, EstimatesCommandsAndRecordBatchesSurviveARoundTrip) {
  Estimate e;
  e.stamp = {3, 0.003};
  e.observer = "dob";
  e.d_hat = Eigen::VectorXd::Constant(1, 0.5);
  e.w_hat = Eigen::Vector2d(1, 2);
  e.x_hat = Eigen::Vector4d(1, 2, 3, 4);
  msg::Estimate we;
  to_dds(e, we);
  const auto eb = to_core(we);
  EXPECT_EQ(eb.observer, "dob");
  EXPECT_EQ(eb.w_hat, e.w_hat);
  EXPECT_EQ(eb.x_hat, e.x_hat);

  ControlCommand c;
  c.stamp = {9, 0.009};
  c.controller = "standby";
  c.strength = 10;
  c.u = Eigen::VectorXd::Constant(1, -1.25);
  msg::ControlCommand wc;
  to_dds(c, wc);
  const auto cb = to_core(wc);
  EXPECT_EQ(cb.controller, "standby");
  EXPECT_EQ(cb.strength, 10);
  EXPECT_EQ(cb.u, c.u);
  wc.u()[0] = std::numeric_limits<double>::infinity();
  EXPECT_NE(error_of([&] { to_core(wc); }).find("u[1] = inf is not finite"), std::string::npos) << error_of([&] { to_core(wc); });

  RecordBatch r;
  r.component = "plant";
  r.role = Role::Plant;
  r.stamp = {100, 0.1};
  r.values.resize(2, 3);
  r.values << 1, 2, 3, 4, 5, 6;
  r.text = {"dobc", "robust"};
  msg::RecordBatch wr;
  to_dds(r, wr);
  EXPECT_EQ(wr.values().data(), (std::vector<double>{1, 2, 3, 4, 5, 6})) << "a row of the batch is a row on the wire";
  const auto rb = to_core(wr);
  EXPECT_EQ(rb.values, r.values);
  EXPECT_EQ(rb.text, r.text);
  EXPECT_EQ(rb.count(), 2u);
  wr.text({"dobc"});
  EXPECT_EQ(error_of([&] { to_core(wr); }), "text has 1 rows, values 2");
}

TEST(Convert, RunCommandsAndStatusesSurviveARoundTripAndUnknownEnumsAreRefused) {
  RunCommand rc;
  rc.seq = 7;
  rc.kind = RunCommandKind::Admit;
  rc.until_step = 1234;
  rc.controllers = {{"dobc", 20, true}, {"robust", 10, false}};
  rc.reason = "why";
  rc.members = {{"plant", Role::Plant, "CN=plant"}, {"dobc", Role::Controller, "CN=dobc"}};
  rc.refused = {{"rogue", Role::Observer, "CN=rogue"}};
  msg::RunCommand wire;
  to_dds(rc, wire);
  RunCommand back;
  to_core(wire, back);
  EXPECT_EQ(back.seq, 7u);
  EXPECT_EQ(back.kind, RunCommandKind::Admit);
  EXPECT_EQ(back.until_step, 1234u);
  ASSERT_EQ(back.controllers.size(), 2u);
  EXPECT_EQ(back.controllers[1].name, "robust");
  EXPECT_EQ(back.controllers[0].strength, 20);
  EXPECT_TRUE(back.controllers[0].supervised);
  EXPECT_FALSE(back.controllers[1].supervised);
  ASSERT_EQ(back.members.size(), 2u);
  EXPECT_EQ(back.members[1].role, Role::Controller);
  EXPECT_EQ(back.members[1].identity, "CN=dobc");
  ASSERT_EQ(back.refused.size(), 1u);
  EXPECT_EQ(back.refused[0].name, "rogue");
  EXPECT_EQ(back.reason, "why");
  auto bad = wire;
  bad.kind(static_cast<msg::RunCommandKind>(9));
  EXPECT_EQ(error_of([&] { to_core(bad, back); }), "unknown run command kind 9");
  bad = wire;
  bad.members()[0].role(static_cast<msg::Role>(42));
  EXPECT_EQ(error_of([&] { to_core(bad, back); }), "unknown role 42");

  Status s;
  s.name = "dob";
  s.role = Role::Observer;
  s.state = ComponentState::Running;
  s.step = 99;
  s.strength = 0;
  s.pid = 4321;
  s.matches = {{Topic::Estimate, true, 2}, {Topic::PlantOutput, false, 1}};
  s.message = "waiting";
  s.stats = {10, 0.1, 0.2, 0.3, 4, 5, 6.5};
  s.drops = {{Topic::Control, 3, 1}};
  msg::ComponentStatus ws;
  to_dds(s, ws);
  EXPECT_EQ(ws.matches()[0].topic(), "dobcsim/estimate") << "topics travel by name";
  const auto sb = to_core(ws);
  EXPECT_EQ(sb.name, "dob");
  EXPECT_EQ(sb.role, Role::Observer);
  EXPECT_EQ(sb.state, ComponentState::Running);
  EXPECT_EQ(sb.step, 99u);
  EXPECT_EQ(sb.pid, 4321);
  ASSERT_EQ(sb.matches.size(), 2u);
  EXPECT_EQ(sb.matches[1].topic, Topic::PlantOutput);
  EXPECT_FALSE(sb.matches[1].writer);
  EXPECT_EQ(sb.matches[0].matched, 2);
  EXPECT_EQ(sb.stats.deadline_misses, 4u);
  EXPECT_EQ(sb.stats.last_takeover_ms, 6.5);
  ASSERT_EQ(sb.drops.size(), 1u);
  EXPECT_EQ(sb.drops[0].topic, Topic::Control);
  EXPECT_EQ(sb.drops[0].unbound, 3u);
  auto unknown = ws;
  unknown.matches()[0].topic("dobcsim/nope");
  EXPECT_EQ(error_of([&] { to_core(unknown); }), "unknown topic 'dobcsim/nope' in the endpoint matches");
  unknown = ws;
  unknown.state(static_cast<msg::ComponentState>(6));
  EXPECT_EQ(error_of([&] { to_core(unknown); }), "unknown component state 6");
}

}  // namespace
}  // namespace dobcsim::dds
