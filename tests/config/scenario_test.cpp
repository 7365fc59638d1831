#include "dobcsim/config/readers.h"
#include "dobcsim/config/scenario.h"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

namespace dobcsim::config {
namespace {
namespace fs = std::filesystem;

const std::string kA4d = std::string(DOBCSIM_SOURCE_DIR) + "/scenarios/a4d/";

// A scenario file in a fresh temporary folder; a4d.yaml is copied next to it so that includes work.
class ScenarioFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dobcsim-config-test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    fs::copy_file(kA4d + "a4d.yaml", dir_ / "a4d.yaml", fs::copy_options::overwrite_existing);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  // The message of the ConfigError that loading `text` raises; fails the test if it loads.
  std::string error_of(const std::string& text) {
    const auto path = write("s.yaml", text);
    try {
      load_scenario(path);
    } catch (const ConfigError& e) {
      return e.what();
    }
    ADD_FAILURE() << "loaded without error:\n" << text;
    return {};
  }
  fs::path dir_;
};

const char* kDobcTail = R"(
name: t
controllers:
  dobc: {law: dobc, K: [[2.3165, 9.9455, 4.0004, 13.8525]], observer: dob}
)";

TEST_F(ScenarioFiles, PaperScenariosLoad) {
  const auto dobc = load_scenario(kA4d + "dobc.yaml");
  EXPECT_EQ(dobc.time.steps, 20000u);
  EXPECT_EQ(dobc.plant.model.states(), 4);
  EXPECT_DOUBLE_EQ(dobc.plant.model.f01.terms().at(0).omega, 10 * std::numbers::pi);
  EXPECT_EQ(dobc.controller("dobc").observer, "dob");
  const auto robust = load_scenario(kA4d + "robust.yaml");
  const auto& c = robust.controller("robust");
  ASSERT_TRUE(c.robust_result.has_value());
  EXPECT_EQ(c.K().rows(), 1);
  EXPECT_GT(c.robust_result->min_eigenvalue_P, 0.0);
}

TEST_F(ScenarioFiles, ResolvedScenarioRoundTripsBitForBit) {
  for (const char* f : {"dobc.yaml", "robust.yaml"}) {
    const auto s = load_scenario(kA4d + f);
    std::ostringstream once;
    write_scenario(s, once);
    const auto again = parse_scenario(ConfigNode::parse(once.str(), "resolved"), "resolved");
    std::ostringstream twice;
    write_scenario(again, twice);
    EXPECT_EQ(once.str(), twice.str()) << f;
    EXPECT_EQ((s.controllers[0].K() - again.controllers[0].K()).norm(), 0.0);
    EXPECT_EQ((s.plant.model.A0 - again.plant.model.A0).norm(), 0.0);
  }
}

TEST_F(ScenarioFiles, ANetworkSectionRoundTripsAndItsErrorsSayWhatWasExpected) {
  const std::string net = std::string("include: a4d.yaml\n") + kDobcTail +
                          "network:\n  seed: 4\n  links:\n"
                          "    controller->plant: {delay: {normal: {mean: 0.01, std: 0.002}}, loss: 0.05}\n"
                          "    plant->observer: {delay: {empirical: [0, 0.001, 0.004]}, on_missing: predict,\n"
                          "                      loss: {gilbert_elliott: {p: 0.01, r: 0.5}}}\n";
  const auto s = load_scenario(write("net.yaml", net));
  ASSERT_EQ(s.network.links.size(), 2u);
  EXPECT_EQ(s.network.links[0].first, net::LinkKind::PlantToObserver);  // stored in the registry's order
  const auto* act = s.network.find(net::LinkKind::ControllerToPlant);
  ASSERT_NE(act, nullptr);
  EXPECT_DOUBLE_EQ(act->delay.max, 0.018);  // default truncation: mean + 4 std
  EXPECT_DOUBLE_EQ(s.network.find(net::LinkKind::PlantToObserver)->loss.stationary_rate(), 0.01 / 0.51);
  std::ostringstream once, twice;
  write_scenario(s, once);
  write_scenario(parse_scenario(ConfigNode::parse(once.str(), "resolved"), "resolved"), twice);
  EXPECT_EQ(once.str(), twice.str());

  auto err = [&](const std::string& links) {
    return error_of(std::string("include: a4d.yaml\n") + kDobcTail + "network:\n  links:\n" + links);
  };
  auto msg = err("    observer->plant: {delay: 0.01}\n");
  EXPECT_NE(msg.find("s.yaml:8:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown link 'observer->plant'"), std::string::npos) << msg;
  msg = err("    controller->plant: {delay: -0.01}\n");
  EXPECT_NE(msg.find("network.links.controller->plant.delay"), std::string::npos) << msg;
  msg = err("    controller->plant: {on_missing: predict}\n");
  EXPECT_NE(msg.find("only on plant->observer"), std::string::npos) << msg;
  msg = err("    controller->plant: {loss: 1.5}\n");
  EXPECT_NE(msg.find("1.5"), std::string::npos) << msg;
  msg = err("    controller->plant: {delay: {normal: {mean: 0.01, std: 0.01, min: 0.0099, max: 0.01}}}\n");
  EXPECT_NE(msg.find("at least std/10 wide"), std::string::npos) << msg;
  msg = err("    controller->plant: {delay: {gamma: [1, 2]}}\n");
  EXPECT_NE(msg.find("unknown delay distribution 'gamma'"), std::string::npos) << msg;
  // Real time takes modelled links too (held on the monotonic clock: services/timed_link.h).
  const auto rt = load_scenario(write("rt.yaml", std::string("include: a4d.yaml\n") + kDobcTail +
                                                    "run: {mode: realtime}\nnetwork: {links: {controller->plant: {delay: 0.01}}}\n"));
  ASSERT_EQ(rt.network.links.size(), 1u);
  EXPECT_EQ(rt.network.links[0].second.delay.a, 0.01);
}

