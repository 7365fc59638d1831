// The run's PKI made with openssl (orchestrator/make_pki.h).
#include "dobcsim/orchestrator/make_pki.h"

#include "dobcsim/dds/dds_endpoint.h"
#include "dobcsim/orchestrator/spawn.h"
#include "dobcsim/record/atomic_file.h"

#include <sys/stat.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace dobcsim::dds {
namespace fs = std::filesystem;

void make_pki(const fs::path& dir, const PkiSpec& spec) {
  if (fs::exists(dir / "ca.cert.pem")) throw std::runtime_error("the folder " + dir.string() + " already holds a PKI (ca.cert.pem)");
  fs::create_directories(dir);
  const fs::path log = dir / "openssl.log";
  const std::string openssl = "openssl";  // on $PATH (runtime::spawn)
  const fs::path ca_key = dir / "ca.key.pem", ca_cert = dir / "ca.cert.pem";
  auto run = [&](std::vector<std::string> args, const std::string& what) {
    args.insert(args.begin(), openssl);
    const int status = runtime::spawn_and_wait(args, dir / "openssl.step.log");
    std::error_code ec;
    {  // append the step's output to the folder's log
      std::ifstream step(dir / "openssl.step.log");
      std::ofstream all(log, std::ios::app);
      all << "$ openssl";
      for (std::size_t i = 1; i < args.size(); ++i) all << ' ' << args[i];
      all << '\n' << step.rdbuf() << '\n';
    }
    fs::remove(dir / "openssl.step.log", ec);
    if (status != 0) {
      throw std::runtime_error("could not make the run's PKI: openssl " + what + " " + runtime::describe_wait_status(status) +
                               " (see " + log.string() + ")");
    }
  };
  auto new_key = [&](const fs::path& key) {
    run({"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-out", key.string()}, "genpkey");
    ::chmod(key.c_str(), 0600);
  };
  auto sign = [&](const fs::path& xml, const fs::path& p7s) {
    run({"smime", "-sign", "-text", "-in", xml.string(), "-out", p7s.string(), "-signer", ca_cert.string(), "-inkey",
         ca_key.string()},
        "smime -sign " + xml.filename().string());
  };
  new_key(ca_key);
  run({"req", "-new", "-x509", "-sha256", "-days", "3650", "-key", ca_key.string(), "-out", ca_cert.string(), "-subj",
       "/O=dobcsim/CN=dobcsim CA of run " + spec.run_id},
      "req (the CA)");
  record::write_file_atomic(dir / "governance.xml", governance_xml(spec.protection));
  sign(dir / "governance.xml", dir / "governance.p7s");
  const std::string partition = run_partition(spec.run_id);
  int serial = 1;
  for (const auto& m : spec.members) {
    const fs::path d = dir / m.identity;
    fs::create_directories(d);
    new_key(d / "key.pem");
    run({"req", "-new", "-sha256", "-key", (d / "key.pem").string(), "-out", (d / "request.csr").string(), "-subj",
         "/O=dobcsim/CN=" + m.identity},
        "req (" + m.identity + ")");
    run({"x509", "-req", "-sha256", "-days", "3650", "-in", (d / "request.csr").string(), "-CA", ca_cert.string(), "-CAkey",
         ca_key.string(), "-set_serial", std::to_string(serial++), "-out", (d / "cert.pem").string()},
        "x509 -req (" + m.identity + ")");
    fs::remove(d / "request.csr");
    record::write_file_atomic(d / "permissions.xml", permissions_xml(m, spec.domain, partition));
    sign(d / "permissions.xml", d / "permissions.p7s");
  }
  fs::remove(ca_key);  // nothing can be signed for this run any more
}

PkiGrant read_grant(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();  // S/MIME with the signed XML in clear text (smime -sign -text)
  // The text between the first `open` after `from` and the `close` after it; npos: none.
  auto between = [&](const std::string& open, const std::string& close, std::size_t from) -> std::pair<std::string, std::size_t> {
    const auto a = s.find(open, from);
    if (a == std::string::npos) return {{}, std::string::npos};
    const auto b = s.find(close, a + open.size());
    if (b == std::string::npos) return {{}, std::string::npos};
    return {s.substr(a + open.size(), b - a - open.size()), b};
  };
  const auto domains = between("<domains>", "</domains>", 0);
  const auto id = between("<id>", "</id>", domains.second == std::string::npos ? 0 : s.find("<domains>"));
  const auto partition = between("<partition>", "</partition>", 0);
  const std::string prefix = run_partition("");
  PkiGrant g;
  try {
    if (domains.second != std::string::npos && id.second != std::string::npos) g.domain = std::stoi(id.first);
  } catch (const std::exception&) {
    g.domain = -1;
  }
  if (g.domain < 0 || partition.second == std::string::npos || partition.first.rfind(prefix, 0) != 0) {
    throw std::runtime_error(file.string() + " holds no dobcsim grant (expected <domains><id>N</id></domains> and <partition>" +
                             prefix + "RUN-ID</partition>)");
  }
  g.run_id = partition.first.substr(prefix.size());
  return g;
}

