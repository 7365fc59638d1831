// Test tool: an uninvited participant in a run's partition, written directly against Fast DDS and the IDL (as a
// component of another implementation would be), that was never admitted by the runner. It writes, for 5 s:
//   --kind nan-estimate   dobcsim/estimate samples of observer "dob" whose d_hat is NaN
//   --kind control        dobcsim/control commands u = --u of controller --controller (default "dobc")
//   --kind short-control  the same with two entries (a malformed command for a one-input plant)
// Receivers must drop and count all of it, and the run must go on untouched. At the end it prints the most readers
// its writer matched at once ("matched readers: N").
#include "dobcsim/msg/dobcsimPubSubTypes.h"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <thread>

namespace fdds = eprosima::fastdds::dds;

int main(int argc, char** argv) {
  CLI::App app{"dobcsim-rogue: an uninvited participant writing into a run (test tool)"};
  int domain = 0;
  std::string qos, run_id, kind = "nan-estimate", controller = "dobc";
  double u = 1000.0;
  app.add_option("--domain", domain)->required();
  app.add_option("--qos", qos)->required();
  app.add_option("--run-id", run_id, "the run's id: its DDS partition is dobcsim/<id>")->required();
  app.add_option("--kind", kind)->check(CLI::IsMember({"nan-estimate", "control", "short-control"}));
  app.add_option("--controller", controller);
  app.add_option("--u", u);
  CLI11_PARSE(app, argc, argv);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(qos) != ReturnCode_t::RETCODE_OK) return 3;
  fdds::DomainParticipantQos pqos;
  factory->get_participant_qos_from_profile("dobcsim.loopback", pqos);
  auto* participant = factory->create_participant(static_cast<fdds::DomainId_t>(domain), pqos);
  if (participant == nullptr) return 3;
  const bool estimate = kind == "nan-estimate";
  fdds::TypeSupport type(estimate ? static_cast<fdds::TopicDataType*>(new dobcsim::msg::EstimatePubSubType())
                                  : static_cast<fdds::TopicDataType*>(new dobcsim::msg::ControlCommandPubSubType()));
  type.register_type(participant);
  auto* topic = participant->create_topic(estimate ? "dobcsim/estimate" : "dobcsim/control", type.get_type_name(),
                                          fdds::TOPIC_QOS_DEFAULT);
  fdds::PublisherQos pub_qos = fdds::PUBLISHER_QOS_DEFAULT;
  pub_qos.partition().push_back(("dobcsim/" + run_id).c_str());
  auto* pub = participant->create_publisher(pub_qos);
  fdds::DataWriterQos wqos;
  pub->get_datawriter_qos_from_profile(estimate ? "dobcsim/data" : "dobcsim/control", wqos);
  auto* writer = pub->create_datawriter(topic, wqos);
  int most_readers = 0;  // the most readers of the run this writer matched at once (printed: tests check it)
  for (int i = 0; i < 100; ++i) {  // 5 s of attempts; readers match within about a second
    fdds::PublicationMatchedStatus matched;
    if (writer->get_publication_matched_status(matched) == ReturnCode_t::RETCODE_OK) {
      most_readers = std::max(most_readers, matched.current_count);
    }
    if (estimate) {
      dobcsim::msg::Estimate e;
      e.observer("dob");
      e.d_hat({std::nan("")});
      e.w_hat({0.0, 0.0});
      e.stamp().step(1000000 + static_cast<unsigned long long>(i));
      e.stamp().t(1000.0);
      writer->write(&e);
    } else {
      // Commands for the steps the run is likely at: a wide range, so some land on steps not yet done.
      for (unsigned long long k = 0; k < 20000; k += 500) {
        dobcsim::msg::ControlCommand c;
        c.controller(controller);
        c.strength(1000000);
        c.stamp().step(k + static_cast<unsigned long long>(i) * 5);
        c.stamp().t(0.001 * static_cast<double>(c.stamp().step()));
        c.u(kind == "control" ? std::vector<double>{u} : std::vector<double>{u, u});
        writer->write(&c);
      }
      writer->assert_liveliness();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::printf("matched readers: %d\n", most_readers);
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return 0;
}
