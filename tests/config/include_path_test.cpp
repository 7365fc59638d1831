// The include search path (config/include_path.h): a relative include is found beside the including file first,
// then in each --include-path folder, then in each $DOBCSIM_PATH entry, then in the default folder; an include found
// nowhere is an error at the include entry (file:line:column) listing every folder looked in, in order.
#include "dobcsim/config/include_path.h"
#include "dobcsim/config/scenario.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace dobcsim::config {
namespace {
namespace fs = std::filesystem;

const fs::path kScenarios = fs::path(DOBCSIM_SOURCE_DIR) / "scenarios";

class IncludeSearch : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dobcsim-include-test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // Writes `text` to dir_/rel (folders made) and returns its path.
  fs::path write(const fs::path& rel, const std::string& text) {
    const fs::path p = dir_ / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }
  // `origin: NAME` in dir_/FOLDER/sub/frag.yaml: which folder the include was taken from.
  void fragment(const std::string& folder) { write(fs::path(folder) / "sub/frag.yaml", "origin: " + folder + "\n"); }
  // The `origin` the top file (here/top.yaml, including sub/frag.yaml) gets with the four-level search path.
  std::string origin() {
    const auto root = ConfigNode::load_file(top_.string(), path_);
    const auto* o = root.find("origin");
    return o != nullptr ? o->text() : "<none>";
  }
  fs::path dir_;
  fs::path top_;
  IncludePath path_;
};

TEST_F(IncludeSearch, ARelativeIncludeIsTakenFromTheFirstFolderThatHasIt) {
  top_ = write("here/top.yaml", "# the top file\ninclude: [sub/frag.yaml]\n");
  path_ = IncludePath::from({(dir_ / "opt1").string(), (dir_ / "opt2").string()},
                            (dir_ / "env1").string() + ":" + (dir_ / "env2").string(),
                            IncludeDir{dir_ / "default", "the installed scenarios"});
  for (const char* f : {"here", "opt1", "opt2", "env1", "env2", "default"}) fragment(f);
  // Each folder in turn is the first that has it: beside the file, the options in order, $DOBCSIM_PATH in order,
  // the default.
  for (const char* expected : {"here", "opt1", "opt2", "env1", "env2", "default"}) {
    EXPECT_EQ(origin(), expected);
    fs::remove_all(dir_ / expected / "sub");
  }
  // Found nowhere: the include entry's file:line:column and key, the name, every folder in order with its origin.
  try {
    ConfigNode::load_file(top_.string(), path_);
    FAIL() << "loaded although no folder has sub/frag.yaml";
  } catch (const ConfigError& e) {
    const std::string d = dir_.string();
    EXPECT_EQ(std::string(e.what()),
              d + "/here/top.yaml:2:11: include[1]: included file 'sub/frag.yaml' does not exist; looked in, in order: " +
                  d + "/here (the including file's folder), " + d + "/opt1 (--include-path), " + d +
                  "/opt2 (--include-path), " + d + "/env1 ($DOBCSIM_PATH), " + d + "/env2 ($DOBCSIM_PATH), " + d +
                  "/default (the installed scenarios); expected it in one of them (--include-path DIR or $DOBCSIM_PATH "
                  "add a folder)");
  }
}

TEST_F(IncludeSearch, WithoutASearchPathOnlyTheIncludingFilesFolderIsLookedIn) {
  top_ = write("here/top.yaml", "include: sub/frag.yaml\n");
  fragment("elsewhere");
  try {
    ConfigNode::load_file(top_.string());
    FAIL() << "loaded from a folder that is on no search path";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), top_.string() + ":1:10: include: included file 'sub/frag.yaml' does not exist; looked "
                                                      "in, in order: " + (dir_ / "here").string() +
                                         " (the including file's folder); expected it in one of them (--include-path DIR "
                                         "or $DOBCSIM_PATH add a folder)");
  }
}

