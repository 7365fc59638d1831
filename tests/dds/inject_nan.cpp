// Test tool: joins a DDS domain and publishes dobcsim/estimate samples whose d_hat is NaN, bypassing the
// endpoint's own finiteness check, to prove that receivers reject and report non-finite values.
#include "dobcsim/msg/dobcsimPubSubTypes.h"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <thread>

namespace fdds = eprosima::fastdds::dds;

int main(int argc, char** argv) {
  CLI::App app{"dobcsim-inject-nan: publish NaN estimates (test tool)"};
  int domain = 0;
  std::string qos;
  std::string run_id;
  app.add_option("--domain", domain)->required();
  app.add_option("--run-id", run_id, "the run's id: its DDS partition is dobcsim/<id>")->required();
  app.add_option("--qos", qos)->required();
  CLI11_PARSE(app, argc, argv);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(qos) != ReturnCode_t::RETCODE_OK) return 3;
  fdds::DomainParticipantQos pqos;
  factory->get_participant_qos_from_profile("dobcsim.loopback", pqos);
  auto* participant = factory->create_participant(static_cast<fdds::DomainId_t>(domain), pqos);
  if (participant == nullptr) return 3;
  fdds::TypeSupport type(new dobcsim::msg::EstimatePubSubType());
  type.register_type(participant);
  auto* topic = participant->create_topic("dobcsim/estimate", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::PublisherQos pub_qos = fdds::PUBLISHER_QOS_DEFAULT;
  pub_qos.partition().push_back(("dobcsim/" + run_id).c_str());
  auto* pub = participant->create_publisher(pub_qos);
  fdds::DataWriterQos wqos;
  pub->get_datawriter_qos_from_profile("dobcsim/data", wqos);
  auto* writer = pub->create_datawriter(topic, wqos);
  dobcsim::msg::Estimate e;
  e.observer("dob");
  e.d_hat({std::nan("")});
  e.w_hat({0.0, 0.0});
  for (int i = 0; i < 100; ++i) {  // 5 s of attempts; readers match within about a second
    e.stamp().step(1000000 + static_cast<unsigned long long>(i));
    e.stamp().t(1000.0);
    writer->write(&e);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return 0;
}
