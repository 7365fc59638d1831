#include "dobcsim/dds/dds_endpoint.h"

#include "convert.h"
#include "dobcsim/dds/pki.h"
#include "dobcsim/msg/dobcsimPubSubTypes.h"
#include "dobcsim/runtime/run_id.h"

#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastrtps/utils/IPLocator.h>

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <thread>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>

namespace dobcsim::dds {
namespace fdds = eprosima::fastdds::dds;
namespace fs = std::filesystem;
using runtime::Topic;

namespace {
bool is_ipv4(const std::string& ip) {
  int a = 0, b = 0, c = 0, d = 0, n = 0;
  return std::sscanf(ip.c_str(), "%d.%d.%d.%d%n", &a, &b, &c, &d, &n) == 4 && n == static_cast<int>(ip.size()) && a >= 0 &&
         a < 256 && b >= 0 && b < 256 && c >= 0 && c < 256 && d >= 0 && d < 256;
}
bool is_host_name(const std::string& h) {
  return !h.empty() && h.size() <= 253 && h.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789.-") ==
                                               std::string::npos && std::isalnum(static_cast<unsigned char>(h.front())) != 0;
}


// The IDL type and generated TopicDataType of each topic of the registry.
template <Topic T>
struct TopicType;
#define DOBCSIM_TOPIC_TYPE_(id, core, idl, name, qos) \
  template <>                                    \
  struct TopicType<Topic::id> {                  \
    using Idl = msg::idl;                        \
    using PubSub = msg::idl##PubSubType;         \
  };
DOBCSIM_TOPICS(DOBCSIM_TOPIC_TYPE_)
#undef DOBCSIM_TOPIC_TYPE_

// Calls f(std::integral_constant<Topic, T>) for the topic t: turns a run-time topic into a compile-time one.
template <class F>
decltype(auto) with_topic(Topic t, F&& f) {
  switch (t) {
#define DOBCSIM_TOPIC_CASE_(id, core, idl, name, qos) \
  case Topic::id: return f(std::integral_constant<Topic, Topic::id>{});
    DOBCSIM_TOPICS(DOBCSIM_TOPIC_CASE_)
#undef DOBCSIM_TOPIC_CASE_
  }
  throw std::logic_error("unknown topic");
}

// The 32 hex digits of a handle (a writer's GUID), into `s` (its storage reused).
void handle_id(const fdds::InstanceHandle_t& h, std::string& s) {
  static const char* hex = "0123456789abcdef";
  s.resize(32);
  for (std::size_t i = 0; i < 16; ++i) {
    const auto b = h.value[i];
    s[2 * i] = hex[(b >> 4) & 0xF];
    s[2 * i + 1] = hex[b & 0xF];
  }
}
std::string handle_id(const fdds::InstanceHandle_t& h) {
  std::string s;
  handle_id(h, s);
  return s;
}

// The run's control topics: a component has these before it is admitted (DdsOptions::defer_data).
bool is_control(Topic t) { return t == Topic::Status || t == Topic::RunCommand; }

// A writer's GUID (prefix + entity id, 32 hex digits) → its participant's GUID prefix (24 hex digits).
std::string participant_of(const std::string& writer) { return writer.substr(0, 24); }

fdds::TypeSupport type_of(Topic t) {
  return with_topic(t, [](auto topic) { return fdds::TypeSupport(new typename TopicType<decltype(topic)::value>::PubSub()); });
}

// The builtin plugins of DDS Security with one participant's files (pki.h): PKI-DH, Access-Permissions, AES-GCM-GMAC.
void add_security(fdds::DomainParticipantQos& pqos, const SecurityFiles& files) {
  for (const auto& [name, value] : security_properties(files)) pqos.properties().properties().emplace_back(name, value);
}

// Discovery through a server (id 0, the GUID prefix `fast-discovery-server -i 0` takes), as its client.
void use_discovery_server(fdds::DomainParticipantQos& pqos, const std::string& address) {
  const auto server_address = parse_server_address(address);
  const std::string ip = resolve_ipv4(server_address.host, std::chrono::seconds(10));
  auto& discovery = pqos.wire_protocol().builtin.discovery_config;
  discovery.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
  eprosima::fastdds::rtps::RemoteServerAttributes server;
  server.ReadguidPrefix(eprosima::fastdds::rtps::DEFAULT_ROS2_SERVER_GUIDPREFIX);  // fast-discovery-server -i 0
  eprosima::fastrtps::rtps::Locator_t locator;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, ip);
  locator.port = static_cast<std::uint32_t>(server_address.port);
  server.metatrafficUnicastLocatorList.push_back(locator);
  discovery.m_DiscoveryServers.push_back(server);
  pqos.wire_protocol().builtin.initialPeersList.clear();
}

// Unicast discovery of the participants on the hosts `peers` ("IP,IP,…"): the initial peers, with no port (Fast DDS
// tries the well-known ports of participant ids 0..maxInitialPeersRange).
void use_peers(fdds::DomainParticipantQos& pqos, const std::string& peers) {
  auto& list = pqos.wire_protocol().builtin.initialPeersList;
  list.clear();
  std::size_t from = 0;
  while (from <= peers.size()) {
    const auto to = std::min(peers.find(',', from), peers.size());
    const std::string ip = peers.substr(from, to - from);
    if (!ip.empty()) {
      if (!is_ipv4(ip)) throw std::invalid_argument("--peers '" + peers + "': '" + ip + "' is not an IPv4 address");
      eprosima::fastrtps::rtps::Locator_t locator;
      eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, ip);
      list.push_back(locator);
    }
    from = to + 1;
  }
  if (list.empty()) throw std::invalid_argument("--peers '" + peers + "': expected IPv4 addresses separated by commas");
}