namespace {
// The text between <tag> and </tag> in `xml`, or "" if there is none.
std::string element(const std::string& xml, const std::string& tag) {
  const auto open = xml.find("<" + tag + ">");
  if (open == std::string::npos) return "";
  const auto from = open + tag.size() + 2;
  const auto close = xml.find("</" + tag + ">", from);
  return close == std::string::npos ? "" : xml.substr(from, close - from);
}

// The governance's protection level must be the scenario's: run.json and the docs say what the run was protected by.
void check_protection(const fs::path& dir, const PkiSpec& spec, const std::string& head) {
  std::ifstream in(dir / "governance.p7s", std::ios::binary);
  if (!in) throw std::invalid_argument(head + "no governance.p7s; expected a PKI made by dobcsim-pki or dobcsim-run --secure");
  std::stringstream text;
  text << in.rdbuf();
  const std::string xml = text.str();  // S/MIME with -text: the signed document is in the clear
  const std::string metadata = element(xml, "metadata_protection_kind"), data = element(xml, "data_protection_kind");
  std::string level;
  for (auto p : {config::Protection::Encrypt, config::Protection::Payload, config::Protection::Sign}) {
    const std::string want = governance_xml(p);
    if (element(want, "metadata_protection_kind") == metadata && element(want, "data_protection_kind") == data) {
      level = config::to_string(p);
    }
  }
  if (level == config::to_string(spec.protection)) return;
  throw std::invalid_argument(
      head + "its governance protects " +
      (level.empty() ? "in a way dobcsim does not write" : "at level '" + level + "'") + " (metadata_protection_kind " +
      (metadata.empty() ? "absent" : metadata) + ", data_protection_kind " + (data.empty() ? "absent" : data) +
      "), and the scenario's run.protection is '" + config::to_string(spec.protection) +
      "'; expected a PKI made for this scenario (dobcsim-pki SCENARIO ...)" +
      (level.empty() ? std::string() : ", or run.protection: " + level));
}
}  // namespace

void check_pki(const fs::path& dir, const PkiSpec& spec) {
  const std::string head = "--pki " + dir.string() + ": ";
  const std::string run = (spec.run_id.empty() ? std::string("a new run id (no --run-id or $DOBCSIM_RUN_ID given)")
                                               : "run id '" + spec.run_id + "'") +
                          " on domain " + std::to_string(spec.domain);
  for (const auto& m : spec.members) {
    SecurityFiles files;
    try {
      files = security_files(dir, m.identity);
    } catch (const std::exception& e) {
      throw std::invalid_argument(head + e.what());
    }
    PkiGrant g;
    try {
      g = read_grant(files.permissions);
    } catch (const std::exception& e) {
      throw std::invalid_argument(head + e.what() + "; expected a PKI made by dobcsim-pki or dobcsim-run --secure");
    }
    if (g.domain == spec.domain && g.run_id == spec.run_id) continue;
    const std::string made = "run id '" + g.run_id + "' on domain " + std::to_string(g.domain);
    throw std::invalid_argument(head + "this PKI was made for " + made + " (" + (fs::path(m.identity) / "permissions.p7s").string() +
                                " grants partition " + run_partition(g.run_id) + " on domain " + std::to_string(g.domain) +
                                "), and this run is " + run + "; expected a PKI made for this run (dobcsim-pki SCENARIO" +
                                (spec.run_id.empty() ? std::string(" --run-id ID") : " --run-id " + spec.run_id) + " --domain " +
                                std::to_string(spec.domain) + " --out DIR), or run with --run-id " + g.run_id + " --domain " +
                                std::to_string(g.domain));
  }
  check_protection(dir, spec, head);
}

}  // namespace dobcsim::dds
