// The one parameter system (config/params.h): the schema's kinds, defaults and shapes, and the built-in observers
// and laws declaring their keys with it (config/builtin_params.h), so that the scenario's keys, the resolved
// scenario and the reference follow from the declaration.
#include "dobcsim/config/builtin_params.h"
#include "dobcsim/config/params.h"
#include "dobcsim/config/scenario.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace dobcsim::config {
namespace {
namespace fs = std::filesystem;

// The message of the ConfigError `f` raises; fails the test if it raises none.
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return {};
}

Params parse(const std::string& yaml, const ParamSchema& schema, const LoopSizes& sizes = {4, 1, 4, 2}) {
  const auto doc = ConfigNode::parse(yaml, "p.yaml");
  return Params::parse(&doc, schema, sizes, doc.where());
}

TEST(ParamSchema, AChoiceTakesOnlyItsWordsAndItsDefault) {
  const auto schema = ParamSchema().choice("mode", {"zoh", "euler"}, "discretisation", "zoh");
  EXPECT_EQ(parse("{}", schema).string("mode"), "zoh");
  EXPECT_EQ(parse("{mode: euler}", schema).string("mode"), "euler");
  const auto msg = error_of([&] { parse("{mode: rk4}", schema); });
  EXPECT_NE(msg.find("p.yaml:1:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'rk4' is not one of: zoh, euler"), std::string::npos) << msg;
  EXPECT_THROW(ParamSchema().choice("mode", {"a", "b"}, "x", "c"), std::invalid_argument);
}

TEST(ParamSchema, AnAbsentVectorOrMatrixIsEmptyOrItsFillOfTheDeclaredShape) {
  const auto schema = ParamSchema()
                          .vector("w0", "q", "", "zeros when absent", false, ParamFill::Zeros)
                          .matrix("Q", "n", "n", "", "identity when absent", false, ParamFill::Identity)
                          .matrix("K", "m", "n", "", "empty when absent", false);
  const auto p = parse("{}", schema, {3, 1, 2, 2});
  EXPECT_EQ(p.vector("w0"), Eigen::VectorXd::Zero(2));
  EXPECT_EQ(p.matrix("Q"), Eigen::MatrixXd::Identity(3, 3));
  EXPECT_EQ(p.matrix("K").size(), 0);
  EXPECT_FALSE(p.has("K"));
  EXPECT_TRUE(p.has("Q"));
  EXPECT_EQ(param_default_text(*schema.find("w0")), "0");
  EXPECT_EQ(param_default_text(*schema.find("Q")), "identity");
  EXPECT_THROW(ParamSchema().vector("v", "n", "", "x", false, ParamFill::Identity), std::invalid_argument);
}

TEST(ParamSchema, AShapeMayBeASumOfTheLoopsSizes) {
  const auto schema = ParamSchema().matrix("L", "n+q", "p", "", "full-order gain");
  const LoopSizes sizes{4, 1, 3, 2};
  EXPECT_EQ(parse("{L: {zeros: [6, 3]}}", schema, sizes).matrix("L").rows(), 6);
  const auto msg = error_of([&] { parse("{L: {zeros: [4, 3]}}", schema, sizes); });
  EXPECT_NE(msg.find("6"), std::string::npos) << msg;  // the expected rows, n + q
  EXPECT_THROW(ParamSchema().matrix("L", "n+", "p", "", "x"), std::invalid_argument);
  EXPECT_THROW(ParamSchema().matrix("L", "n+r", "p", "", "x"), std::invalid_argument);
}

TEST(ParamSchema, ANumberOutOfRangeAndAMissingOneAreNamed) {
  const auto schema = ParamSchema().number("epsilon", "", "Riccati ε", {0.0, 1e6, true});
  EXPECT_EQ(parse("{epsilon: 0.5}", schema).number("epsilon"), 0.5);
  auto msg = error_of([&] { parse("{epsilon: 0}", schema); });
  EXPECT_NE(msg.find("parameter 'epsilon' = 0 is out of range: expected 0 < value ≤ 1e+06"), std::string::npos) << msg;
  msg = error_of([&] { parse("{}", schema); });
  EXPECT_NE(msg.find("missing parameter 'epsilon'"), std::string::npos) << msg;
}

// ---- The built-ins, on the same schema ----

class BuiltinParams : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dobcsim-params-test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    fs::copy_file(std::string(DOBCSIM_SOURCE_DIR) + "/scenarios/a4d/a4d.yaml", dir_ / "a4d.yaml");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  fs::path dir_;
};

const char* kBoth = R"(include: a4d.yaml
name: t
observers:
  fo: {kind: full_order, design: {alpha: 0.5}, x_hat0: [0.1, 0, 0, 0]}
controllers:
  dobc: {law: dobc, K: [[2.3165, 9.9455, 4.0004, 13.8525]], observer: dob}
  robust: {law: robust, epsilon: 0.1, D: {transpose: [[0, 0, 50, 0]]}, E: [[0, 1, 0, 0]]}
)";