// A topic the endpoint writes too (the disturbance generator reads dobcsim/run/status): its samples are only
// queued, never handled in the callback. Fast DDS calls on_data_available holding the reader's lock, and a
// write from this process takes that lock for its own reader (intra-process delivery): handling the sample in the
// callback, under the component's lock, while the component's thread writes under it, would deadlock.
// No exception leaves a Fast DDS callback (they are noexcept): one raised inside is counted and reported to the
// inbox as LocalEvent{TransportError}, which fails the component (or the run) naming the topic and the error.
struct ReaderListener : fdds::DataReaderListener {
  Topic topic;
  runtime::Inbox* inbox = nullptr;
  bool queue_only = false;
  std::atomic<std::int32_t> matched{0};
  std::atomic<int> errors{0};
  ReaderListener(Topic t, runtime::Inbox* i, bool q) : topic(t), inbox(i), queue_only(q) {}
  void put(runtime::Event e) const { queue_only ? inbox->enqueue(std::move(e)) : inbox->push(std::move(e)); }
  void report(const char* what) noexcept {
    const int n = ++errors;
    try {
      inbox->enqueue(runtime::LocalEvent{runtime::LocalEvent::Kind::TransportError, std::string(runtime::topic_name(topic)), n,
                                         what});
    } catch (...) {  // nothing can be allocated: the count stays, and the next error reports it
    }
  }
  void report_current() noexcept {
    try {
      throw;
    } catch (const std::exception& e) {
      report(e.what());
    } catch (...) {
      report("an exception that is not a std::exception");
    }
  }

  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& info) override {
    matched = info.current_count;
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) noexcept override {
    try {
      const auto who = handle_id(s.last_publication_handle);
      if (s.not_alive_count_change > 0) inbox->push(runtime::WriterLiveliness{topic, who, false});
      if (s.alive_count_change > 0) inbox->push(runtime::WriterLiveliness{topic, who, true});
    } catch (...) {
      report_current();
    }
  }
};

// Takes every available sample, converts it (one to_core per message type) and offers it to the inbox. Never
// throws. The IDL sample and the event are the listener's, filled in place: while the inbox's handler takes each
// event (the component handles it in this thread) and the samples keep their shape, nothing is allocated per
// sample here. An event that is queued is moved out, and the next one is built afresh.
template <Topic T>
struct TypedReaderListener final : ReaderListener {
  using ReaderListener::ReaderListener;
  using Core = std::variant_alternative_t<static_cast<std::size_t>(T), runtime::Message>;
  typename TopicType<T>::Idl sample;
  runtime::Event event{runtime::Delivery{Core{}, {}, {}}};
  void on_data_available(fdds::DataReader* reader) noexcept override {
    try {
      fdds::SampleInfo info;
      while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        if (!std::holds_alternative<runtime::Delivery>(event)) event = runtime::Delivery{Core{}, {}, {}};
        auto& d = std::get<runtime::Delivery>(event);
        if (!std::holds_alternative<Core>(d.message)) d.message = Core{};
        handle_id(info.publication_handle, d.writer);
        d.participant.assign(d.writer, 0, 24);  // the writer GUID's prefix: its participant
        // Both stamps are the wall clock of this host's Fast DDS (measurement only: a real-time link's report).
        d.transport = std::max(0.0, 1e-9 * static_cast<double>(info.reception_timestamp.to_ns() - info.source_timestamp.to_ns()));
        try {
          to_core(sample, std::get<Core>(d.message));
        } catch (const std::exception& e) {
          put(runtime::Rejected{topic, d.writer, e.what(), d.participant});
          continue;
        }
        queue_only ? inbox->enqueue(std::move(event)) : inbox->offer(event);
      }
    } catch (...) {
      this->report_current();
    }
  }
};

