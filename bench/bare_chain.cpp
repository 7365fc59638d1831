// A bare Fast DDS chain: `hops` processes in a ring, each re-publishing what it receives to the next, with
// the same IDL type (dobcsim::msg::PlantOutput, 4 states), the same QoS profile and transport as dobcsim's
// lockstep loop, and no dobcsim logic. Hop 0 drives `rounds` round trips and prints rounds per second.
//
//   --mode callback : each hop writes from inside on_data_available (the fastest wake-up; Fast DDS notes)
//   --mode thread   : the listener hands the sample to the hop's own thread (dobcsim's structure)
//   --rate HZ       : paced (callback mode): hop 0 sends round k at T_k = T_0 + k / HZ (absolute clock_nanosleep)
//                     and prints the round-trip latency p50 / p99 / max and the misses (round k not back by
//                     T_{k+1}), counted as dobcsim's real-time plant counts them: the floor of bench/realtime.sh
//   --fifo PRIO     : every hop takes SCHED_FIFO PRIO and mlockall before it makes its participant
//
// Before it counts, hop 0 sends probes (step kProbe) every 50 ms until one has come round: the ring is matched
// end to end (a sample written before the next hop's reader matched is lost, Fast DDS notes). A round that does
// not come back within --stall-timeout seconds ends the run with exit 1 and the round's number; the hops die with
// hop 0 (PR_SET_PDEATHSIG).
#include "dobcsim/msg/dobcsimPubSubTypes.h"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <CLI/CLI.hpp>

#include <sched.h>
#include <sys/prctl.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

namespace {
constexpr unsigned long long kProbe = ~0ULL;  // the step of a probe: forwarded by hops 1..n−1, dropped by hop 0

struct Hop : fdds::DataReaderListener, fdds::DataWriterListener {
  int index = 0, hops = 3;
  long rounds = 0;
  bool thread_mode = false;
  fdds::DataWriter* writer = nullptr;
  std::atomic<int> w_matched{0}, r_matched{0};
  std::atomic<long> received{0};
  std::atomic<bool> ring_closed{false};  // hop 0: a probe came round
  std::mutex m;
  std::condition_variable cv;
  std::deque<dobcsim::msg::PlantOutput> queue;
  dobcsim::msg::PlantOutput sample;
  std::vector<std::atomic<std::int64_t>>* arrivals = nullptr;  // paced hop 0: when round k came back [ns, steady]

  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override { w_matched = s.current_count; }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override { r_matched = s.current_count; }
  void forward(dobcsim::msg::PlantOutput& s) {
    if (index == 0 && s.stamp().step() == kProbe) {
      ring_closed = true;
      return;
    }
    if (index == 0 && arrivals != nullptr) {  // paced: note the arrival; the main thread sends the next round
      const auto k = static_cast<std::size_t>(s.stamp().step());
      if (k < arrivals->size()) (*arrivals)[k] = Clock::now().time_since_epoch().count();
      return;
    }
    if (index == 0) {
      s.stamp().step(s.stamp().step() + 1);  // hop 0 starts the next round
      if (static_cast<long>(s.stamp().step()) >= rounds) return;
    }
    writer->write(&s);
  }
  void on_data_available(fdds::DataReader* r) override {
    fdds::SampleInfo info;
    while (r->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (sample.stamp().step() != kProbe) ++received;
      if (thread_mode) {
        {
          std::lock_guard l(m);
          queue.push_back(sample);
        }
        cv.notify_one();
      } else {
        forward(sample);
      }
    }
  }
};
}  // namespace

// SCHED_FIFO `priority` and locked memory for this process (and the threads it makes after); says if refused.
void enter_fifo(int priority) {
  if (priority <= 0) return;
  sched_param sp{};
  sp.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) std::perror("bare_chain: SCHED_FIFO refused");
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) std::perror("bare_chain: mlockall refused");
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