TEST_F(IncludeSearch, WhatIsBesideTheIncludingFileWinsEvenIfItCannotBeRead) {
  // As before the search path existed: an entry there that is not a readable file is reported, not skipped.
  top_ = write("here/top.yaml", "include: sub/frag.yaml\n");
  fs::create_directories(dir_ / "here/sub/frag.yaml");
  fragment("opt");
  path_ = IncludePath::from({(dir_ / "opt").string()}, "", std::nullopt);
  try {
    ConfigNode::load_file(top_.string(), path_);
    FAIL() << "took the search path's file over the folder beside the including file";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(":1:10: include: included file '" + (dir_ / "here/sub/frag.yaml").string() +
                                         "' is a folder; expected a regular file"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(IncludeSearch, AnAbsoluteIncludeIsNotSearched) {
  top_ = write("here/top.yaml", "include: " + (dir_ / "nowhere/frag.yaml").string() + "\n");
  fragment("opt");
  path_ = IncludePath::from({(dir_ / "opt").string()}, "", std::nullopt);
  try {
    ConfigNode::load_file(top_.string(), path_);
    FAIL() << "loaded a missing absolute include";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(":1:10: include: included file '" + (dir_ / "nowhere/frag.yaml").string() +
                                         "' does not exist"),
              std::string::npos)
        << e.what();
    EXPECT_EQ(std::string(e.what()).find("looked in"), std::string::npos) << e.what();
  }
}

// A file found on the search path includes relative to itself first: scenarios/a4d/dobc.yaml's `include: a4d.yaml`
// is the a4d.yaml beside it, not one beside the top file.
TEST_F(IncludeSearch, AnIncludeFoundOnThePathIncludesRelativeToItself) {
  write("here/a4d.yaml", "name: not-the-a4d\n");
  top_ = write("here/mine.yaml", "include: [a4d/dobc.yaml]\ntime: {duration: 2}\n"
                                 "metrics: {window_start: 1, estimate_window: 1}\n");
  const auto s = load_scenario(top_.string(), IncludePath::from({}, kScenarios.string(), std::nullopt));
  EXPECT_EQ(s.name, "a4d-dobc");
  EXPECT_EQ(s.time.steps, 2000u);
  EXPECT_EQ(s.plant.model.states(), 4);
}

// Only includes are searched: an FMU (like a component's path) stays relative to the file that names it, also when
// that file was found on the search path.
TEST_F(IncludeSearch, AnFmuStaysRelativeToTheFileThatNamesIt) {
  write("lib/fmu_plant.yaml", "plant:\n  fmu: {path: plant.fmu, state: x}\n");
  write("lib/plant.fmu", "opened by the plant, not at load");
  top_ = write("here/mine.yaml", "include: [a4d/dobc.yaml, fmu_plant.yaml]\n");
  const auto path = IncludePath::from({(dir_ / "lib").string()}, kScenarios.string(), std::nullopt);
  const auto s = load_scenario(top_.string(), path);
  ASSERT_TRUE(s.plant.fmu.has_value());
  EXPECT_EQ(s.plant.fmu->path, (dir_ / "lib/plant.fmu").string());

  // Named by the top file, the FMU is looked for beside it only, not on the search path.
  write("here/bare.yaml", "include: [a4d/dobc.yaml]\nplant:\n  fmu: {path: plant.fmu, state: x}\n");
  try {
    load_scenario((dir_ / "here/bare.yaml").string(), path);
    FAIL() << "took the FMU from the search path";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bare.yaml:3:15: plant.fmu.path: no FMU file " + (dir_ / "here/plant.fmu").string()),
              std::string::npos)
        << e.what();
  }
}

TEST(IncludePathOf, OptionsThenEnvironmentEntriesThenTheFallbackAbsoluteAndEachOnce) {
  const fs::path cwd = fs::current_path();
  const auto p = IncludePath::from({"rel", "/opt/a/", ""}, ":/env/b::/opt/a:rel2:", IncludeDir{"/usr/share/s", "the installed scenarios"});
  ASSERT_EQ(p.dirs.size(), 5u);
  EXPECT_EQ(p.dirs[0].dir, cwd / "rel");
  EXPECT_EQ(p.dirs[0].origin, "--include-path");
  EXPECT_EQ(p.dirs[1].dir, "/opt/a");  // the trailing '/' dropped; listed again in $DOBCSIM_PATH, kept once
  EXPECT_EQ(p.dirs[2].dir, "/env/b");
  EXPECT_EQ(p.dirs[2].origin, "$DOBCSIM_PATH");
  EXPECT_EQ(p.dirs[3].dir, cwd / "rel2");
  EXPECT_EQ(p.dirs[4].dir, "/usr/share/s");
  EXPECT_EQ(p.dirs[4].origin, "the installed scenarios");
  EXPECT_EQ(p.as_arguments(), (std::vector<std::string>{"--include-path", (cwd / "rel").string(), "--include-path", "/opt/a",
                                                        "--include-path", "/env/b", "--include-path", (cwd / "rel2").string(),
                                                        "--include-path", "/usr/share/s"}));
}

// What the executables use: their options, then $DOBCSIM_PATH, then the default folder, which for an executable
// of the build tree (this test is one) is the source tree's scenarios/.
TEST(IncludePathOf, TheStandardOneReadsDobcsimPathAndEndsWithTheDefaultFolder) {
  const char* saved = std::getenv("DOBCSIM_PATH");
  const std::string restore = saved != nullptr ? saved : "";
  ::setenv("DOBCSIM_PATH", "/env/one:/env/two", 1);
  const auto p = IncludePath::standard({"/opt/x"});
  if (saved != nullptr) {
    ::setenv("DOBCSIM_PATH", restore.c_str(), 1);
  } else {
    ::unsetenv("DOBCSIM_PATH");
  }
  ASSERT_EQ(p.dirs.size(), 4u);
  EXPECT_EQ(p.dirs[0].dir, "/opt/x");
  EXPECT_EQ(p.dirs[1].dir, "/env/one");
  EXPECT_EQ(p.dirs[2].dir, "/env/two");
  EXPECT_EQ(p.dirs[3].dir, kScenarios.lexically_normal());
  EXPECT_EQ(p.dirs[3].origin, "the source tree's scenarios");
  const auto d = default_scenario_dir();
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->dir, p.dirs[3].dir);
}

}  // namespace
}  // namespace dobcsim::config