std::unique_ptr<ReaderListener> make_reader_listener(Topic t, runtime::Inbox* inbox, bool queue_only) {
  return with_topic(t, [&](auto topic) -> std::unique_ptr<ReaderListener> {
    return std::make_unique<TypedReaderListener<decltype(topic)::value>>(t, inbox, queue_only);
  });
}

struct WriterListener final : fdds::DataWriterListener {
  std::atomic<std::int32_t> matched{0};
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& info) override {
    matched = info.current_count;
  }
};

// One reusable IDL sample per topic, filled by to_dds and written: element T is TopicType<T>::Idl.
template <class Seq>
struct SamplesOf;
template <std::size_t... I>
struct SamplesOf<std::index_sequence<I...>> {
  using type = std::tuple<typename TopicType<static_cast<Topic>(I)>::Idl...>;
};
using Samples = SamplesOf<std::make_index_sequence<runtime::kTopicCount>>::type;

class DdsEndpoint final : public runtime::Endpoint {
 public:
  DdsEndpoint(runtime::EndpointSpec spec, const DdsOptions& options) : Endpoint(std::move(spec)) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    const fs::path qos = options.qos_file.empty() ? default_qos_file() : options.qos_file;
    qos_file_ = qos;
    {
      // Profiles are process-wide; load the file once per process.
      static std::mutex m;
      static std::map<fs::path, bool> loaded;
      std::lock_guard lock(m);
      if (!loaded[qos] && factory->load_XML_profiles_file(qos.string()) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("cannot load the DDS QoS profile file '" + qos.string() + "'");
      }
      loaded[qos] = true;
    }
    fdds::DomainParticipantQos pqos;
    if (factory->get_participant_qos_from_profile(options.participant_profile, pqos) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("no participant profile '" + options.participant_profile + "' in " + qos.string());
    }
    pqos.name("dobcsim/" + spec_.name);
    if (!options.discovery_server.empty()) use_discovery_server(pqos, options.discovery_server);
    if (!options.peers.empty()) use_peers(pqos, options.peers);
    if (!options.pki_dir.empty()) add_security(pqos, security_files(options.pki_dir, options.identity));
    if (options.domain < 0 || options.domain > 232) throw std::runtime_error("DDS domain id must be in 0..232");
    participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(options.domain), pqos);
    if (participant_ == nullptr) {
      throw std::runtime_error("cannot create the DDS participant for " + spec_.name +
                               (options.pki_dir.empty() ? std::string()
                                                        : " (DDS Security as '" + options.identity + "' with " +
                                                              options.pki_dir.string() + ": a certificate, key or signed "
                                                              "document was refused; Fast DDS's log above says which)"));
    }
    // Everything of a run lives in its own partition: readers and writers of other runs never match.
    runtime::require_valid_run_id(options.run_id);
    fdds::PublisherQos pub_qos = fdds::PUBLISHER_QOS_DEFAULT;
    fdds::SubscriberQos sub_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    pub_qos.partition().push_back(run_partition(options.run_id).c_str());
    sub_qos.partition().push_back(run_partition(options.run_id).c_str());
    publisher_ = participant_->create_publisher(pub_qos);
    subscriber_ = participant_->create_subscriber(sub_qos);
    if (publisher_ == nullptr || subscriber_ == nullptr) throw std::runtime_error("cannot create a DDS publisher/subscriber");
    for (Topic t : spec_.writes) {
      if (!options.defer_data || is_control(t)) create_writer(t);
    }
    for (Topic t : spec_.reads) {
      if (!options.defer_data || is_control(t)) create_reader(t);
    }
  }

  void open_data() override {
    for (Topic t : spec_.writes) {
      if (writers_.count(t) == 0) create_writer(t);
    }
    for (Topic t : spec_.reads) {
      if (readers_.count(t) == 0) create_reader(t);
    }
  }

  ~DdsEndpoint() override {
    if (participant_ != nullptr) {
      participant_->delete_contained_entities();
      fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    }
  }

  void publish(const runtime::Message& message) override {
    const Topic t = runtime::topic_of(message);
    const auto it = writers_.find(t);
    if (it == writers_.end()) {
      throw std::logic_error(spec_.name + " publishes on " + std::string(runtime::topic_name(t)) + " without a writer");
    }
    runtime::require_finite(message);
    void* data = std::visit(
        [this](const auto& m) -> void* {
          auto& sample = std::get<static_cast<std::size_t>(runtime::topic_of_type<std::decay_t<decltype(m)>>())>(samples_);
          to_dds(m, sample);
          return &sample;
        },
        message);
    if (!it->second.writer->write(data)) {
      throw std::runtime_error("DDS write on " + std::string(runtime::topic_name(t)) + " failed");
    }
  }

  std::vector<runtime::EndpointMatch> matches() const override {
    std::vector<runtime::EndpointMatch> out;
    // An endpoint not created yet (deferred until admission) has matched nobody.
    for (Topic t : spec_.writes) {
      const auto it = writers_.find(t);
      out.push_back({t, true, it == writers_.end() ? 0 : it->second.listener->matched.load()});
    }
    for (Topic t : spec_.reads) {
      const auto it = readers_.find(t);
      out.push_back({t, false, it == readers_.end() ? 0 : it->second.listener->matched.load()});
    }
    return out;
  }

  void flush(Topic topic, std::chrono::milliseconds timeout) override {
    const auto it = writers_.find(topic);
    if (it == writers_.end()) return;
    const auto ms = timeout.count();
    const auto rc = it->second.writer->wait_for_acknowledgments(
        eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ms / 1000), static_cast<std::uint32_t>((ms % 1000) * 1000000)));
    if (rc != ReturnCode_t::RETCODE_OK) {  // said, so that a reader left waiting for these samples can be explained
      std::fprintf(stderr, "%s: %s: not every reader acknowledged the last samples within %lld ms\n", spec_.name.c_str(),
                   std::string(runtime::topic_name(topic)).c_str(), static_cast<long long>(ms));
    }
  }

  std::string identity() const override {
    fdds::InstanceHandle_t h;
    const auto& prefix = participant_->guid().guidPrefix;
    for (std::size_t i = 0; i < 12; ++i) h.value[i] = prefix.value[i];
    return participant_of(handle_id(h));
  }

  bool delivers_on_transport_threads() const override { return true; }

  void renew_writer(Topic t) override {
    const auto it = writers_.find(t);
    if (it == writers_.end()) return;
    if (publisher_->delete_datawriter(it->second.writer) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot delete the DDS writer for " + std::string(runtime::topic_name(t)) + " to renew it");
    }
    // Fast DDS calls no listener of a deleted writer; the old one is kept all the same, until the endpoint goes.
    retired_.push_back(std::move(it->second.listener));
    writers_.erase(it);
    create_writer(t);
  }

  void assert_liveliness(Topic topic) override {
    const auto it = writers_.find(topic);
    if (it != writers_.end()) it->second.writer->assert_liveliness();
  }
  // A quarter of the writer profile's MANUAL_BY_TOPIC lease: three assertions may be late before readers lose it.
  std::chrono::nanoseconds liveliness_period(Topic topic) const override {
    fdds::DataWriterQos qos;
    if (publisher_->get_datawriter_qos_from_profile(std::string(runtime::qos_profile(topic)), qos) != ReturnCode_t::RETCODE_OK ||
        qos.liveliness().kind != fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS || qos.liveliness().lease_duration == eprosima::fastrtps::c_TimeInfinite) {
      return std::chrono::nanoseconds{0};
    }
    const auto& lease = qos.liveliness().lease_duration;
    return std::chrono::nanoseconds{(static_cast<std::int64_t>(lease.seconds) * 1000000000 + lease.nanosec) / 4};
  }

 private:
  fdds::Topic* topic(Topic t) {
    if (const auto it = topics_.find(t); it != topics_.end()) return it->second;
    fdds::TypeSupport type = type_of(t);
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot register the type of " + std::string(runtime::topic_name(t)));
    }
    fdds::Topic* topic = participant_->create_topic(std::string(runtime::topic_name(t)), type.get_type_name(),
                                                    fdds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) throw std::runtime_error("cannot create topic " + std::string(runtime::topic_name(t)));
    topics_[t] = topic;
    return topic;
  }

  // The QoS profile of a topic is the registry's (runtime::qos_profile); a file without it is an error, never a
  // fallback to another profile.
  void create_writer(Topic t) {
    fdds::DataWriterQos qos;
    const std::string profile(runtime::qos_profile(t));
    if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("no data_writer profile '" + profile + "' (the QoS of " + std::string(runtime::topic_name(t)) +
                               ") in the QoS file " + qos_file_.string());
    }
    Writer w;
    w.listener = std::make_unique<WriterListener>();
    w.writer = publisher_->create_datawriter(topic(t), qos, w.listener.get(), fdds::StatusMask::publication_matched());
    if (w.writer == nullptr) throw std::runtime_error("cannot create the DDS writer for " + std::string(runtime::topic_name(t)));
    writers_[t] = std::move(w);
  }

  void create_reader(Topic t) {
    fdds::DataReaderQos qos;
    const std::string profile(runtime::qos_profile(t));
    if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("no data_reader profile '" + profile + "' (the QoS of " + std::string(runtime::topic_name(t)) +
                               ") in the QoS file " + qos_file_.string());
    }
    Reader r;
    const bool writes_too = std::find(spec_.writes.begin(), spec_.writes.end(), t) != spec_.writes.end();
    r.listener = make_reader_listener(t, &inbox_, writes_too);
    const auto mask = fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched()
                                                         << fdds::StatusMask::liveliness_changed();
    r.reader = subscriber_->create_datareader(topic(t), qos, r.listener.get(), mask);
    if (r.reader == nullptr) throw std::runtime_error("cannot create the DDS reader for " + std::string(runtime::topic_name(t)));
    readers_[t] = std::move(r);
  }

  fs::path qos_file_;  // the profiles' file, for errors

  struct Writer {
    fdds::DataWriter* writer = nullptr;
    std::unique_ptr<WriterListener> listener;
  };
  struct Reader {
    fdds::DataReader* reader = nullptr;
    std::unique_ptr<ReaderListener> listener;
  };
  // Listeners are declared before the participant's entities are deleted in the destructor body, and are
  // destroyed only after it (members are destroyed after the body runs).
  std::map<Topic, Writer> writers_;
  std::vector<std::unique_ptr<WriterListener>> retired_;  // the listeners of renewed writers (renew_writer)
  std::map<Topic, Reader> readers_;
  std::map<Topic, fdds::Topic*> topics_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  Samples samples_;
};
}  // namespace