int main(int argc, char** argv) {
  CLI::App app{"bare Fast DDS ring (benchmark baseline for dobcsim's lockstep loop)"};
  int hops = 3, domain = 150, index = -1, fifo = 0;
  long rounds = 20000;
  double rate = 0.0, stall_timeout = 10.0;
  std::string mode = "callback", qos;
  app.add_option("--hops", hops)->check(CLI::Range(2, 16));
  app.add_option("--rounds", rounds);
  app.add_option("--domain", domain);
  app.add_option("--mode", mode)->check(CLI::IsMember({"callback", "thread"}));
  app.add_option("--qos", qos)->required();
  app.add_option("--hop", index, "internal: run as hop i");
  app.add_option("--rate", rate, "paced: rounds per second (callback mode; prints latency and misses)")->check(CLI::PositiveNumber);
  app.add_option("--stall-timeout", stall_timeout, "seconds a round may take before the run ends with exit 1")
      ->check(CLI::PositiveNumber);
  app.add_option("--fifo", fifo, "SCHED_FIFO priority and mlockall in every hop (0: default scheduler)")->check(CLI::Range(0, 99));
  CLI11_PARSE(app, argc, argv);
  if (rate > 0.0 && mode != "callback") {
    std::fprintf(stderr, "bare_chain: --rate needs --mode callback\n");
    return 64;
  }
  enter_fifo(fifo);

  if (index < 0) {  // the driver: start hops 1..n−1, then be hop 0
    std::vector<pid_t> kids;
    for (int i = 1; i < hops; ++i) {
      const pid_t pid = fork();
      if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGTERM);  // a hop dies with the driver, however the driver ends
        if (getppid() == 1) _exit(1);       // the driver died before prctl
        const std::string hi = std::to_string(i), hs = std::to_string(hops), ds = std::to_string(domain), rs = std::to_string(rounds);
        execl("/proc/self/exe", argv[0], "--hop", hi.c_str(), "--hops", hs.c_str(), "--domain", ds.c_str(), "--rounds",
              rs.c_str(), "--mode", mode.c_str(), "--qos", qos.c_str(), "--fifo", std::to_string(fifo).c_str(), nullptr);
        _exit(127);
      }
      kids.push_back(pid);
    }
    index = 0;
    struct Reap {
      std::vector<pid_t>& k;
      ~Reap() {
        for (pid_t p : k) {
          kill(p, SIGTERM);
          kill(p, SIGCONT);  // a stopped hop wakes to take it
        }
        for (pid_t p : k) waitpid(p, nullptr, 0);
      }
    } reap{kids};
    return [&] {
      auto* f = fdds::DomainParticipantFactory::get_instance();
      f->load_XML_profiles_file(qos);
      fdds::DomainParticipantQos pq;
      f->get_participant_qos_from_profile("dobcsim.loopback", pq);
      auto* p = f->create_participant(static_cast<fdds::DomainId_t>(domain), pq);
      fdds::TypeSupport type(new dobcsim::msg::PlantOutputPubSubType());
      type.register_type(p);
      Hop hop;
      hop.index = 0;
      hop.hops = hops;
      hop.rounds = rounds;
      hop.thread_mode = mode == "thread";
      auto* out = p->create_topic("bench/hop1", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
      auto* in = p->create_topic("bench/hop0", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
      auto* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
      auto* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
      fdds::DataWriterQos wq;
      pub->get_datawriter_qos_from_profile("dobcsim/data", wq);
      fdds::DataReaderQos rq;
      sub->get_datareader_qos_from_profile("dobcsim/data", rq);
      hop.writer = pub->create_datawriter(out, wq, &hop, fdds::StatusMask::publication_matched());
      sub->create_datareader(in, rq, &hop, fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched());
      std::atomic<bool> stop{false};
      std::thread worker;
      if (hop.thread_mode) {
        worker = std::thread([&] {
          while (!stop) {
            std::unique_lock l(hop.m);
            hop.cv.wait_for(l, std::chrono::milliseconds(100), [&] { return !hop.queue.empty() || stop.load(); });
            if (hop.queue.empty()) continue;
            auto s = hop.queue.front();
            hop.queue.pop_front();
            l.unlock();
            hop.forward(s);
          }
        });
      }
      const auto finish = [&](int code) {
        stop = true;
        hop.cv.notify_all();
        if (worker.joinable()) worker.join();
        p->delete_contained_entities();
        f->delete_participant(p);
        return code;
      };
      dobcsim::msg::PlantOutput s;
      s.x({0.2, -0.2, 0.3, -0.2});
      s.y({0.2, -0.2, 0.3, -0.2});
      s.u_applied({1.0});
      s.u_source("bench");
      // Probes until one has come round (30 s at most), then 200 ms for those still on their way.
      s.stamp().step(kProbe);
      for (const auto give_up = Clock::now() + std::chrono::seconds(30); !hop.ring_closed;) {
        if (Clock::now() > give_up) {
          std::fprintf(stderr, "bare_chain: the ring of %d hops did not close within 30 s (discovery)\n", hops);
          return finish(1);
        }
        hop.writer->write(&s);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      s.stamp().step(0);
      if (rate > 0.0) {  // paced rounds: send k at T_k, then latencies and misses as dobcsim's plant counts them
        std::vector<std::atomic<std::int64_t>> arrivals(static_cast<std::size_t>(rounds));
        std::vector<std::int64_t> sent(static_cast<std::size_t>(rounds)), due(static_cast<std::size_t>(rounds) + 1);
        hop.arrivals = &arrivals;
        const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate));
        timespec start{};
        clock_gettime(CLOCK_MONOTONIC, &start);  // steady_clock is CLOCK_MONOTONIC on Linux
        const std::int64_t t0 = static_cast<std::int64_t>(start.tv_sec) * 1000000000 + start.tv_nsec + 10000000;
        for (std::size_t k = 0; k <= static_cast<std::size_t>(rounds); ++k) due[k] = t0 + static_cast<std::int64_t>(k) * period.count();
        for (std::size_t k = 0; k < static_cast<std::size_t>(rounds); ++k) {
          const timespec at{static_cast<time_t>(due[k] / 1000000000), static_cast<long>(due[k] % 1000000000)};
          while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) != 0) {
          }
          sent[k] = Clock::now().time_since_epoch().count();
          s.stamp().step(k);
          hop.writer->write(&s);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        hop.arrivals = nullptr;
        std::vector<double> latency, late;
        long misses = 0;
        for (std::size_t k = 0; k < static_cast<std::size_t>(rounds); ++k) {
          const std::int64_t a = arrivals[k].load();
          late.push_back(static_cast<double>(sent[k] - due[k]) * 1e-6);
          if (a == 0 || a > due[k + 1]) ++misses;
          if (a != 0) latency.push_back(static_cast<double>(a - sent[k]) * 1e-6);
        }
        std::printf("bare_chain paced hops=%d rate=%.0f rounds=%ld fifo=%d latency_ms p50=%.3f p99=%.3f max=%.3f "
                    "misses=%ld (%.2f %%) wakeup_late_ms p99=%.3f max=%.3f\n",
                    hops, rate, rounds, fifo, quantile(latency, 0.5), quantile(latency, 0.99), quantile(latency, 1.0), misses,
                    100.0 * static_cast<double>(misses) / static_cast<double>(rounds), quantile(late, 0.99), quantile(late, 1.0));
        return finish(0);
      }
      const auto t0 = Clock::now();
      hop.writer->write(&s);
      long seen = 0;
      auto last_progress = t0;
      while (hop.received < rounds) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        const auto now = Clock::now();
        if (hop.received != seen) {
          seen = hop.received;
          last_progress = now;
        } else if (std::chrono::duration<double>(now - last_progress).count() > stall_timeout) {
          std::fprintf(stderr, "bare_chain: round %ld did not come back within %.1f s (mode %s)\n", seen, stall_timeout,
                       mode.c_str());
          return finish(1);
        }
      }
      const double el = std::chrono::duration<double>(Clock::now() - t0).count();
      std::printf("bare_chain mode=%s hops=%d rounds=%ld seconds=%.3f rounds_per_second=%.1f\n", mode.c_str(), hops,
                  hop.received.load(), el, static_cast<double>(hop.received.load()) / el);
      return finish(0);
    }();
  }

  // A forwarding hop: bench/hop<i> → bench/hop<(i+1) % hops>; ends on SIGTERM.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  auto* f = fdds::DomainParticipantFactory::get_instance();
  f->load_XML_profiles_file(qos);
  fdds::DomainParticipantQos pq;
  f->get_participant_qos_from_profile("dobcsim.loopback", pq);
  auto* p = f->create_participant(static_cast<fdds::DomainId_t>(domain), pq);
  fdds::TypeSupport type(new dobcsim::msg::PlantOutputPubSubType());
  type.register_type(p);
  Hop hop;
  hop.index = index;
  hop.hops = hops;
  hop.rounds = rounds;
  hop.thread_mode = mode == "thread";
  auto* in = p->create_topic("bench/hop" + std::to_string(index), type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  auto* out = p->create_topic("bench/hop" + std::to_string((index + 1) % hops), type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  auto* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  auto* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataWriterQos wq;
  pub->get_datawriter_qos_from_profile("dobcsim/data", wq);
  fdds::DataReaderQos rq;
  sub->get_datareader_qos_from_profile("dobcsim/data", rq);
  hop.writer = pub->create_datawriter(out, wq, &hop, fdds::StatusMask::publication_matched());
  sub->create_datareader(in, rq, &hop, fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched());
  std::atomic<bool> stop{false};
  std::thread worker;
  if (hop.thread_mode) {
    worker = std::thread([&] {
      while (!stop) {
        std::unique_lock l(hop.m);
        hop.cv.wait_for(l, std::chrono::milliseconds(100), [&] { return !hop.queue.empty(); });
        if (hop.queue.empty()) continue;
        auto s = hop.queue.front();
        hop.queue.pop_front();
        l.unlock();
        hop.forward(s);
      }
    });
  }
  int sig = 0;
  sigwait(&set, &sig);
  stop = true;
  if (worker.joinable()) worker.join();
  p->delete_contained_entities();
  f->delete_participant(p);
  return 0;
}