// Every parameter every built-in schema declares is a key of its section in the reference, with its unit; the
// SDK's components of the built-ins carry the same schema (their `--params`).
TEST_F(BuiltinParams, EveryDeclaredParameterIsAKeyOfTheReference) {
  const std::string ref = scenario_key_reference();
  const auto table_of = [&](const std::string& section) {
    const auto b = ref.find("\n`" + section + "`:");
    EXPECT_NE(b, std::string::npos) << section;
    return ref.substr(b, ref.find("\n`", b + 1) - b);
  };
  const auto obs = table_of("observers.NAME"), ctl = table_of("controllers.NAME");
  std::size_t declared = 0;
  for (ObserverKind k : builtin_observer_kinds()) {
    for (const auto& p : observer_schema(k).specs()) {
      EXPECT_NE(obs.find("| `" + p.name + "` |"), std::string::npos) << p.name;
      ++declared;
    }
  }
  for (ControllerLaw l : builtin_laws()) {
    for (const auto& p : law_schema(l).specs()) {
      EXPECT_NE(ctl.find("| `" + p.name + "` |"), std::string::npos) << p.name;
      ++declared;
    }
  }
  EXPECT_GE(declared, 10U);  // L, w_hat0, discretization; L, w_hat0, x_hat0; K, K; epsilon, Q, D, E
  EXPECT_NE(obs.find("| `x_hat0` | vector | state units | 0 | n entries |"), std::string::npos) << obs;
  EXPECT_NE(ctl.find("| `Q` | matrix |  | identity | n × n |"), std::string::npos) << ctl;
}

// Loaded, the values are the schema's: given, defaulted (zeros, the identity, a choice) or designed; written back,
// they load to the same values and, but for the derived section, the same text.
TEST_F(BuiltinParams, TheValuesAreGivenDefaultedOrDesignedAndRoundTrip) {
  const auto s = load_scenario(write("s.yaml", kBoth));
  const auto& dob = s.observer("dob");
  EXPECT_EQ(dob.values.string("discretization"), "zoh");
  EXPECT_EQ(dob.values.vector("w_hat0"), Eigen::VectorXd::Zero(2));
  EXPECT_EQ(dob.L().rows(), 2);
  const auto& fo = s.observer("fo");
  EXPECT_EQ(fo.L().rows(), 6);  // (n + q) × p, from the design
  EXPECT_EQ(fo.L().cols(), 4);
  EXPECT_DOUBLE_EQ(fo.values.vector("x_hat0")[0], 0.1);
  const auto& robust = s.controller("robust");
  EXPECT_EQ(robust.values.matrix("Q"), Eigen::MatrixXd::Identity(4, 4));
  EXPECT_EQ(robust.robust_design().epsilon, 0.1);
  ASSERT_TRUE(robust.robust_result.has_value());
  EXPECT_EQ(robust.K(), robust.robust_result->K);
  std::ostringstream resolved;
  write_scenario(s, resolved);
  EXPECT_NE(resolved.str().find("discretization: zoh"), std::string::npos);
  const auto again = load_scenario(write("r.yaml", resolved.str()));
  EXPECT_EQ(again.observer("fo").L(), fo.L());  // the designed L was written back
  EXPECT_EQ(again.controller("robust").K(), robust.K());
  // From there on the text is a fixed point (the first file also holds the design's certificate, which a given L
  // does not have).
  std::ostringstream twice, thrice;
  write_scenario(again, twice);
  write_scenario(load_scenario(write("r2.yaml", twice.str())), thrice);
  EXPECT_EQ(thrice.str(), twice.str());
  EXPECT_EQ(twice.str().substr(0, twice.str().find("derived:")), resolved.str().substr(0, resolved.str().find("derived:")));
}

// A key of another kind is refused at its line, naming the kind's own parameters and whose the key is.
TEST_F(BuiltinParams, AKeyOfAnotherKindNamesTheKindsOwnParameters) {
  const auto load = [&](const std::string& text) { return error_of([&] { load_scenario(write("s.yaml", text)); }); };
  auto msg = load("include: a4d.yaml\nname: t\nobservers:\n  dob: {x_hat0: [0, 0, 0, 0]}\n"
                  "controllers:\n  a: {law: dobc, K: [[2.3165, 9.9455, 4.0004, 13.8525]], observer: dob}\n");
  EXPECT_NE(msg.find("s.yaml:4:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'x_hat0' does not apply to observer disturbance, whose parameters are L, w_hat0, discretization "
                     "('x_hat0' is a parameter of full_order)"),
            std::string::npos)
      << msg;
  msg = load("include: a4d.yaml\nname: t\ncontrollers:\n  a: {law: dobc, epsilon: 0.5, K: [[2.3165, 9.9455, 4.0004, "
             "13.8525]], observer: dob}\n");
  EXPECT_NE(msg.find("'epsilon' does not apply to law dobc, whose parameters are K ('epsilon' is a parameter of robust)"),
            std::string::npos)
      << msg;
  msg = load("include: a4d.yaml\nname: t\ncontrollers:\n  a: {law: robust, epsilon: 2e6, D: {transpose: [[0, 0, 50, 0]]}, "
             "E: [[0, 1, 0, 0]]}\n");
  EXPECT_NE(msg.find("parameter 'epsilon' = 2e+06 is out of range: expected 0 < value ≤ 1e+06"), std::string::npos) << msg;
  msg = load("include: a4d.yaml\nname: t\ncontrollers:\n  a: {law: robust, epsilon: 0.5, E: [[0, 1, 0, 0]]}\n");
  EXPECT_NE(msg.find("controllers.a.D: is required"), std::string::npos) << msg;
}

}  // namespace
}  // namespace dobcsim::config