ServerAddress parse_server_address(const std::string& address) {
  ServerAddress out;
  const auto colon = address.rfind(':');
  out.host = colon == std::string::npos ? "" : address.substr(0, colon);
  const std::string port = colon == std::string::npos ? "" : address.substr(colon + 1);
  const bool host_ok = is_ipv4(out.host) || (is_host_name(out.host) && out.host.find_first_not_of("0123456789.") != std::string::npos);
  const bool port_ok = !port.empty() && port.size() <= 5 && port.find_first_not_of("0123456789") == std::string::npos &&
                       std::stoi(port) >= 1 && std::stoi(port) <= 65535;
  if (!host_ok || !port_ok) {
    throw std::invalid_argument("discovery server '" + address + "': expected HOST:PORT with HOST an IPv4 address or a host " +
                                "name, e.g. 10.0.0.1:11811 or dobcsim-discovery:11811");
  }
  out.port = std::stoi(port);
  return out;
}

std::string resolve_ipv4(const std::string& host, std::chrono::milliseconds patience) {
  if (is_ipv4(host)) return host;
  const auto give_up = std::chrono::steady_clock::now() + patience;
  int rc = 0;
  for (;;) {
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* found = nullptr;
    rc = ::getaddrinfo(host.c_str(), nullptr, &hints, &found);
    if (rc == 0 && found != nullptr) {
      char text[INET_ADDRSTRLEN] = {};
      ::inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr, text, sizeof text);
      ::freeaddrinfo(found);
      return text;
    }
    if (std::chrono::steady_clock::now() >= give_up) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(250));  // a name service that is still starting (pods)
  }
  throw std::runtime_error("cannot resolve the host name '" + host + "' to an IPv4 address: " + ::gai_strerror(rc));
}

std::string run_partition(const std::string& run_id) { return "dobcsim/" + run_id; }

fs::path default_qos_file() {
  if (const char* env = std::getenv("DOBCSIM_QOS_FILE"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path rel = "config/dds/dobcsim_qos.xml";
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share/dobcsim" / rel;
    if (fs::exists(installed)) return installed;
  }
  // A user's component installed elsewhere finds the QoS file of the dobcsim it was built against.
  const fs::path prefix = fs::path(DOBCSIM_INSTALL_SHARE_DIR) / rel;
  if (fs::exists(prefix)) return prefix;
  const fs::path source = fs::path(DOBCSIM_SOURCE_SHARE_DIR) / rel;
  if (fs::exists(source)) return source;
  throw std::runtime_error("cannot find " + rel.string() + " (set DOBCSIM_QOS_FILE or pass --qos)");
}

std::unique_ptr<runtime::Endpoint> make_dds_endpoint(runtime::EndpointSpec spec, const DdsOptions& options) {
  return std::make_unique<DdsEndpoint>(std::move(spec), options);
}

}  // namespace dobcsim::dds
