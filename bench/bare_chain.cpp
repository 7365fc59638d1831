// A bare Fast DDS chain: `hops` processes in a ring, each re-publishing what it receives to the next, with
// the same IDL type (dobcsim::msg::PlantOutput, 4 states), the same QoS profile and transport as dobcsim's
// lockstep loop, and no dobcsim logic. Hop 0 drives `rounds` round trips and prints rounds per second.
//
//   --mode callback : each hop writes from inside on_data_available (the fastest wake-up; Fast DDS notes)
//   --mode thread   : the listener hands the sample to the hop's own thread (dobcsim's structure)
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

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <thread>

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

namespace {
struct Hop : fdds::DataReaderListener, fdds::DataWriterListener {
  int index = 0, hops = 3;
  long rounds = 0;
  bool thread_mode = false;
  fdds::DataWriter* writer = nullptr;
  std::atomic<int> w_matched{0}, r_matched{0};
  std::atomic<long> received{0};
  std::mutex m;
  std::condition_variable cv;
  std::deque<dobcsim::msg::PlantOutput> queue;
  dobcsim::msg::PlantOutput sample;

  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override { w_matched = s.current_count; }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override { r_matched = s.current_count; }
  void forward(dobcsim::msg::PlantOutput& s) {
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
      ++received;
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

int main(int argc, char** argv) {
  CLI::App app{"bare Fast DDS ring (benchmark baseline for dobcsim's lockstep loop)"};
  int hops = 3, domain = 150, index = -1;
  long rounds = 20000;
  std::string mode = "callback", qos;
  app.add_option("--hops", hops)->check(CLI::Range(2, 16));
  app.add_option("--rounds", rounds);
  app.add_option("--domain", domain);
  app.add_option("--mode", mode)->check(CLI::IsMember({"callback", "thread"}));
  app.add_option("--qos", qos)->required();
  app.add_option("--hop", index, "internal: run as hop i");
  CLI11_PARSE(app, argc, argv);

  if (index < 0) {  // the driver: start hops 1..n−1, then be hop 0
    std::vector<pid_t> kids;
    for (int i = 1; i < hops; ++i) {
      const pid_t pid = fork();
      if (pid == 0) {
        const std::string hi = std::to_string(i), hs = std::to_string(hops), ds = std::to_string(domain), rs = std::to_string(rounds);
        execl("/proc/self/exe", argv[0], "--hop", hi.c_str(), "--hops", hs.c_str(), "--domain", ds.c_str(), "--rounds",
              rs.c_str(), "--mode", mode.c_str(), "--qos", qos.c_str(), nullptr);
        _exit(127);
      }
      kids.push_back(pid);
    }
    index = 0;
    struct Reap {
      std::vector<pid_t>& k;
      ~Reap() {
        for (pid_t p : k) kill(p, SIGTERM);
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
      const auto give_up = Clock::now() + std::chrono::seconds(30);
      while ((hop.w_matched < 1 || hop.r_matched < 1) && Clock::now() < give_up) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      std::this_thread::sleep_for(std::chrono::seconds(1));  // the other hops match each other
      std::thread worker;
      if (hop.thread_mode) {
        worker = std::thread([&] {
          while (true) {
            std::unique_lock l(hop.m);
            hop.cv.wait(l, [&] { return !hop.queue.empty() || hop.received >= rounds; });
            if (hop.queue.empty()) return;
            auto s = hop.queue.front();
            hop.queue.pop_front();
            l.unlock();
            hop.forward(s);
          }
        });
      }
      dobcsim::msg::PlantOutput s;
      s.x({0.2, -0.2, 0.3, -0.2});
      s.y({0.2, -0.2, 0.3, -0.2});
      s.u_applied({1.0});
      s.u_source("bench");
      s.stamp().step(0);
      const auto t0 = Clock::now();
      hop.writer->write(&s);
      while (hop.received < rounds && Clock::now() < t0 + std::chrono::minutes(5)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      const double el = std::chrono::duration<double>(Clock::now() - t0).count();
      hop.cv.notify_all();
      if (worker.joinable()) worker.join();
      std::printf("bare_chain mode=%s hops=%d rounds=%ld seconds=%.3f rounds_per_second=%.1f\n", mode.c_str(), hops,
                  hop.received.load(), el, static_cast<double>(hop.received.load()) / el);
      p->delete_contained_entities();
      f->delete_participant(p);
      return hop.received >= rounds ? 0 : 1;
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
