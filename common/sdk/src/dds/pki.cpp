#include "dobcsim/dds/pki.h"

#include "dobcsim/dds/dds_endpoint.h"
#include "dobcsim/record/atomic_file.h"
#include "dobcsim/runtime/wiring.h"
#include "dobcsim/services/service_factory.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dobcsim::dds {
namespace fs = std::filesystem;

std::string identity_of(runtime::Role role, const std::string& name) {
  if (role == runtime::Role::Observer || role == runtime::Role::Controller) return std::string(runtime::role_name(role)) + "." + name;
  return std::string(runtime::role_name(role));
}

namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// The subject as the permissions name it (RFC 2253 order, the reverse of the -subj given to openssl).
std::string subject_of(const std::string& identity) { return "CN=" + identity + ",O=dobcsim"; }

std::string topics_block(const char* tag, const std::vector<runtime::Topic>& topics, const std::string& partition) {
  if (topics.empty()) return {};
  std::ostringstream o;
  o << "        <" << tag << ">\n          <topics>\n";
  for (const auto t : topics) o << "            <topic>" << runtime::topic_name(t) << "</topic>\n";
  o << "          </topics>\n          <partitions><partition>" << xml_escape(partition) << "</partition></partitions>\n";
  o << "        </" << tag << ">\n";
  return o.str();
}

}  // namespace

PkiSpec pki_spec_for(const config::Scenario& scenario, int domain, const std::string& run_id) {
  PkiSpec spec{domain, run_id, {}, scenario.run.protection};
  auto add = [&](runtime::Role role, const runtime::EndpointSpec& e) {
    spec.members.push_back({identity_of(role, e.name), e.writes, e.reads});
  };
  add(runtime::Role::Runner, runtime::endpoint_spec(runtime::Role::Runner, "runner"));
  for (const auto& c : services::plan_components(scenario)) add(c.role, c.endpoint());
  return spec;
}

std::string governance_xml(config::Protection protection) {
  using config::Protection;
  const char* outer = protection == Protection::Sign ? "SIGN" : "ENCRYPT";  // discovery, liveliness
  const char* metadata = protection == Protection::Encrypt ? "ENCRYPT" : protection == Protection::Payload ? "NONE" : "SIGN";
  // sign: the payload is authenticated as part of its DATA submessage (metadata SIGN covers the whole submessage);
  // Fast DDS 2.9.1 cannot decode a payload protected by SIGN itself ("Error decoding encoded payload").
  const char* data = protection == Protection::Sign ? "NONE" : "ENCRYPT";
  const char* what = protection == Protection::Encrypt
                         ? "discovery, liveliness, submessage metadata and payloads are encrypted (AES-GCM)"
                     : protection == Protection::Payload
                         ? "discovery, liveliness and payloads are encrypted (AES-GCM); the reliability submessages "
                           "(heartbeats, acknowledgements, gaps) are neither encrypted nor authenticated"
                         : "discovery, liveliness, submessages and payloads are authenticated (AES-GMAC), not encrypted";
  std::ostringstream o;
  o << R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- dobcsim governance, protection level )" << config::to_string(protection) << R"(: only authenticated participants
     holding a grant join; every topic is read- and write-access controlled; )" << what << R"(. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>)" << outer << R"(</discovery_protection_kind>
      <liveliness_protection_kind>)" << outer << R"(</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>)" << metadata << R"(</metadata_protection_kind>
          <data_protection_kind>)" << data << R"(</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
  return o.str();
}

std::string permissions_xml(const PkiMember& member, int domain, const std::string& partition) {
  std::ostringstream o;
  o << R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name=")"
    << xml_escape(member.identity) << R"(">
      <subject_name>)"
    << xml_escape(subject_of(member.identity)) << R"(</subject_name>
      <validity><not_before>2000-01-01T00:00:00</not_before><not_after>2100-01-01T00:00:00</not_after></validity>
      <allow_rule>
        <domains><id>)"
    << domain << "</id></domains>\n"
    << topics_block("publish", member.publishes, partition) << topics_block("subscribe", member.subscribes, partition)
    << R"(      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
  return o.str();
}

std::vector<std::pair<std::string, std::string>> security_properties(const SecurityFiles& f) {
  auto url = [](const fs::path& p) { return "file://" + fs::absolute(p).string(); };
  return {{"dds.sec.auth.plugin", "builtin.PKI-DH"},
          {"dds.sec.auth.builtin.PKI-DH.identity_ca", url(f.ca)},
          {"dds.sec.auth.builtin.PKI-DH.identity_certificate", url(f.certificate)},
          {"dds.sec.auth.builtin.PKI-DH.private_key", url(f.private_key)},
          {"dds.sec.access.plugin", "builtin.Access-Permissions"},
          {"dds.sec.access.builtin.Access-Permissions.permissions_ca", url(f.ca)},
          {"dds.sec.access.builtin.Access-Permissions.governance", url(f.governance)},
          {"dds.sec.access.builtin.Access-Permissions.permissions", url(f.permissions)},
          {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"}};
}

SecurityFiles security_files(const fs::path& dir, const std::string& identity) {
  SecurityFiles f{dir / "ca.cert.pem", dir / identity / "cert.pem", dir / identity / "key.pem", dir / "governance.p7s",
                  dir / identity / "permissions.p7s"};
  if (!fs::is_directory(dir / identity) && fs::is_directory(dir)) {
    std::string have;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.is_directory()) have += (have.empty() ? "" : ", ") + e.path().filename().string();
    }
    throw std::runtime_error("the PKI " + dir.string() + " has no identity '" + identity + "' (it has: " + have +
                             "); make it for this scenario (dobcsim-pki) or start the component under a name it has");
  }
  for (const auto& p : {f.ca, f.certificate, f.private_key, f.governance, f.permissions}) {
    if (!fs::is_regular_file(p)) throw std::runtime_error("DDS Security: missing " + p.string() + " (make the PKI with dobcsim-pki or dobcsim-run --secure)");
  }
  return f;
}

}  // namespace dobcsim::dds
