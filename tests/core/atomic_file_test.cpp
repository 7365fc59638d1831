// Checked, atomic output files (dobcsim/record/atomic_file.h): errors are reported with the file and strerror,
// and a file that could not be written whole never carries its final name.
#include "dobcsim/record/atomic_file.h"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>

namespace dobcsim::record {
namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class OutputFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dobcsim-atomic-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    unlimit();
    fs::remove_all(dir_);
  }
  // Files of this process may not grow past `bytes` (writes beyond fail with EFBIG, SIGXFSZ ignored): a full
  // disk without a full disk.
  void limit_file_size(rlim_t bytes) {
    std::signal(SIGXFSZ, SIG_IGN);
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved_), 0);
    rlimit l = saved_;
    l.rlim_cur = bytes;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &l), 0);
    limited_ = true;
  }
  void unlimit() {
    if (limited_) ::setrlimit(RLIMIT_FSIZE, &saved_);
    limited_ = false;
  }
  fs::path dir_;
  rlimit saved_{};
  bool limited_ = false;
};

TEST_F(OutputFiles, AWriteToDevFullReportsNoSpaceWithTheFileName) {
  CheckedFile f("/dev/full");
  try {
    f.append("step,t\n0,0\n");
    FAIL() << "a write to /dev/full succeeded";
  } catch (const FileWriteError& e) {
    EXPECT_EQ(e.error(), ENOSPC);
    const std::string msg = e.what();
    EXPECT_NE(msg.find("/dev/full"), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::strerror(ENOSPC)), std::string::npos) << msg;
  }
}

TEST_F(OutputFiles, AtomicWriteReplacesTheFileWhole) {
  const auto p = dir_ / "metrics.json";
  std::ofstream(p) << "old\n";
  const std::string text(20000, 'x');
  write_file_atomic(p, text);
  EXPECT_EQ(slurp(p), text);
  EXPECT_FALSE(fs::exists(dir_ / "metrics.json.tmp"));
}

TEST_F(OutputFiles, AFailedAtomicWriteKeepsTheOldFileAndLeavesNoTemporary) {
  const auto p = dir_ / "run.json";
  std::ofstream(p) << "old\n";
  limit_file_size(4096);
  try {
    write_file_atomic(p, std::string(10000, 'x'));
    FAIL() << "10000 bytes written under a 4096-byte limit";
  } catch (const FileWriteError& e) {
    EXPECT_EQ(e.error(), EFBIG);
    EXPECT_NE(std::string(e.what()).find("run.json.tmp"), std::string::npos) << e.what();
  }
  unlimit();
  EXPECT_EQ(slurp(p), "old\n");
  EXPECT_FALSE(fs::exists(dir_ / "run.json.tmp"));
}

TEST_F(OutputFiles, AnAtomicWriteIntoAMissingFolderNamesTheFileAndTheError) {
  try {
    write_file_atomic(dir_ / "nowhere" / "x.yaml", "a: 1\n");
    FAIL();
  } catch (const FileWriteError& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere/x.yaml.tmp"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::strerror(ENOENT)), std::string::npos) << e.what();
  }
}

TEST_F(OutputFiles, APartialFileIsRenamedOnlyWhenCommitted) {
  const auto p = dir_ / "recording.csv";
  std::ofstream(p) << "an earlier run\n";
  PartialFile f(p);
  EXPECT_FALSE(fs::exists(p)) << "a stale recording must not pass for this run's";
  f.append("step,t\n");
  f.append("0,0\n");
  EXPECT_EQ(slurp(dir_ / "recording.csv.partial"), "step,t\n0,0\n");
  f.commit();
  EXPECT_TRUE(f.committed());
  EXPECT_EQ(slurp(p), "step,t\n0,0\n");
  EXPECT_FALSE(fs::exists(dir_ / "recording.csv.partial"));
}

TEST_F(OutputFiles, AFailedAppendIsCutOffAndTheFileIsNeverCommitted) {
  const auto p = dir_ / "recording.csv";
  PartialFile f(p);
  f.append("step,t\n0,0\n");
  limit_file_size(100);
  EXPECT_THROW(f.append(std::string(50, '1') + "\n" + std::string(50, '2') + "\n"), FileWriteError);
  unlimit();
  EXPECT_EQ(f.size(), 11u);
  EXPECT_EQ(slurp(dir_ / "recording.csv.partial"), "step,t\n0,0\n") << "a torn row was left in the file";
  EXPECT_THROW(f.append("1,0.001\n"), FileWriteError) << "rows after a lost one would leave a gap";
  EXPECT_THROW(f.commit(), FileWriteError);
  EXPECT_FALSE(fs::exists(p));
}

}  // namespace
}  // namespace dobcsim::record
