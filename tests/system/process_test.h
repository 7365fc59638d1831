#pragma once
// The fixture of every test that starts processes: a fresh folder of its own; at the end no process whose command
// line mentions that folder may be left (no orphans), optionally no Fast DDS shared-memory file may be left
// behind, and the folder is removed if the test passed.
#include "../runtime/test_support.h"
#include "subprocess.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace dobcsim::testing {

class ProcessTest : public ::testing::Test {
 protected:
  explicit ProcessTest(std::string tag, bool check_shm = true) : tag_(std::move(tag)), check_shm_(check_shm) {}
  void SetUp() override {
    dir_ = fresh_dir(tag_);
    shm_before_ = fastdds_shm_files();
  }
  void TearDown() override {
    if (dir_.empty()) return;
    EXPECT_TRUE(processes_mentioning(dir_.string()).empty()) << "orphan processes";
    if (check_shm_) {
      EXPECT_EQ(fastdds_shm_files(), shm_before_) << "shared-memory files left behind";
    }
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }
  /// A scenario that includes scenarios/a4d/<base>, runs `duration` seconds (metrics over its second half,
  /// d − d̂ over its last quarter) and adds `extra` (YAML); its path.
  std::string scenario(const std::string& base, double duration, const std::string& extra = "") const {
    std::ostringstream text;
    text << "include: " << a4d(base) << "\ntime: {duration: " << duration << "}\nmetrics: {window_start: " << duration / 2
         << ", estimate_window: " << duration / 4 << "}\n" << extra;
    return write("s-" + base, text.str());
  }
  /// Writes `text` to <dir>/<name> and returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    const auto path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  std::filesystem::path dir_;

 private:
  std::string tag_;
  bool check_shm_;
  std::vector<std::string> shm_before_;
};

}  // namespace dobcsim::testing
