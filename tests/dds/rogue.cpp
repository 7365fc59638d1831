// Test tool: an uninvited participant in a run's partition, written directly against Fast DDS and the IDL (as a
// component of another implementation would be), that was never admitted by the runner. It writes, for 5 s:
//   --kind nan-estimate   dobcsim/estimate samples of observer "dob" whose d_hat is NaN
//   --kind control        dobcsim/control commands u = --u of controller --controller (default "dobc")
//   --kind short-control  the same with two entries (a malformed command for a one-input plant)
//   --kind read-output    reads dobcsim/plant/output; prints "samples read: N" and "matched writers: N"
// With --pki DIR --identity ID it authenticates with that identity's certificate and permissions (DDS Security), as
// an insider with a valid certificate would. A writer or reader the access control refuses to create prints
// "refused by access control" and exits 4.
// Receivers must drop and count all of it, and the run must go on untouched. At the end it prints the most readers
// its writer matched at once ("matched readers: N").
#include "dobcsim/msg/dobcsimPubSubTypes.h"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <thread>
#include <utility>
#include <vector>

namespace fdds = eprosima::fastdds::dds;

namespace {
// 5 s of reading the run's plant output: every sample that arrives is counted.
int read_output(fdds::DomainParticipant* participant, const std::string& run_id) {
  fdds::TypeSupport type(new dobcsim::msg::PlantOutputPubSubType());
  type.register_type(participant);
  auto* topic = participant->create_topic("dobcsim/plant/output", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    std::printf("refused by access control: no topic dobcsim/plant/output\n");
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
    return 4;
  }
  fdds::SubscriberQos sub_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  sub_qos.partition().push_back(("dobcsim/" + run_id).c_str());
  auto* sub = participant->create_subscriber(sub_qos);
  fdds::DataReaderQos rqos;
  sub->get_datareader_qos_from_profile("dobcsim/data", rqos);
  auto* reader = sub->create_datareader(topic, rqos);
  int code = 0;
  if (reader == nullptr) {
    std::printf("refused by access control: no reader on dobcsim/plant/output\n");
    code = 4;
  } else {
    long samples = 0;
    int most_writers = 0;
    dobcsim::msg::PlantOutput y;
    fdds::SampleInfo info;
    for (int i = 0; i < 100; ++i) {
      while (reader->take_next_sample(&y, &info) == ReturnCode_t::RETCODE_OK) samples += info.valid_data ? 1 : 0;
      fdds::SubscriptionMatchedStatus matched;
      if (reader->get_subscription_matched_status(matched) == ReturnCode_t::RETCODE_OK) {
        most_writers = std::max(most_writers, matched.current_count);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    std::printf("samples read: %ld\nmatched writers: %d\n", samples, most_writers);
  }
  participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  return code;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dobcsim-rogue: an uninvited participant writing into a run (test tool)"};
  int domain = 0;
  std::string qos, run_id, kind = "nan-estimate", controller = "dobc";
  double u = 1000.0;
  app.add_option("--domain", domain)->required();
  app.add_option("--qos", qos)->required();
  app.add_option("--run-id", run_id, "the run's id: its DDS partition is dobcsim/<id>")->required();
  std::string pki, identity;
  app.add_option("--kind", kind)->check(CLI::IsMember({"nan-estimate", "control", "short-control", "read-output"}));
  app.add_option("--pki", pki, "DDS Security: a PKI folder (dobcsim-pki layout)");
  app.add_option("--identity", identity, "DDS Security: whose certificate and permissions to use");
  app.add_option("--controller", controller);
  app.add_option("--u", u);
  CLI11_PARSE(app, argc, argv);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(qos) != ReturnCode_t::RETCODE_OK) return 3;
  fdds::DomainParticipantQos pqos;
  factory->get_participant_qos_from_profile("dobcsim.loopback", pqos);
  if (!pki.empty()) {
    const std::string ca = "file://" + pki + "/ca.cert.pem", own = "file://" + pki + "/" + identity + "/";
    for (const auto& [name, value] : std::vector<std::pair<std::string, std::string>>{
             {"dds.sec.auth.plugin", "builtin.PKI-DH"},
             {"dds.sec.auth.builtin.PKI-DH.identity_ca", ca},
             {"dds.sec.auth.builtin.PKI-DH.identity_certificate", own + "cert.pem"},
             {"dds.sec.auth.builtin.PKI-DH.private_key", own + "key.pem"},
             {"dds.sec.access.plugin", "builtin.Access-Permissions"},
             {"dds.sec.access.builtin.Access-Permissions.permissions_ca", ca},
             {"dds.sec.access.builtin.Access-Permissions.governance", "file://" + pki + "/governance.p7s"},
             {"dds.sec.access.builtin.Access-Permissions.permissions", own + "permissions.p7s"},
             {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"}}) {
      pqos.properties().properties().emplace_back(name, value);
    }
  }
  auto* participant = factory->create_participant(static_cast<fdds::DomainId_t>(domain), pqos);
  if (participant == nullptr) return 3;
  if (kind == "read-output") return read_output(participant, run_id);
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
  auto* writer = topic == nullptr ? nullptr : pub->create_datawriter(topic, wqos);
  if (writer == nullptr) {
    std::printf("refused by access control: no %s on %s\n", topic == nullptr ? "topic" : "writer", estimate ? "dobcsim/estimate" : "dobcsim/control");
    participant->delete_contained_entities();
    factory->delete_participant(participant);
    return 4;
  }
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
