#pragma once
// DDS Security for a run (docs/security.md): a public-key infrastructure made with OpenSSL, and the files each
// participant loads into Fast DDS's builtin plugins (authentication PKI-DH, access control with signed governance
// and permissions, AES-GCM-GMAC encryption).
//
// Layout of a PKI folder (make_pki):
//   ca.cert.pem                 the CA certificate: identity CA and permissions CA in one (ECDSA P-256)
//   governance.xml, .p7s        the domain rules, signed by the CA: no unauthenticated participant, read and write
//                               access control on every topic, discovery, liveliness, metadata and data encrypted
//   <identity>/cert.pem         the member's certificate, subject "CN=<identity>,O=dobcsim", signed by the CA
//   <identity>/key.pem          its private key (mode 0600)
//   <identity>/permissions.xml, .p7s   its grant, signed by the CA: publish exactly the topics its role writes and
//                               subscribe exactly the topics it reads (runtime::endpoint_spec), on the run's domain
//                               and partition only; everything else denied
// The CA's private key is deleted once every member's files are signed: no identity can be added to the run.
//
// Identities: "plant", "disturbance", "runner", "observer.<name>", "controller.<name>".
// This header includes no Fast DDS header.
#include "dobcsim/config/scenario.h"
#include "dobcsim/runtime/messages.h"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace dobcsim::dds {

/// The security identity (certificate common name) of a component.
std::string identity_of(runtime::Role role, const std::string& name);

/// One participant of a run as the access control sees it: what it may publish and subscribe to.
struct PkiMember {
  std::string identity;
  std::vector<runtime::Topic> publishes;
  std::vector<runtime::Topic> subscribes;
};

/// What a PKI is for: the run's DDS domain and partition (run_partition(run_id)), and its members.
struct PkiSpec {
  int domain = 0;
  std::string run_id;
  std::vector<PkiMember> members;
  config::Protection protection = config::Protection::Encrypt;  ///< the scenario's run.protection: the governance's kinds
};

/// The PKI of a scenario's run: the runner and every component the scenario names (standbys, timeline and manual
/// controllers included), each with its role's topics.
PkiSpec pki_spec_for(const config::Scenario& scenario, int domain, const std::string& run_id);

/// The governance document (unsigned XML) of a protection level (run.protection, docs/security.md):
///   level     discovery, liveliness   submessages (metadata)   payloads (data)
///   encrypt   ENCRYPT                 ENCRYPT                  ENCRYPT
///   payload   ENCRYPT                 NONE                     ENCRYPT
///   sign      SIGN                    SIGN                     NONE (signed within its DATA submessage)
/// Every level refuses unauthenticated participants and controls join, read and write access on every topic.
std::string governance_xml(config::Protection protection = config::Protection::Encrypt);
/// The permissions document of one member (unsigned XML): one grant, default DENY.
std::string permissions_xml(const PkiMember& member, int domain, const std::string& partition);

// make_pki (orchestrator/make_pki.h) makes this layout; a component only reads its files (security_files).

/// The files one participant gives Fast DDS.
struct SecurityFiles {
  std::filesystem::path ca;           ///< identity CA and permissions CA
  std::filesystem::path certificate;
  std::filesystem::path private_key;
  std::filesystem::path governance;   ///< signed
  std::filesystem::path permissions;  ///< signed
};

/// The DomainParticipantQos properties that turn the builtin plugins on with `files` (name, value; file:// URLs).
std::vector<std::pair<std::string, std::string>> security_properties(const SecurityFiles& files);

/// The files of `identity` in the PKI folder `dir`. Throws std::runtime_error naming the first missing file
/// (and, for a missing member folder, the identities the folder has).
SecurityFiles security_files(const std::filesystem::path& dir, const std::string& identity);

}  // namespace dobcsim::dds
