// The network model in real time (docs/networked.md, "In real time"): over Fast DDS, in a paced run, each receiver holds
// a modelled link's samples on the monotonic clock and loses them with the seeded draws of lockstep; run.json reports
// per link what was configured beside what was measured. The losses are the realisation's own (the same samples as
// the lockstep replay of the same scenario, computed independently by the runner's record::link_figures); the delays
// are measured, so they are checked with tolerances that hold on a loaded 2-core machine.
#include "process_test.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <map>

namespace dobcsim {
namespace {
namespace fs = std::filesystem;

const std::string kBin = DOBCSIM_BIN_DIR;

class RealtimeNetwork : public testing::ProcessTest {
 protected:
  RealtimeNetwork() : ProcessTest("realtime-network") {}
  testing::Completed run(const fs::path& s, const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> args = {kBin + "/dobcsim-run", s.string(), "--out", (dir_ / out).string(), "--no-plots", "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    return testing::run(args, dir_ / (out + ".log"));
  }
  nlohmann::json json(const fs::path& p) const { return nlohmann::json::parse(testing::read_file(p)); }
};

TEST_F(RealtimeNetwork, EachLinkIsHeldOnTheClockLosesTheLockstepSamplesAndReportsWhatItMeasured) {
  // 3 s at h = 1 ms: 3001 plant outputs, 3001 estimates, 3000 commands. The links' delays (5.5-7.5 ms round the
  // loop) exceed h, so the paced loop runs on held commands, and a scheduling stall of this shared VM holds a command
  // for 20-100 ms. The A4D loop did not survive that (CI and alone, 2026-12-21: |x3| > 1e6 at t = 1.1 s), and what
  // is checked here is the links, not a loop's delay margin: so the plant is ẋ = −x + u + d, stable with any input
  // held for any time, under the paper's DOBC u = −d̂ + K x with the Section 4 observer (13) of the harmonic
  // d = w1, ẇ = [[0, 5], [−5, 0]] w; L = [−4; −0.8] puts the error's eigenvalues, of W + L B0 V, at −2 ± 5i.
  const auto s = write("rt-net.yaml", "name: rt-net\ntime: {step: 0.001, duration: 3}\n"
                                          "plant: {A0: [[-1]], B0: [[1]], x0: [1]}\n"
                                          "disturbance: {W: [[0, 5], [-5, 0]], V: [[1, 0]], w0: [1, 0]}\n"
                                          "observers: {dob: {kind: disturbance, L: [[-4], [-0.8]]}}\n"
                                          "controllers: {dobc: {law: dobc, K: [[-1]], observer: dob}}\n"
                                          "metrics: {window_start: 1, estimate_window: 0.5}\n"
                                          "network:\n  seed: 11\n  links:\n"
                                          "    plant->observer: {delay: 0.004, loss: 0.1}\n"
                                          "    observer->controller: {delay: {uniform: [0, 0.002]}}\n"
                                          "    controller->plant: {delay: 0.0015, loss: {gilbert_elliott: {p: 0.02, r: 0.3}}}\n");
  const auto lockstep = run(s, "lockstep", {"--in-process"});
  ASSERT_EQ(lockstep.exit_code, 0) << lockstep.output;
  const auto rt = run(s, "rt", {"--domain", "216", "--realtime", "--accept-degraded"});
  ASSERT_EQ(rt.exit_code, 0) << rt.output;
  const auto j = json(dir_ / "rt/run.json");
  ASSERT_EQ(j["mode"], "realtime");
  ASSERT_TRUE(j.contains("network")) << j.dump(1);
  const auto& links = j["network"]["links"];
  ASSERT_EQ(links.size(), 3u) << links.dump(1);
  const auto replay = json(dir_ / "lockstep/metrics.json")["network"];
  const std::map<std::string, std::pair<double, double>> configured = {
      {"plant->dob", {4.0, 0.1}}, {"dob->dobc", {1.0, 0.0}}, {"controller->plant", {1.5, 0.02 / (0.02 + 0.3)}}};
  for (const auto& l : links) {
    const std::string name = l["link"];
    SCOPED_TRACE(name + ": " + l.dump());
    ASSERT_EQ(configured.count(name), 1u);
    EXPECT_NEAR(double(l["configured"]["delay_mean_ms"]), configured.at(name).first, 1e-9);
    EXPECT_NEAR(double(l["configured"]["loss_rate"]), configured.at(name).second, 1e-12);
    const auto& m = l["measured"];
    ASSERT_TRUE(m.is_object());
    ASSERT_TRUE(replay.contains(name)) << replay.dump(1);
    // The model loses exactly the samples lockstep loses: over all N of them L = replay.lost; a loaded machine may
    // end the run before the last few reach the receiver (the plant does not wait in real time), so with s of the N
    // sent, L − (N − s) ≤ lost ≤ L, whichever samples are missing.
    const std::uint64_t all = replay[name]["sent"], all_lost = replay[name]["lost"];
    const std::uint64_t sent = m["sent"], delivered = m["delivered"], lost = m["lost"], late = m["late"], unarrived = m["unarrived"];
    EXPECT_LE(sent, all);
    EXPECT_GE(sent, all * 9 / 10);
    EXPECT_LE(lost, all_lost);
    EXPECT_GE(lost + (all - sent), all_lost);
    if (configured.at(name).second > 0) {
      EXPECT_GT(lost, 0u);
    }
    EXPECT_EQ(sent, delivered + lost + late + unarrived);
    // At least a tenth are used; the rest are late: a receiver that comes to an instant late (a loaded machine) takes
    // only the newest sample due. Beside stress-ng --cpu 2, 747-986 of plant->dob's 3001 were used (2026-12-22).
    EXPECT_GT(delivered, sent / 10);
    // Measured from the sender's write to the use: at least the configured delay. The median is at most it plus the
    // wait for the next instant (h = 1 ms, sample-instant receivers only) and 2 ms of transport and scheduling on a
    // loaded machine; the mean, which a loaded machine's outliers pull up, at most 10 ms more.
    const double mean = m["delay_ms"]["mean"], p50 = m["delay_ms"]["p50"], transport = m["transport_mean_ms"];
    const double want = configured.at(name).first;
    const double wait = name == "controller->plant" ? 0.0 : 1.0;  // h [ms]
    // The samples used on the uniform link are biased to its shorter delays (a long one is overtaken: late), so
    // there the floor is its least delay, 0; the constant links never overtake.
    const double least = name == "dob->dobc" ? 0.0 : want;
    EXPECT_GE(mean, least + transport - 0.01);
    EXPECT_LE(mean, want + wait + 10.0);
    EXPECT_GE(p50, least - 0.05);
    EXPECT_LE(p50, want + wait + 2.0);
    EXPECT_GT(transport, 0.0);
    EXPECT_LT(transport, mean + 1e-9);
  }
  // The summary says it, one line per link.
  EXPECT_NE(rt.output.find("[rt-net] link plant->dob: delay 4 ms configured (mean), "), std::string::npos) << rt.output;
  // Lockstep's metrics.json has the replayed network figures; the real-time run's have no replay (its figures are
  // the measured ones in run.json).
  EXPECT_FALSE(json(dir_ / "rt/metrics.json").contains("network"));
}

}  // namespace
}  // namespace dobcsim
