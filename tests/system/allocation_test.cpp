// The distributed loop's step path allocates nothing on the heap in dobcsim's code (issue 13, real time): the
// plant, the observer and the controller of the A4D DOBC loop run as their own processes over Fast DDS under
// valgrind's DHAT (--wrap), once for N steps and once for 5N. DHAT records every allocation with its call stack.
// The step path, with run.dispatch: callback (the default), is what runs inside the DDS listener of a data topic
// (plant output, disturbance, estimate, control): the sample's conversion, the component's step, what it publishes.
// An allocation there is dobcsim's if a dobcsim frame comes before any Fast DDS frame on its stack (counting from
// malloc), Fast DDS's otherwise (what DataWriter::write and take allocate inside the library). The difference of the
// two runs over the 4N extra steps is what a step costs: dobcsim's share must be 0 (the test allows 0.02 per step,
// 40 allocations over 2000 steps, for what depends on timing, such as a disturbance batch the pool has not seen the
// shape of; one allocation on the path of every sample would be 1). Left out: the control topics (run commands,
// status) and the component's housekeeping (heartbeat, re-send, partial record flush), driven by time, not steps.
// Fast DDS 2.9's share (its reliable writer and reader history, 10 per step and process) is printed: it is
// outside this project's code (docs/benchmarks.md). The disturbance generator's lookahead is 200 samples, so that
// its batches are in steady state (the plant recycles them) in both runs.
#include "../runtime/test_support.h"
#include "subprocess.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <map>

namespace dobcsim {
namespace {
namespace fs = std::filesystem;

struct Split {
  double ours = 0;     // step-path allocations whose stack reaches dobcsim code before Fast DDS code
  double fastdds = 0;  // the other step-path allocations
  double rest = 0;     // everything else (start-up, control topics, housekeeping, Fast DDS's own threads)
};

// DHAT's output file: the allocations of every call stack, split as above.
Split split(const fs::path& dhat) {
  const auto j = nlohmann::json::parse(testing::read_file(dhat));
  const auto& frames = j.at("ftbl");
  std::vector<std::string> listeners;  // the frames of the data topics' listeners
  for (const auto t : {runtime::Topic::PlantOutput, runtime::Topic::Disturbance, runtime::Topic::Estimate, runtime::Topic::Control}) {
    listeners.push_back("TypedReaderListener<(dobcsim::runtime::Topic)" + std::to_string(static_cast<int>(t)) +
                        ">::on_data_available");
  }
  std::vector<int> owner(frames.size(), 0);  // 1: dobcsim, 2: Fast DDS, 0: neither (libstdc++, Eigen, libc)
  std::vector<bool> step_path(frames.size(), false);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto f = frames[i].get<std::string>();
    if (f.find("eprosima::") != std::string::npos || f.find("libfastrtps") != std::string::npos ||
        f.find("libfastcdr") != std::string::npos) {
      owner[i] = 2;
    } else if (f.find("dobcsim::") != std::string::npos) {
      owner[i] = 1;
    }
    for (const auto& l : listeners) step_path[i] = step_path[i] || f.find(l) != std::string::npos;
  }
  Split s;
  for (const auto& pp : j.at("pps")) {
    int who = 0;  // the owner of the frame nearest to malloc that has one
    bool on_step_path = false;
    for (const auto& f : pp.at("fs")) {
      const auto i = f.get<std::size_t>();
      if (who == 0) who = owner.at(i);
      on_step_path = on_step_path || step_path.at(i);
    }
    const double n = pp.at("tbk").get<double>();
    (!on_step_path ? s.rest : who == 1 ? s.ours : s.fastdds) += n;
  }
  return s;
}

// name → allocations of each component over a lockstep run of `steps` steps (h = 1 ms).
std::map<std::string, Split> count_run(const fs::path& dir, std::uint64_t steps, int domain) {
  const auto tag = std::to_string(steps);
  const auto scenario = dir / ("dobc-" + tag + ".yaml");
  const double duration = static_cast<double>(steps) / 1000.0;
  std::ofstream(scenario) << "include: " << testing::a4d("dobc.yaml") << "\ntime: {duration: " << duration
                          << "}\nmetrics: {window_start: " << duration / 2 << ", estimate_window: " << duration / 4
                          << "}\ndisturbance: {lookahead: 200}\n"
                          // Three processes start under valgrind: beside other tests on 2 cores (CI, 2026-12-21)
                          // they took more than the default 30 s to start and match. The count does not depend on it.
                          << "run: {start_timeout: 300, stall_timeout: 120}\n";
  const std::vector<std::string> names = {"plant", "dob", "dobc"};
  std::vector<std::string> args = {DOBCSIM_BIN_DIR "/dobcsim-run", scenario.string(), "--out", (dir / ("out-" + tag)).string(),
                                   "--domain", std::to_string(domain), "-q", "--no-plots"};
  for (const auto& n : names) {
    args.push_back("--wrap");
    args.push_back(n + "=/usr/bin/valgrind --tool=dhat --num-callers=80 --dhat-out-file=" + (dir / (n + "-" + tag + ".dhat")).string());
  }
  const auto r = testing::run(args, dir / ("run-" + tag + ".log"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::map<std::string, Split> counts;
  if (r.exit_code != 0) return counts;
  for (const auto& n : names) counts[n] = split(dir / (n + "-" + tag + ".dhat"));
  return counts;
}

TEST(Allocations, TheLoopsStepPathAllocatesNothingInDobcsimCodeOverFastDds) {
  const auto dir = testing::fresh_dir("allocations");
  ASSERT_TRUE(fs::exists("/usr/bin/valgrind")) << "valgrind is missing (scripts/install-deps.sh installs it)";
  const std::uint64_t n1 = 500, n2 = 2500;
  const auto c1 = count_run(dir, n1, 178);
  const auto c2 = count_run(dir, n2, 178);
  ASSERT_EQ(c1.size(), 3u);
  ASSERT_EQ(c2.size(), 3u);
  for (const char* name : {"plant", "dob", "dobc"}) {
    const double extra = static_cast<double>(n2 - n1);
    const auto per_step = [&](double Split::*part) { return (c2.at(name).*part - c1.at(name).*part) / extra; };
    std::printf("%-5s per step on the step path: dobcsim %.4f, Fast DDS %.3f; elsewhere %.3f (dobcsim's: %.0f in %llu steps, "
                "%.0f in %llu)\n", name, per_step(&Split::ours), per_step(&Split::fastdds), per_step(&Split::rest),
                c1.at(name).ours, static_cast<unsigned long long>(n1), c2.at(name).ours, static_cast<unsigned long long>(n2));
    // Before the step path was made allocation-free (ed4655f, measured the same way): plant 21.3, observer 28.0,
    // controller 10.0 per step in dobcsim code (Fast DDS 14.0).
    EXPECT_LE(per_step(&Split::ours), 0.02) << name << " allocates on its step path";
    // The classification sees the step path at all: Fast DDS allocates on it at every sample.
    EXPECT_GE(per_step(&Split::fastdds), 1.0) << name << ": no step-path allocation seen at all (is the stack too short?)";
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dobcsim