TEST_F(ScenarioFiles, MalformedYamlNamesFileAndLine) {
  const auto msg = error_of("include: a4d.yaml\nname: t\ncontrollers:\n  dobc: {law: dobc, K: [[1, 2]\n");
  EXPECT_NE(msg.find("s.yaml:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("malformed YAML"), std::string::npos) << msg;
}

// A quote left open is reported where it opens, whatever yaml-cpp made of the rest: the file ends inside the value,
// or the value runs on to the next quote of the file (the keys in between vanish; a missing key was reported).
TEST_F(ScenarioFiles, AnUnterminatedQuoteIsReportedWhereItOpens) {
  const std::string tail = std::string(kDobcTail).substr(std::string(kDobcTail).find("controllers:"));
  // The file ends inside the value.
  auto msg = error_of("include: a4d.yaml\nname: \"abc\n" + tail);
  EXPECT_EQ(msg.find((dir_ / "s.yaml").string() + ":2:7: malformed YAML: unterminated quote: the \" that opens the value of "
                     "name is never closed; expected a closing \" on the same line"), 0u) << msg;
  // The value runs on to the next quote, three lines down: yaml-cpp fails there, or not at all.
  msg = error_of("include: a4d.yaml\nname: \"abc\n" + tail + "description: \"a run\"\n");
  EXPECT_EQ(msg.find((dir_ / "s.yaml").string() + ":2:7: malformed YAML: unterminated quote: the \" that opens a value is "
                     "not closed on its line (the next \" is at line 5, column 14"), 0u) << msg;
  msg = error_of("include: a4d.yaml\ndescription: \"the\nname: t\"\n" + tail);
  EXPECT_EQ(msg.find((dir_ / "s.yaml").string() + ":2:14: malformed YAML: unterminated quote: the \" that opens the value "
                     "of description is not closed on its line (the next \" is at line 3, column 8"), 0u) << msg;
  EXPECT_EQ(msg.find("missing"), std::string::npos) << msg;
  // In a flow sequence, and single quotes ('' is a quote inside them).
  msg = error_of("include: a4d.yaml\nname: t\ncontrollers:\n  dobc: {law: dobc, K: [[2.3165, \"9.9455, 4.0004, 13.8525]], "
                 "observer: dob}\n");
  EXPECT_EQ(msg.find((dir_ / "s.yaml").string() + ":4:34: malformed YAML: unterminated quote: the \" that opens a value is "
                     "never closed"), 0u) << msg;
  msg = error_of("include: a4d.yaml\nname: 'it''s\n" + tail);
  EXPECT_EQ(msg.find((dir_ / "s.yaml").string() + ":2:7: malformed YAML: unterminated quote: the ' that opens the value of "
                     "name is never closed; expected a closing ' on the same line"), 0u) << msg;
  msg = error_of("include: a4d.yaml\n\"name: t\n" + tail);
  EXPECT_EQ(msg.find((dir_ / "s.yaml").string() + ":2:1: malformed YAML: unterminated quote"), 0u) << msg;
  // Quotes that close on their line, and quotes inside plain values, are fine; so is a quote in a comment.
  const auto fine = write("fine.yaml", "include: a4d.yaml  # the paper's \"A4D\n" + tail +
                                           "name: 'fine'\ndescription: the paper's law, \"as is\"\n"
                                           "signals: {u: [{name: 'δe (it''s)', unit: \"deg\"}]}\n");
  const auto loaded = load_scenario(fine);
  EXPECT_EQ(loaded.description, "the paper's law, \"as is\"");
  ASSERT_EQ(loaded.signals.u.size(), 1u);
  EXPECT_EQ(loaded.signals.u[0].name, "δe (it's)");
}

TEST_F(ScenarioFiles, UnknownKeyIsNamedWithTheExpectedOnes) {
  const auto msg = error_of(std::string("include: a4d.yaml\nplant: {gain: 3}\n") + kDobcTail);
  EXPECT_NE(msg.find("s.yaml:2:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("plant.gain"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'gain'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("A0"), std::string::npos) << msg;
}

// plant.fmu: its own mistakes at their file:line (what the FMU has is checked when it is opened: fmu_plant_tests).
TEST_F(ScenarioFiles, AnFmuPlantsKeysAreCheckedAtTheirLine) {
  std::ofstream(dir_ / "m.fmu") << "not checked at load";
  const auto missing = error_of(std::string("include: a4d.yaml\nplant:\n  fmu: {path: nowhere.fmu, state: x}\n") + kDobcTail);
  EXPECT_NE(missing.find("s.yaml:3:"), std::string::npos) << missing;
  EXPECT_NE(missing.find("no FMU file " + (dir_ / "nowhere.fmu").string()), std::string::npos) << missing;
  const auto source = error_of(std::string("include: a4d.yaml\nplant:\n  fmu: {path: m.fmu, inputs: {u: w}, state: x}\n") + kDobcTail);
  EXPECT_NE(source.find("plant.fmu.inputs.u"), std::string::npos) << source;
  EXPECT_NE(source.find("u+d"), std::string::npos) << source;
  const auto no_state = error_of(std::string("include: a4d.yaml\nplant:\n  fmu: {path: m.fmu}\n") + kDobcTail);
  EXPECT_NE(no_state.find("state"), std::string::npos) << no_state;
  const auto both = error_of(std::string("include: a4d.yaml\nplant:\n  component: mine\n  fmu: {path: m.fmu, state: x}\n") + kDobcTail);
  EXPECT_NE(both.find("either a component or an FMU"), std::string::npos) << both;
  const auto interface = error_of(std::string("include: a4d.yaml\nplant:\n  fmu: {path: m.fmu, interface: cs, state: x}\n") + kDobcTail);
  EXPECT_NE(interface.find("co-simulation"), std::string::npos) << interface;
  // The resolved scenario keeps the FMU's parameters as numbers (a sweep varies plant.fmu.parameters.A[2][1]).
  const auto ok = write("ok.yaml", std::string("include: a4d.yaml\nplant:\n  fmu: {path: m.fmu, parameters: {k: 2, A: {identity: 2}, v: [1, 2]}, state: x}\n") + kDobcTail);
  std::ostringstream out;
  write_scenario(load_scenario(ok), out);
  EXPECT_NE(out.str().find("      A:\n        - [1, 0]\n        - [0, 1]\n"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("v: [1, 2]"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("m.fmu"), std::string::npos) << out.str();
}

TEST_F(ScenarioFiles, WrongMatrixSizeSaysWhatWasExpected) {
  const auto msg = error_of(std::string("include: a4d.yaml\nplant: {B0: [[1], [2], [3]]}\n") + kDobcTail);
  EXPECT_NE(msg.find("plant.B0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("3×1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected 4×"), std::string::npos) << msg;
  const auto ragged = error_of(std::string("include: a4d.yaml\ndisturbance: {W: [[0, 5], [-5]]}\n") + kDobcTail);
  EXPECT_NE(ragged.find("disturbance.W[2]"), std::string::npos) << ragged;
}

TEST_F(ScenarioFiles, NonFiniteNumbersAreRefused) {
  for (const char* bad : {".nan", ".inf", "-.inf"}) {
    const auto msg = error_of(std::string("include: a4d.yaml\nplant: {x0: [0.2, ") + bad + ", 0.3, -0.2]}\n" + kDobcTail);
    EXPECT_NE(msg.find("plant.x0[2]"), std::string::npos) << msg;
    EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;
  }
  const auto text = error_of(std::string("include: a4d.yaml\ntime: {step: fast, duration: 1}\n") + kDobcTail);
  EXPECT_NE(text.find("time.step"), std::string::npos) << text;
  EXPECT_NE(text.find("expected a number"), std::string::npos) << text;
  // An entry beyond 1e15 is named where it is, not later as a gain that does not stabilise the plant.
  const auto huge = error_of(std::string("include: a4d.yaml\nplant: {A0: [[1e308, 32.37, 0, 32.2], [-0.00014, -1.475, 1, 0], "
                                         "[-0.0111, -34.72, -2.793, 0], [0, 0, 1, 0]]}\n") + kDobcTail);
  EXPECT_NE(huge.find("plant.A0[1][1]"), std::string::npos) << huge;
  EXPECT_NE(huge.find("too large for a matrix or vector entry: at most 1e+15"), std::string::npos) << huge;
  EXPECT_EQ(huge.find("Hurwitz"), std::string::npos) << huge;
}

TEST_F(ScenarioFiles, EpsilonWithoutStabilisingSolutionReportsTheRange) {
  const auto msg = error_of(R"(include: a4d.yaml
name: t
controllers:
  robust: {law: robust, epsilon: 0.5, D: {transpose: [[0, 0, 50, 0]]}, E: [[0, 1, 0, 0]]}
)");
  EXPECT_NE(msg.find("controllers.robust.epsilon"), std::string::npos) << msg;
  EXPECT_NE(msg.find("0.5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("0.382"), std::string::npos) << msg;  // the solvable range
}

TEST_F(ScenarioFiles, UnstableGainAndObserverAreRefused) {
  const auto k = error_of(R"(include: a4d.yaml
name: t
controllers:
  dobc: {law: dobc, K: [[0, 0, 0, -5]], observer: dob}
)");
  EXPECT_NE(k.find("controllers.dobc.K"), std::string::npos) << k;
  EXPECT_NE(k.find("not Hurwitz"), std::string::npos) << k;
  const auto l = error_of(std::string("include: a4d.yaml\nobservers: {dob: {L: [[0, -1, 0, 0], [0, -1, 0, 0]]}}\n") + kDobcTail);
  EXPECT_NE(l.find("observers.dob.L"), std::string::npos) << l;
  EXPECT_NE(l.find("W + L B0 V is not Hurwitz"), std::string::npos) << l;
}

TEST_F(ScenarioFiles, ALooseLipschitzWeightIsRefused) {
  const auto msg = error_of(std::string("include: a4d.yaml\nplant: {U1: [[0,0,0,0],[0,0,0,0],[0,0.5,0,0],[0,0,0,0]]}\n") + kDobcTail);
  EXPECT_NE(msg.find("plant.U1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Assumption 1"), std::string::npos) << msg;
}

TEST_F(ScenarioFiles, MissingIncludeAndCycleAreReported) {
  const auto missing = error_of("include: nowhere.yaml\n");
  EXPECT_NE(missing.find("nowhere.yaml"), std::string::npos) << missing;
  write("loop.yaml", "include: s.yaml\n");
  const auto cycle = error_of("include: loop.yaml\n");
  EXPECT_NE(cycle.find("cycle"), std::string::npos) << cycle;
}

TEST_F(ScenarioFiles, DurationMustBeWholeSteps) {
  const auto msg = error_of(std::string("include: a4d.yaml\ntime: {step: 0.003, duration: 1}\n") + kDobcTail);
  EXPECT_NE(msg.find("time.duration"), std::string::npos) << msg;
  EXPECT_NE(msg.find("whole number of steps"), std::string::npos) << msg;
}

TEST_F(ScenarioFiles, DuplicateKeysAndReservedNames) {
  const auto dup = error_of("include: a4d.yaml\nname: a\nname: b\n");
  EXPECT_NE(dup.find("duplicate key"), std::string::npos) << dup;
  const auto reserved = error_of(R"(include: a4d.yaml
name: t
controllers:
  plant: {law: dobc, K: [[2.3165, 9.9455, 4.0004, 13.8525]], observer: dob}
)");
  EXPECT_NE(reserved.find("reserved"), std::string::npos) << reserved;
}

TEST_F(ScenarioFiles, ADerivedSectionMustHoldWhatTheLoaderComputes) {
  // Written by hand into an input: refused, naming the key, the value and the computed one.
  const auto steps = error_of(std::string("include: a4d.yaml\ntime: {step: 0.001, duration: 8}\nderived: {steps: 5}\n") + kDobcTail);
  EXPECT_NE(steps.find("s.yaml:3:"), std::string::npos) << steps;
  EXPECT_NE(steps.find("derived.steps"), std::string::npos) << steps;
  EXPECT_NE(steps.find("value '5' is not what the loader computes ('8000')"), std::string::npos) << steps;
  EXPECT_NE(steps.find("remove it"), std::string::npos) << steps;
  const auto unknown = error_of(std::string("include: a4d.yaml\nderived: {gain_margin: 3}\n") + kDobcTail);
  EXPECT_NE(unknown.find("derived.gain_margin"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("unknown key 'gain_margin'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("steps, eig_A0"), std::string::npos) << unknown;
  // Agreeing entries are accepted, as in every resolved file.
  EXPECT_NO_THROW(load_scenario(write("ok.yaml", std::string("include: a4d.yaml\nderived: {steps: 20000}\n") + kDobcTail)));
  // A resolved file whose numbers were edited without its derived section no longer passes for resolved.
  std::ostringstream resolved;
  write_scenario(load_scenario(kA4d + "dobc.yaml"), resolved);
  std::string edited = resolved.str();
  const auto at = edited.find("duration: 20");
  ASSERT_NE(at, std::string::npos) << edited;
  edited.replace(at, 12, "duration: 10");
  try {
    parse_scenario(ConfigNode::parse(edited, "edited"), "edited");
    ADD_FAILURE() << "an edited resolved file loaded";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("derived.steps: value '20000' is not what the loader computes ('10000')"),
              std::string::npos) << e.what();
  }
}

// Each limit on what the loader reads is a ConfigError at the including line, naming the limit.
TEST_F(ScenarioFiles, OnlyRegularFilesAreIncluded) {
  fs::create_directories(dir_ / "folder");
  const auto folder = error_of("include: folder\n");
  EXPECT_NE(folder.find("s.yaml:1:"), std::string::npos) << folder;
  EXPECT_NE(folder.find("is a folder; expected a regular file"), std::string::npos) << folder;
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  const auto fifo = error_of("include: fifo\n");  // before: waited forever for a writer
  EXPECT_NE(fifo.find("s.yaml:1:"), std::string::npos) << fifo;
  EXPECT_NE(fifo.find("is a FIFO"), std::string::npos) << fifo;
  const auto zero = error_of("include: /dev/zero\n");
  EXPECT_NE(zero.find("is a character device"), std::string::npos) << zero;
  fs::create_symlink(dir_ / "loop2", dir_ / "loop1");
  fs::create_symlink(dir_ / "loop1", dir_ / "loop2");
  const auto loop = error_of("name: t\ninclude: [a4d.yaml, loop1]\n");
  EXPECT_NE(loop.find("s.yaml:2:"), std::string::npos) << loop;
  EXPECT_NE(loop.find("loop1"), std::string::npos) << loop;
  EXPECT_NE(loop.find(std::strerror(ELOOP)), std::string::npos) << loop;
  try {
    load_scenario(dir_.string());
    ADD_FAILURE() << "a folder loaded as a scenario";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(dir_.string() + ": scenario file is a folder"), std::string::npos) << e.what();
  }
}

TEST_F(ScenarioFiles, FileSizesAreLimited) {
  const std::string comment = "# " + std::string(98, 'x') + "\n";  // 100 bytes
  std::string big;
  for (std::size_t i = 0; i < kMaxFileBytes / 100 + 1; ++i) big += comment;
  write("big.yaml", big);
  const auto one = error_of("include: big.yaml\n");
  EXPECT_NE(one.find("s.yaml:1:"), std::string::npos) << one;
  EXPECT_NE(one.find("has " + std::to_string(big.size()) + " bytes"), std::string::npos) << one;
  EXPECT_NE(one.find("at most 4194304 (4 MiB)"), std::string::npos) << one;
  big.resize(kMaxFileBytes - 200);  // just under the limit for one file, but five of them are over the total
  std::string list = "include: [";
  for (int i = 0; i < 5; ++i) {
    write("part" + std::to_string(i) + ".yaml", big);
    list += std::string(i ? ", " : "") + "part" + std::to_string(i) + ".yaml";
  }
  const auto all = error_of(list + "]\n");
  EXPECT_NE(all.find("part4.yaml"), std::string::npos) << all;
  EXPECT_NE(all.find("past 16777216 bytes (16 MiB)"), std::string::npos) << all;
}

TEST_F(ScenarioFiles, MatrixSizesAreLimited) {
  const auto identity = error_of(std::string("include: a4d.yaml\nplant: {A0: {identity: 10000}}\n") + kDobcTail);
  EXPECT_NE(identity.find("s.yaml:2:"), std::string::npos) << identity;
  EXPECT_NE(identity.find("plant.A0.identity"), std::string::npos) << identity;
  EXPECT_NE(identity.find("[0, " + std::to_string(kMaxDimension) + "]"), std::string::npos) << identity;
  std::string row = "[";
  for (Eigen::Index i = 0; i <= kMaxDimension; ++i) row += (i ? ",0" : "0");
  const auto wide = error_of("include: a4d.yaml\nplant: {x0: " + row + "]}\n" + kDobcTail);
  EXPECT_NE(wide.find("plant.x0"), std::string::npos) << wide;
  EXPECT_NE(wide.find("has 1001 entries; a vector may have at most 1000"), std::string::npos) << wide;
}

TEST_F(ScenarioFiles, AnAliasBombStopsAtTheValueLimit) {
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";  // 9^10 values once every alias is a copy
  for (int i = 1; i <= 9; ++i) {
    const std::string prev = "*a" + std::to_string(i - 1);
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + prev;
    for (int j = 1; j < 9; ++j) bomb += ", " + prev;
    bomb += "]\n";
  }
  const auto msg = error_of(bomb);
  EXPECT_NE(msg.find("s.yaml:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("more than " + std::to_string(kMaxNodes) + " values"), std::string::npos) << msg;
  EXPECT_NE(msg.find("YAML alias"), std::string::npos) << msg;
}

TEST_F(ScenarioFiles, DeepNestingNamesTheFileLineAndTheLimit) {
  for (int depth : {100, 5000}) {  // ours, and past yaml-cpp's own guard ("bad file")
    const auto msg = error_of("name: t\nx: " + std::string(static_cast<std::size_t>(depth), '[') +
                              std::string(static_cast<std::size_t>(depth), ']') + "\n");
    EXPECT_NE(msg.find("s.yaml:2:"), std::string::npos) << depth << ": " << msg;
    EXPECT_NE(msg.find("nesting deeper than 64 levels"), std::string::npos) << depth << ": " << msg;
  }
}

TEST_F(ScenarioFiles, StepCountAndRecordingSizeAreLimited) {
  // 10^16 steps: refused at load instead of running until killed.
  const auto steps = error_of(std::string("include: a4d.yaml\ntime: {step: 1e-9, duration: 1e7}\n") + kDobcTail);
  EXPECT_NE(steps.find("s.yaml:2:"), std::string::npos) << steps;
  EXPECT_NE(steps.find("time.duration"), std::string::npos) << steps;
  EXPECT_NE(steps.find("is 1e+16 steps; a run may have at most 100000000"), std::string::npos) << steps;
  // 5·10^7 steps are allowed, but their A4D recording (about 470 bytes a row) is not.
  const auto size = error_of(std::string("include: a4d.yaml\ntime: {step: 1e-6, duration: 50}\nmetrics: {window_start: 1, estimate_window: 1}\n") +
                             kDobcTail);
  EXPECT_NE(size.find("time.duration"), std::string::npos) << size;
  EXPECT_NE(size.find("the recording of 50000000 steps would take about"), std::string::npos) << size;
  EXPECT_NE(size.find("at most 4 GiB"), std::string::npos) << size;
  const auto s = load_scenario(kA4d + "dobc.yaml");
  EXPECT_LE(estimated_recording_bytes(s), kMaxRecordingBytes);
  EXPECT_GT(estimated_recording_bytes(s), s.time.steps * 100);  // at least 100 bytes a row: the estimate is not void
}

TEST(Readers, NumbersAndPiForms) {
  double v = 0;
  ASSERT_TRUE(parse_number("10*pi", v));
  EXPECT_DOUBLE_EQ(v, 10 * std::numbers::pi);
  ASSERT_TRUE(parse_number("pi/2", v));
  EXPECT_DOUBLE_EQ(v, std::numbers::pi / 2);
  ASSERT_TRUE(parse_number("-2.5*pi", v));
  EXPECT_DOUBLE_EQ(v, -2.5 * std::numbers::pi);
  ASSERT_TRUE(parse_number("1e-3", v));
  EXPECT_DOUBLE_EQ(v, 1e-3);
  EXPECT_FALSE(parse_number("ten", v));
  EXPECT_FALSE(parse_number("pi pi", v));
  for (double x : {0.1, 1.0 / 3.0, 1e-300, -123456.789, 5e-324}) {
    double back = 0;
    ASSERT_TRUE(parse_number(format_double(x), back));
    EXPECT_EQ(back, x);
  }
}

}  // namespace
}  // namespace dobcsim::config

namespace dobcsim::config {
namespace {

TEST_F(ScenarioFiles, DesignEntriesAreSolvedAtLoadWithCertificates) {
  const auto s = load_scenario(kA4d + "dobc_designed.yaml");
  const auto& c = s.controller("dobc");
  ASSERT_TRUE(c.designed.has_value());
  EXPECT_TRUE(c.designed->certificate.holds);
  EXPECT_EQ(c.designed->certificate.lmi, "(16)");
  EXPECT_GT(c.designed->certificate.decay_rate, 2.0);
  ASSERT_TRUE(s.observer("dob").designed.has_value());
  EXPECT_GT(s.observer("dob").designed->certificate.decay_rate, 2.0);
  // The resolved file holds the numbers and reloads to the same gains without designing again.
  std::ostringstream resolved;
  write_scenario(s, resolved);
  const auto again = parse_scenario(ConfigNode::parse(resolved.str(), "resolved"), "resolved");
  EXPECT_FALSE(again.controller("dobc").designed.has_value());
  EXPECT_EQ(again.controller("dobc").K(), c.K());
  EXPECT_EQ(again.observer("dob").L(), s.observer("dob").L());
}

TEST_F(ScenarioFiles, OutputFeedbackLoadsAndAnUnobservableOneIsRefused) {
  const auto s = load_scenario(kA4d + "output_feedback.yaml");
  EXPECT_EQ(s.observer("fo").kind, ObserverKind::FullOrder);
  EXPECT_EQ(s.observer("fo").L().rows(), 6);
  EXPECT_EQ(s.observer("fo").L().cols(), 3);
  EXPECT_THROW(s.observer("dob"), std::out_of_range);  // removed with `dob: null`
  fs::copy_file(kA4d + "output_feedback.yaml", dir_ / "output_feedback.yaml", fs::copy_options::overwrite_existing);
  const auto msg = error_of("include: output_feedback.yaml\nplant: {C0: [[0, 0, 0, 0]]}\n");
  EXPECT_NE(msg.find("Assumption 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("observers.fo"), std::string::npos) << msg;
}

TEST_F(ScenarioFiles, GivingBothAGainAndADesignIsAnError) {
  const auto msg = error_of(R"(include: a4d.yaml
name: t
observers:
  dob: {design: {alpha: 1}}
controllers:
  dobc: {law: dobc, K: [[2.3165, 9.9455, 4.0004, 13.8525]], observer: dob}
)");
  EXPECT_NE(msg.find("observers.dob"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not both"), std::string::npos) << msg;
  const auto infeasible = error_of(R"(include: a4d.yaml
name: t
controllers:
  dobc: {law: dobc, design: {alpha: 3}, observer: dob}
)");
  EXPECT_NE(infeasible.find("controllers.dobc.design"), std::string::npos) << infeasible;
  EXPECT_NE(infeasible.find("LMI (16) is infeasible"), std::string::npos) << infeasible;
}

TEST_F(ScenarioFiles, AGainsFileWrittenByDesignIsIncludable) {
  const auto s = load_scenario(kA4d + "dobc_designed.yaml");
  std::ostringstream gains;
  write_gains(s, gains);
  write("gains.yaml", gains.str());
  const auto path = write("use.yaml", "include: [a4d.yaml, gains.yaml]\nname: use\ncontrollers: {dobc: {law: dobc, observer: dob}}\n");
  const auto used = load_scenario(path);
  EXPECT_EQ(used.controller("dobc").K(), s.controller("dobc").K());
  EXPECT_EQ(used.observer("dob").L(), s.observer("dob").L());
}

// Observers that join and leave (launch: timeline, stop:): each controller must run within its observer's lifetime,
// and the lifetimes are what the recorder expects rows for.
TEST_F(ScenarioFiles, AnObserversLifetimeComesFromTheTimelineAndBoundsItsControllers) {
  const std::string base = "include: a4d.yaml\nname: t\nobservers:\n  late: {kind: disturbance, launch: timeline, L: "
                           "[[0, 0.1255, 0.0008, 0], [0, 0.6470, -0.0019, 0]]}\ncontrollers:\n"
                           "  a: {law: dobc, K: [[2.3165, 9.9455, 4.0004, 13.8525]], observer: dob}\n";
  const auto s = load_scenario(write("ok.yaml", base + "  b: {law: dobc, K: [[2.3165, 9.9455, 4.0004, 13.8525]], observer: late, "
                                                       "launch: timeline}\ntimeline:\n  - {at: 5, start: late}\n"
                                                       "  - {at: 10, start: b}\n  - {at: 15, stop: a}\n  - {at: 15, stop: dob}\n"));
  EXPECT_EQ(s.active_steps("late"), std::make_pair(std::uint64_t{5000}, std::uint64_t{20001}));
  EXPECT_EQ(s.active_steps("dob"), std::make_pair(std::uint64_t{0}, std::uint64_t{15000}));
  EXPECT_EQ(s.active_steps("b"), std::make_pair(std::uint64_t{10000}, std::uint64_t{20001}));
  std::ostringstream resolved;
  write_scenario(s, resolved);
  EXPECT_EQ(load_scenario(write("r.yaml", resolved.str())).active_steps("late").first, 5000u) << resolved.str();

  auto msg = error_of(base + "  b: {law: dobc, K: [[2.3165, 9.9455, 4.0004, 13.8525]], observer: late, launch: timeline}\n"
                             "timeline:\n  - {at: 5, start: b}\n  - {at: 6, start: late}\n");
  EXPECT_NE(msg.find("controller 'b' runs from step 5000 to the end but its observer 'late' only from step 6000 to the end"),
            std::string::npos) << msg;
  msg = error_of(base + "timeline:\n  - {at: 5, start: late}\n  - {at: 8, stop: dob}\n");
  EXPECT_NE(msg.find("controller 'a' runs from step 0 to the end but its observer 'dob' only from step 0 to step 8000"),
            std::string::npos) << msg;
  msg = error_of(base + "timeline:\n  - {at: 5, start: late}\n  - {at: 8, kill: late}\n");
  EXPECT_NE(msg.find("an observer leaves with stop:"), std::string::npos) << msg;
  msg = error_of(base);
  EXPECT_NE(msg.find("observer 'late' has launch: timeline and no start event"), std::string::npos) << msg;
  msg = error_of(base + "timeline:\n  - {at: 5, start: dob}\n");
  EXPECT_NE(msg.find("observer 'dob' does not have launch: timeline"), std::string::npos) << msg;
}

TEST_F(ScenarioFiles, AUserObserverTakesOnlyItsParamsAndRoundTrips) {
  const auto s = load_scenario(write("ok.yaml", "include: a4d.yaml\nname: t\nobservers:\n  eso: {component: linear-eso, params: "
                                                "{omega0: 50}}\ncontrollers:\n  a: {law: dobc, K: [[2.3165, 9.9455, 4.0004, "
                                                "13.8525]], observer: eso}\n"));
  EXPECT_EQ(s.observer("eso").kind, ObserverKind::Component);
  EXPECT_EQ(s.observer("eso").kind_name(), "linear-eso");
  std::ostringstream resolved;
  write_scenario(s, resolved);
  const auto again = load_scenario(write("r.yaml", resolved.str()));
  EXPECT_EQ(again.observer("eso").component, "linear-eso");
  ASSERT_TRUE(again.observer("eso").params.has_value());
  std::ostringstream twice;
  write_scenario(again, twice);
  EXPECT_EQ(twice.str(), resolved.str());
  const auto msg = error_of("include: a4d.yaml\nname: t\nobservers:\n  eso: {component: linear-eso, L: [[1]]}\n"
                            "controllers:\n  a: {law: robust, epsilon: 0.1, D: [[0], [0], [50], [0]], E: [[0, 1, 0, 0]]}\n");
  EXPECT_NE(msg.find("'L' belongs to the built-in observers"), std::string::npos) << msg;
}

// cpu: N in every component's section: read, written into the resolved scenario, read back the same; a CPU that is
// not an integer in 0..1023 is refused where it is written (whether this machine has it is the runner's check).
TEST_F(ScenarioFiles, EveryComponentTakesACpuThatRoundTripsAndIsRangeChecked) {
  const std::string text = "include: a4d.yaml\nname: t\nplant: {cpu: 1}\ndisturbance: {cpu: 0}\nobservers:\n  dob: {cpu: 1}\n"
                           "  eso: {component: linear-eso, cpu: 0}\ncontrollers:\n  a: {law: dobc, K: [[2.3165, 9.9455, 4.0004, "
                           "13.8525]], observer: dob, cpu: 0}\n  b: {law: state_feedback, K: [[2.3165, 9.9455, 4.0004, 13.8525]]}\n";
  const auto s = load_scenario(write("ok.yaml", text));
  EXPECT_EQ(s.plant.cpu, 1);
  EXPECT_EQ(s.disturbance.cpu, 0);
  EXPECT_EQ(s.observer("dob").cpu, 1);
  EXPECT_EQ(s.observer("eso").cpu, 0);
  EXPECT_EQ(s.controller("a").cpu, 0);
  EXPECT_EQ(s.controller("b").cpu, -1) << "absent: not pinned";
  std::ostringstream resolved;
  write_scenario(s, resolved);
  const auto again = load_scenario(write("r.yaml", resolved.str()));
  EXPECT_EQ(again.plant.cpu, 1);
  EXPECT_EQ(again.disturbance.cpu, 0);
  EXPECT_EQ(again.observer("dob").cpu, 1);
  EXPECT_EQ(again.observer("eso").cpu, 0);
  EXPECT_EQ(again.controller("a").cpu, 0);
  EXPECT_EQ(again.controller("b").cpu, -1);
  std::ostringstream twice;
  write_scenario(again, twice);
  EXPECT_EQ(twice.str(), resolved.str());
  for (const char* bad : {"-1", "1024", "0.5", "one"}) {
    const auto msg = error_of(std::string("include: a4d.yaml\nplant:\n  cpu: ") + bad + "\n" + kDobcTail);
    EXPECT_NE(msg.find("s.yaml:3:"), std::string::npos) << bad << ": " << msg;
    EXPECT_NE(msg.find("expected an integer"), std::string::npos) << bad << ": " << msg;
    if (bad[0] == '-' || bad[0] == '1') {
      EXPECT_NE(msg.find("[0, 1023]"), std::string::npos) << bad << ": " << msg;
    }
  }
}

// The key reference in docs/scenarios.md is the one the declarations give (section.h): parse, emit and docs come
// from one place and cannot drift. Regenerate the block with `build/bin/dobcsim-run --scenario-keys`.
TEST(ScenarioKeys, TheDocsHoldTheReferenceTheDeclarationsGive) {
  std::ifstream in(std::string(DOBCSIM_SOURCE_DIR) + "/docs/scenarios.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const std::string begin = "<!-- scenario keys: generated by dobcsim-run --scenario-keys -->\n", end = "<!-- end of scenario keys -->";
  const auto b = doc.find(begin), e = doc.find(end);
  ASSERT_NE(b, std::string::npos) << "docs/scenarios.md has no generated key reference";
  ASSERT_NE(e, std::string::npos);
  EXPECT_EQ(doc.substr(b + begin.size(), e - b - begin.size()), scenario_key_reference())
      << "docs/scenarios.md is out of date: replace the block with the output of dobcsim-run --scenario-keys";
}

// The reference's sections and their keys (the tables of scenario_key_reference()).
std::map<std::string, std::set<std::string>> reference_keys() {
  std::map<std::string, std::set<std::string>> out;
  std::istringstream in(scenario_key_reference());
  std::string line, section;
  while (std::getline(in, line)) {
    if (line.rfind('`', 0) == 0) section = line.substr(1, line.find('`', 1) - 1);
    if (line.rfind("| `", 0) == 0) out[section].insert(line.substr(3, line.find('`', 3) - 3));
  }
  return out;
}

// Every key of `map` (a section of a resolved scenario) must be in the reference's table `section`; the
// sections within it are visited in turn.
void expect_declared(const ConfigNode& map, const std::string& section, const std::map<std::string, std::set<std::string>>& ref,
                     std::set<std::string>& visited) {
  ASSERT_TRUE(ref.count(section)) << "no table `" << section << "` in the reference";
  ASSERT_TRUE(map.is_map()) << section;
  visited.insert(section);
  const auto each = [&](const ConfigNode& node, const std::string& child) {
    if (node.is_sequence()) {
      for (const auto& item : node.items()) expect_declared(item, child, ref, visited);
    } else {
      for (const auto& [name, entry] : node.entries()) expect_declared(entry, child, ref, visited);
    }
  };
  for (const auto& [key, value] : map.entries()) {
    EXPECT_TRUE(ref.at(section).count(key)) << "the resolved scenario writes " << section << "." << key
                                            << ", which the reference does not list";
    const std::string path = section + "." + key;
    if (section == "(top level)" && (key == "time" || key == "plant" || key == "disturbance" || key == "metrics" ||
                                     key == "run" || key == "network")) {
      expect_declared(value, key, ref, visited);
    } else if (path == "(top level).observers") {
      each(value, "observers.NAME");
    } else if (path == "(top level).controllers") {
      each(value, "controllers.NAME");
    } else if (path == "(top level).timeline") {
      each(value, "timeline[]");
    } else if (path == "plant.integrator") {
      expect_declared(value, "plant.integrator", ref, visited);
    } else if (path == "plant.fmu") {
      expect_declared(value, "plant.fmu", ref, visited);
    } else if (path == "controllers.NAME.fmu") {
      expect_declared(value, "controllers.NAME.fmu", ref, visited);
    } else if (path == "plant.f01" || path == "plant.f02") {
      each(value, "plant.f01[], plant.f02[]");
    } else if (path == "timeline[].disturbance") {
      expect_declared(value, "timeline[].disturbance", ref, visited);
    } else if (path == "network.links") {
      each(value, "network.links.LINK");
    } else if (path == "run.quality") {
      expect_declared(value, "run.quality", ref, visited);
    } else if (path == "(top level).signals") {
      expect_declared(value, "signals", ref, visited);
    } else if (section == "signals") {
      each(value, "signals.x[], signals.u[], signals.y[], signals.d[], signals.w[]");
    }
  }
}

// What the resolved scenario writes is what the reference declares, section by section, for every scenario and
// example shipped (and one with a timeline disturbance and a modelled link): the writer cannot drift from the
// declarations, and every declared section but `design` (whose result, the gain, is written instead) is written.
TEST_F(ScenarioFiles, TheResolvedScenarioWritesOnlyDeclaredKeys) {
  const auto ref = reference_keys();
  ASSERT_GE(ref.size(), 15u);
  std::vector<std::string> files;
  for (const char* dir : {"scenarios", "examples"}) {
    for (const auto& e : fs::recursive_directory_iterator(fs::path(DOBCSIM_SOURCE_DIR) / dir)) {
      if (e.path().extension() == ".yaml") files.push_back(e.path().string());
    }
  }
  files.push_back(write("extra.yaml", std::string("include: a4d.yaml\n") + kDobcTail + R"(
timeline:
  - {at: 10, disturbance: {W: [[0, 1], [-1, 0]], V: [[2, 0]], w0: [1, 0]}}
network:
  seed: 3
  links:
    plant->observer: {delay: {uniform: [0, 0.002]}, loss: 0.1, on_missing: predict}
)"));
  // An FMU plant whose file need not be built (the load checks only that it exists; scenarios/fmu need build/fmus).
  std::ofstream(dir_ / "plant.fmu") << "opened by the plant, not at load";
  files.push_back(write("fmu.yaml", std::string("include: a4d.yaml\n") + kDobcTail +
                                        "plant:\n  fmu: {path: plant.fmu, interface: co-simulation, parameters: {k: 1}, "
                                        "inputs: {u: u+d}, state: x, output: y, substeps: 2, logging: true}\n"));
  // An FMU as the law (law: fmu; dobcsim-fmu-export writes one): likewise opened by the controller, not at load.
  std::ofstream(dir_ / "law.fmu") << "opened by the controller, not at load";
  files.push_back(write("fmu_law.yaml", std::string("include: a4d.yaml\nname: t\ncontrollers:\n  dobc: {law: fmu, fmu: {path: law.fmu, ") +
                                            "parameters: {use_u_applied: 1}, state: x, output: [u], logging: true}}\n"));
  std::set<std::string> visited;
  int loaded = 0;
  // The examples include scenarios/a4d/*.yaml by the include path, as dobcsim-run of this tree finds them.
  const auto include_path = IncludePath::from({}, "", IncludeDir{fs::path(DOBCSIM_SOURCE_DIR) / "scenarios", "the source tree's scenarios"});
  for (const auto& f : files) {
    Scenario s;
    try {
      s = load_scenario(f, include_path);
    } catch (const ConfigError&) {
      continue;  // a fragment for includes (time: missing …); the scenarios that load are tested elsewhere
    }
    ++loaded;
    std::ostringstream out;
    write_scenario(s, out);
    SCOPED_TRACE(f);
    expect_declared(ConfigNode::parse(out.str(), f), "(top level)", ref, visited);
  }
  EXPECT_GE(loaded, 25);
  for (const auto& [section, keys] : ref) {
    if (section != "design") {
      EXPECT_TRUE(visited.count(section)) << "no resolved scenario wrote section `" << section << "`";
    }
  }
}

// Each declared key is parsed with its range, and an unknown key is refused with the declared ones.
// A nonlinear channel with no columns and no terms is no nonlinearity; terms without a column to enter through are
// refused, naming the matrix they need.
TEST_F(ScenarioFiles, AnEmptyTermListNeedsNoColumnsButTermsDo) {
  const std::string base = std::string("include: a4d.yaml\n") + kDobcTail;
  const auto s = load_scenario(write("none.yaml", base + "plant: {F01: {zeros: [4, 0]}, f01: [], U1: null}\n"));
  EXPECT_EQ(s.plant.model.F01.cols(), 0);
  EXPECT_TRUE(s.plant.model.f01.empty());
  const auto msg = error_of(base + "plant: {F01: null, U1: null}\n");
  EXPECT_NE(msg.find("needs F01, the matrix it enters through"), std::string::npos) << msg;
}

TEST_F(ScenarioFiles, DeclaredSectionsParseTheirRangesAndRefuseUnknownKeys) {
  const std::string base = "include: a4d.yaml\nname: t\ncontrollers:\n  a: {law: dobc, K: [[2.3165, 9.9455, 4.0004, 13.8525]]}\n";
  const auto s = load_scenario(write("ok.yaml", base + "run: {mode: realtime, security: on, bumpless_time: 0.5}\n"
                                                       "metrics: {estimate_window: 2}\n"));
  EXPECT_EQ(s.run.mode, RunMode::Realtime);
  EXPECT_TRUE(s.run.security);
  EXPECT_EQ(s.run.bumpless_time, 0.5);
  EXPECT_EQ(s.metrics.estimate_window, 2.0);
  EXPECT_EQ(s.run.stall_timeout, RunSettings{}.stall_timeout);
  auto msg = error_of(base + "run: {bumpless_time: 25}\n");  // beyond T = 20 s
  EXPECT_NE(msg.find("run.bumpless_time"), std::string::npos) << msg;
  msg = error_of(base + "run: {securty: on}\n");
  EXPECT_NE(msg.find("securty"), std::string::npos) << msg;
  EXPECT_NE(msg.find("divergence_limit"), std::string::npos) << "the declared keys are listed: " << msg;
  msg = error_of(base + "run: {mode: fast}\n");
  EXPECT_NE(msg.find("is not one of: lockstep, realtime"), std::string::npos) << msg;
  msg = error_of(base + "metrics: {estimate_window: 0}\n");
  EXPECT_NE(msg.find("metrics.estimate_window"), std::string::npos) << msg;
  msg = error_of(base + "run: {priority: 100}\n");
  EXPECT_NE(msg.find("run.priority"), std::string::npos) << msg;
}

// signals: the A4D scenarios name the paper's signals; the resolved scenario keeps them and reads back the same.
TEST_F(ScenarioFiles, SignalsNameTheVectorsAndRoundTrip) {
  const auto s = load_scenario(kA4d + "dobc.yaml");
  ASSERT_EQ(s.signals.x.size(), 4u);
  EXPECT_EQ(s.signals.x[0].name, "u");
  EXPECT_EQ(s.signals.x[0].unit, "ft/s");
  EXPECT_EQ(s.signals.x[1].name, "α");
  EXPECT_EQ(s.signals.x[1].unit, "rad");
  EXPECT_EQ(s.signals.x[2].unit, "rad/s");
  ASSERT_EQ(s.signals.u.size(), 1u);
  EXPECT_EQ(s.signals.u[0].unit, "deg");
  ASSERT_EQ(s.signals.y.size(), 4u);
  ASSERT_EQ(s.signals.d.size(), 1u);
  EXPECT_TRUE(s.signals.w.empty()) << "not declared: w1, w2 without a unit";
  std::ostringstream once;
  write_scenario(s, once);
  EXPECT_NE(once.str().find("signals:"), std::string::npos);
  const auto again = parse_scenario(ConfigNode::parse(once.str(), "resolved"), "resolved");
  ASSERT_EQ(again.signals.x.size(), 4u);
  EXPECT_EQ(again.signals.x[3].name, "θ");
  EXPECT_EQ(again.signals.u[0].name, "δe");
  std::ostringstream twice;
  write_scenario(again, twice);
  EXPECT_EQ(once.str(), twice.str());
  // The output-feedback scenario measures three states: its y has three names.
  const auto of = load_scenario(kA4d + "output_feedback.yaml");
  ASSERT_EQ(of.signals.y.size(), 3u);
  EXPECT_EQ(of.signals.y[1].name, "q");
  // Without the section: nothing declared (the plots fall back to x1, u1, … without units).
  const auto bare = load_scenario(write("bare.yaml", std::string("include: a4d.yaml\nsignals: null\n") + kDobcTail));
  EXPECT_TRUE(bare.signals.empty());
  std::ostringstream resolved;
  write_scenario(bare, resolved);
  EXPECT_EQ(resolved.str().find("signals:"), std::string::npos);
  // Only some lists: the others stay undeclared; a unit may be left out.
  const auto some = load_scenario(write("some.yaml", std::string("include: a4d.yaml\n") + kDobcTail +
                                                         "signals: {x: null, y: null, d: null, u: [{name: elevator}]}\n"));
  ASSERT_EQ(some.signals.u.size(), 1u);
  EXPECT_EQ(some.signals.u[0].unit, "");
  EXPECT_TRUE(some.signals.x.empty());
}

// Sizes are checked against n, m, p and q, and every bad entry is an error at its file:line:column naming the key,
// the value and what was expected.
TEST_F(ScenarioFiles, SignalsSizesAndEntriesAreChecked) {
  const std::string base = std::string("include: a4d.yaml\n") + kDobcTail;
  auto msg = error_of(base + "signals:\n  x: [{name: u, unit: ft/s}, {name: a}]\n");
  EXPECT_NE(msg.find("s.yaml:7:6"), std::string::npos) << "file:line:column of the list: " << msg;
  EXPECT_NE(msg.find("signals.x"), std::string::npos) << msg;
  EXPECT_NE(msg.find("has 2 entries; expected n = 4"), std::string::npos) << msg;
  msg = error_of(base + "signals: {u: [{name: a}, {name: b}]}\n");
  EXPECT_NE(msg.find("expected m = 1"), std::string::npos) << msg;
  msg = error_of(base + "signals: {y: [{name: a}]}\n");
  EXPECT_NE(msg.find("expected p = 4"), std::string::npos) << msg;
  msg = error_of(base + "signals: {d: [{name: a}, {name: b}]}\n");
  EXPECT_NE(msg.find("expected m = 1"), std::string::npos) << msg;
  msg = error_of(base + "signals: {w: [{name: a}]}\n");
  EXPECT_NE(msg.find("expected q = 2"), std::string::npos) << msg;
  msg = error_of(base + "signals: {x: u}\n");
  EXPECT_NE(msg.find("expected a list of {name, unit}"), std::string::npos) << msg;
  msg = error_of(base + "signals: {w: [{unit: rad}, {name: b}]}\n");
  EXPECT_NE(msg.find("name"), std::string::npos) << "a name is required: " << msg;
  EXPECT_NE(msg.find("s.yaml:6:"), std::string::npos) << msg;
  msg = error_of(base + "signals: {w: [{name: a, units: rad}, {name: b}]}\n");
  EXPECT_NE(msg.find("units"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unit"), std::string::npos) << "the declared keys are listed: " << msg;
  msg = error_of(base + "signals: {w: [{name: a}, {name: a}]}\n");
  EXPECT_NE(msg.find("name 'a' is given twice in signals.w"), std::string::npos) << msg;
  msg = error_of(base + "signals: {w: [{name: 'a|b'}, {name: b}]}\n");
  EXPECT_NE(msg.find("without '|'"), std::string::npos) << msg;
  msg = error_of(base + "signals: {w: [{name: ''}, {name: b}]}\n");
  EXPECT_NE(msg.find("must not be empty"), std::string::npos) << msg;
  msg = error_of(base + "signals: {w: [{name: a, unit: " + std::string(41, 'm') + "}, {name: b}]}\n");
  EXPECT_NE(msg.find("at most 40"), std::string::npos) << msg;
  msg = error_of(base + "signals: {v: []}\n");
  EXPECT_NE(msg.find("'v'"), std::string::npos) << msg;
}

// run.quality: defaults a control engineer accepts (misses ≤ 1 %, no input held two steps running, p99 ≤ h/2),
// settable, range-checked, and written into the resolved scenario with the number h/2 stands for.
TEST_F(ScenarioFiles, RunQualityHasDefaultsRangesAndIsResolved) {
  const auto s = load_scenario(kA4d + "dobc.yaml");
  EXPECT_EQ(s.run.quality.max_miss_fraction, 0.01);
  EXPECT_EQ(s.run.quality.max_held_steps, 1);
  ASSERT_TRUE(s.run.quality.max_latency_p99.has_value());
  EXPECT_EQ(*s.run.quality.max_latency_p99, 0.0005) << "h/2";
  EXPECT_FALSE(s.run.quality.accept);
  std::ostringstream resolved;
  write_scenario(s, resolved);
  EXPECT_NE(resolved.str().find("max_latency_p99: 5e-04"), std::string::npos) << resolved.str();
  const std::string base = std::string("include: a4d.yaml\n") + kDobcTail;
  const auto set = load_scenario(write("q.yaml", base + "run: {quality: {max_miss_fraction: 0, max_held_steps: 0, "
                                                        "max_latency_p99: 1.0e-6, accept: true}}\n"));
  EXPECT_EQ(set.run.quality.max_miss_fraction, 0.0);
  EXPECT_EQ(set.run.quality.max_held_steps, 0);
  EXPECT_EQ(*set.run.quality.max_latency_p99, 1e-6);
  EXPECT_TRUE(set.run.quality.accept);
  auto msg = error_of(base + "run: {quality: {max_miss_fraction: 2}}\n");
  EXPECT_NE(msg.find("run.quality.max_miss_fraction"), std::string::npos) << msg;
  EXPECT_NE(msg.find("s.yaml:"), std::string::npos) << msg;
  msg = error_of(base + "run: {quality: {max_held_steps: -1}}\n");
  EXPECT_NE(msg.find("run.quality.max_held_steps"), std::string::npos) << msg;
  msg = error_of(base + "run: {quality: {max_latency_p99: -1}}\n");
  EXPECT_NE(msg.find("run.quality.max_latency_p99"), std::string::npos) << msg;
  msg = error_of(base + "run: {quality: {accept: maybe}}\n");
  EXPECT_NE(msg.find("is not one of: off, on, false, true"), std::string::npos) << msg;
  msg = error_of(base + "run: {quality: {max_misses: 3}}\n");
  EXPECT_NE(msg.find("max_miss_fraction"), std::string::npos) << "the declared keys are listed: " << msg;
}

}  // namespace
}  // namespace dobcsim::config
