// DDS Security (docs/security.md): the PKI a secure run makes, and a secure run with outsiders and insiders trying
// to read and write. Each test has its own domain ids (156, 157, 172, 173, 196, 198, 213, 215, and 205-208 for the runs
// beside stress-ng).
#include "../runtime/test_support.h"
#include "dobcsim/dds/pki.h"
#include "process_test.h"

#include "dobcsim/util/exit_codes.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <map>
#include <memory>
#include <thread>

namespace dobcsim {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using runtime::Role;
using runtime::Topic;

const std::string kBin = DOBCSIM_BIN_DIR;

class Security : public testing::ProcessTest {
 protected:
  Security() : ProcessTest("security") {}
};

bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

TEST(Pki, EachRoleIsGrantedExactlyTheTopicsItsEndpointUses) {
  const auto s = config::load_scenario(testing::a4d("dobc.yaml"));
  const auto spec = dds::pki_spec_for(s, 7, "lab-1");
  std::map<std::string, dds::PkiMember> by;
  for (const auto& m : spec.members) by[m.identity] = m;
  ASSERT_EQ(by.count("runner"), 1u);
  ASSERT_EQ(by.count("plant"), 1u);
  ASSERT_EQ(by.count("controller.dobc"), 1u);
  ASSERT_EQ(by.count("observer.dob"), 1u);
  // Only controllers publish control, only the plant publishes its output, only the runner run commands.
  for (const auto& [id, member] : by) {
    const auto& m = member;  // a lambda may not capture a structured binding before C++20 (clang 14)
    auto publishes = [&](Topic t) { return std::find(m.publishes.begin(), m.publishes.end(), t) != m.publishes.end(); };
    EXPECT_EQ(publishes(Topic::Control), id.rfind("controller.", 0) == 0) << id;
    EXPECT_EQ(publishes(Topic::PlantOutput), id == "plant") << id;
    EXPECT_EQ(publishes(Topic::RunCommand), id == "runner") << id;
  }
  const auto xml = dds::permissions_xml(by["observer.dob"], 7, "dobcsim/lab-1");
  EXPECT_TRUE(has(xml, "<subject_name>CN=observer.dob,O=dobcsim</subject_name>")) << xml;
  EXPECT_TRUE(has(xml, "<domains><id>7</id></domains>")) << xml;
  EXPECT_TRUE(has(xml, "<partition>dobcsim/lab-1</partition>")) << xml;
  EXPECT_TRUE(has(xml, "<default>DENY</default>")) << xml;
  const auto pub = xml.substr(xml.find("<publish>"), xml.find("</publish>") - xml.find("<publish>"));
  EXPECT_TRUE(has(pub, "<topic>dobcsim/estimate</topic>")) << pub;
  EXPECT_FALSE(has(pub, "dobcsim/control")) << pub;
}

// Each protection level (run.protection) writes its governance: the kinds of docs/security.md's table, with
// authentication and access control on at every level.
TEST(Pki, EachProtectionLevelWritesItsGovernance) {
  using config::Protection;
  const std::map<Protection, std::vector<std::string>> kinds = {
      {Protection::Encrypt, {"ENCRYPT", "ENCRYPT", "ENCRYPT", "ENCRYPT"}},
      {Protection::Payload, {"ENCRYPT", "ENCRYPT", "NONE", "ENCRYPT"}},
      {Protection::Sign, {"SIGN", "SIGN", "SIGN", "NONE"}}};  // the payload signed within its DATA submessage
  for (const auto& [level, k] : kinds) {
    const auto xml = dds::governance_xml(level);
    const auto tag = [&](const std::string& t, const std::string& v) { return "<" + t + ">" + v + "</" + t + ">"; };
    EXPECT_TRUE(has(xml, tag("discovery_protection_kind", k[0]))) << xml;
    EXPECT_TRUE(has(xml, tag("liveliness_protection_kind", k[1]))) << xml;
    EXPECT_TRUE(has(xml, tag("metadata_protection_kind", k[2]))) << xml;
    EXPECT_TRUE(has(xml, tag("data_protection_kind", k[3]))) << xml;
    for (const char* on : {"enable_join_access_control", "enable_read_access_control", "enable_write_access_control"}) {
      EXPECT_TRUE(has(xml, tag(on, "true"))) << on << ": " << xml;
    }
    EXPECT_TRUE(has(xml, tag("allow_unauthenticated_participants", "false"))) << xml;
    EXPECT_TRUE(has(xml, "protection level " + config::to_string(level))) << xml;
  }
  EXPECT_EQ(dds::governance_xml(), dds::governance_xml(Protection::Encrypt));
}

TEST_F(Security, APkiHasVerifiableCertificatesAndSignedGrantsAndNoCaKey) {
  const auto pki = dir_ / "pki";
  const auto made = testing::run({kBin + "/dobcsim-pki", testing::a4d("dobc.yaml"), "--run-id", "lab-1", "--domain", "7", "--out",
                                  pki.string()},
                                 dir_ / "pki.log");
  ASSERT_EQ(made.exit_code, 0) << made.output;
  EXPECT_FALSE(fs::exists(pki / "ca.key.pem")) << "the CA key must be gone once everything is signed";
  EXPECT_EQ(fs::status(pki / "plant/key.pem").permissions() & (fs::perms::group_all | fs::perms::others_all), fs::perms::none);
  const std::string ca = (pki / "ca.cert.pem").string();
  for (const char* id : {"runner", "plant", "disturbance", "observer.dob", "controller.dobc"}) {
    const auto verify = testing::run({"/usr/bin/openssl", "verify", "-CAfile", ca, (pki / id / "cert.pem").string()}, dir_ / "v.log");
    EXPECT_EQ(verify.exit_code, 0) << id << ": " << verify.output;
    const auto signed_by_ca = testing::run({"/usr/bin/openssl", "smime", "-verify", "-in", (pki / id / "permissions.p7s").string(),
                                            "-CAfile", ca, "-out", "/dev/null"},
                                           dir_ / "s.log");
    EXPECT_EQ(signed_by_ca.exit_code, 0) << id << ": " << signed_by_ca.output;
  }
  // A second PKI into the same folder is refused: it would mix two CAs.
  const auto again = testing::run({kBin + "/dobcsim-pki", testing::a4d("dobc.yaml"), "--run-id", "lab-1", "--out", pki.string()},
                                  dir_ / "again.log");
  EXPECT_EQ(again.exit_code, 3) << again.output;
  EXPECT_TRUE(has(again.output, "already holds a PKI")) << again.output;
}

// A PKI made ahead (dobcsim-pki) for another run id, another domain or another scenario, or with a file missing, is
// refused before anything starts (exit 2), naming the folder, what the PKI was made for and what this run is.
TEST_F(Security, APkiMadeForAnotherRunIsRefusedBeforeAnythingStarts) {
  const auto pki = dir_ / "lab-pki";
  ASSERT_EQ(testing::run({kBin + "/dobcsim-pki", testing::a4d("dobc.yaml"), "--run-id", "lab-1", "--domain", "173", "--out",
                          pki.string()},
                         dir_ / "pki.log").exit_code,
            0);
  const auto s = scenario("dobc.yaml", 1.0);
  auto refused = [&](std::vector<std::string> extra, const std::string& name) {
    std::vector<std::string> args = {kBin + "/dobcsim-run", s, "--out", (dir_ / name).string(), "--no-plots", "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = testing::run(args, dir_ / (name + ".log"));
    EXPECT_EQ(r.exit_code, kExitBadInput) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / name)) << "nothing may start: " << r.output;
    return r.output;
  };
  const std::string head = "dobcsim-run: --pki " + pki.string() + ": ";
  const std::string made = head + "this PKI was made for run id 'lab-1' on domain 173 (runner/permissions.p7s grants partition "
                                  "dobcsim/lab-1 on domain 173), and this run is ";
  auto out = refused({"--pki", pki.string(), "--run-id", "lab-2", "--domain", "173"}, "run-id");
  EXPECT_TRUE(has(out, made + "run id 'lab-2' on domain 173; expected a PKI made for this run (dobcsim-pki SCENARIO --run-id "
                              "lab-2 --domain 173 --out DIR), or run with --run-id lab-1 --domain 173")) << out;
  out = refused({"--pki", pki.string(), "--run-id", "lab-1", "--domain", "0"}, "domain");
  EXPECT_TRUE(has(out, made + "run id 'lab-1' on domain 0;")) << out;
  out = refused({"--pki", pki.string(), "--domain", "173"}, "no-id");
  EXPECT_TRUE(has(out, made + "a new run id (no --run-id or $DOBCSIM_RUN_ID given) on domain 173;")) << out;
  out = refused({"--pki", pki.string(), "--run-id", "lab-2", "--domain", "173", "--check"}, "check");
  EXPECT_TRUE(has(out, made + "run id 'lab-2'")) << "--check checks it too: " << out;
  // A PKI with a file gone, or without a member of this scenario (made for another), is refused naming what is missing.
  fs::rename(pki / "plant/key.pem", dir_ / "plant-key.pem");
  out = refused({"--pki", pki.string(), "--run-id", "lab-1", "--domain", "173"}, "key");
  EXPECT_TRUE(has(out, head + "DDS Security: missing " + (pki / "plant/key.pem").string())) << out;
  fs::rename(dir_ / "plant-key.pem", pki / "plant/key.pem");
  fs::remove_all(pki / "controller.dobc");
  out = refused({"--pki", pki.string(), "--run-id", "lab-1", "--domain", "173"}, "member");
  EXPECT_TRUE(has(out, head + "the PKI " + pki.string() + " has no identity 'controller.dobc'")) << out;
}

// Every protection level gives the plain run's bytes, and run.json says which level protected the run. A lab's PKI
// whose governance is of another level than the scenario's is refused before anything starts.
TEST_F(Security, EachProtectionLevelGivesThePlainBytesAndALabPkiOfAnotherLevelIsRefused) {
  const auto plain_s = scenario("dobc.yaml", 3.0);
  const auto plain = testing::run({kBin + "/dobcsim-run", plain_s, "--out", (dir_ / "plain").string(), "--domain", "196",
                                   "--no-plots", "-q"},
                                  dir_ / "plain.log");
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  const auto plain_rec = testing::read_file(dir_ / "plain/recording.csv");
  const std::map<std::string, std::string> domain = {{"payload", "198"}, {"sign", "213"}};
  for (const auto& [level, d] : domain) {
    const auto s = write("s-" + level + ".yaml", "include: " + plain_s + "\nrun: {protection: " + level + "}\n");
    const auto r = testing::run({kBin + "/dobcsim-run", s, "--out", (dir_ / level).string(), "--domain", d, "--secure",
                                 "--no-plots", "-q"},
                                dir_ / (level + ".log"));
    ASSERT_EQ(r.exit_code, 0) << level << ": " << r.output;
    EXPECT_EQ(testing::read_file(dir_ / level / "recording.csv"), plain_rec) << level;
    const auto j = nlohmann::json::parse(testing::read_file(dir_ / level / "run.json"));
    EXPECT_EQ(j["security"]["protection"], level) << j.dump(1);
    EXPECT_EQ(testing::read_file(dir_ / level / "pki/governance.xml"), dds::governance_xml(level == "sign" ? config::Protection::Sign
                                                                                                          : config::Protection::Payload));
  }
  // A lab's PKI made for the payload level, given to a run of the default (encrypt) level.
  const auto pki = dir_ / "lab-pki";
  const auto payload_s = dir_ / "s-payload.yaml";
  ASSERT_EQ(testing::run({kBin + "/dobcsim-pki", payload_s.string(), "--run-id", "lab", "--domain", "215", "--out", pki.string()},
                         dir_ / "pki.log").exit_code,
            0);
  const auto r = testing::run({kBin + "/dobcsim-run", plain_s, "--out", (dir_ / "refused").string(), "--pki", pki.string(),
                               "--run-id", "lab", "--domain", "215", "--no-plots", "-q"},
                              dir_ / "refused.log");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "refused")) << r.output;
  EXPECT_TRUE(has(r.output, "--pki " + pki.string() + ": its governance protects at level 'payload' (metadata_protection_kind "
                                                      "NONE, data_protection_kind ENCRYPT), and the scenario's run.protection "
                                                      "is 'encrypt'; expected a PKI made for this scenario (dobcsim-pki "
                                                      "SCENARIO ...), or run.protection: payload"))
      << r.output;
}

// A component whose certificate is refused (here the plant's, from another CA) stops while starting: the verdict names
// it and quotes the first error line of its log (runtime::error_line).
TEST_F(Security, AComponentWhoseCertificateIsRefusedIsNamedWithTheErrorLineOfItsLog) {
  const auto pki = dir_ / "pki", other = dir_ / "other";
  for (const auto& [dir, id] : {std::pair{pki, "swap"}, std::pair{other, "swap"}}) {
    ASSERT_EQ(testing::run({kBin + "/dobcsim-pki", testing::a4d("dobc.yaml"), "--run-id", id, "--domain", "172", "--out",
                            dir.string()},
                           dir_ / "pki.log").exit_code,
              0);
  }
  fs::copy_file(other / "plant/cert.pem", pki / "plant/cert.pem", fs::copy_options::overwrite_existing);
  const auto r = testing::run({kBin + "/dobcsim-run", scenario("dobc.yaml", 1.0), "--out", (dir_ / "out").string(), "--pki",
                               pki.string(), "--run-id", "swap", "--domain", "172", "--no-plots", "-q"},
                              dir_ / "run.log");
  EXPECT_EQ(r.exit_code, kExitFailed) << r.output;
  const std::string says = "exited with code 1; its log says: \"";
  const auto at = r.output.find("FAILED: plant (pid ");
  ASSERT_NE(at, std::string::npos) << r.output;
  const auto from = r.output.find(says, at);
  ASSERT_NE(from, std::string::npos) << r.output;
  const auto to = r.output.find("\" (" + (dir_ / "out/logs/plant.log").string() + ")", from);
  ASSERT_NE(to, std::string::npos) << r.output;
  const std::string quoted = r.output.substr(from + says.size(), to - from - says.size());
  EXPECT_TRUE(has(quoted, "rror") || quoted.rfind("dobcsim-plant: ", 0) == 0) << quoted;
  EXPECT_TRUE(has(testing::read_file(dir_ / "out/logs/plant.log"), quoted)) << quoted;
}

TEST_F(Security, ASecureRunGivesThePlainBytesAndOnlyItsMembersReadOrWrite) {
  const auto s = scenario("dobc.yaml", 20.0);
  const auto plain = testing::run({kBin + "/dobcsim-run", s, "--out", (dir_ / "plain").string(), "--domain", "156", "--no-plots", "-q"},
                                  dir_ / "plain.log");
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  // A certificate of the right name from another CA (another lab's PKI for the same run).
  const auto other = dir_ / "other-pki";
  ASSERT_EQ(testing::run({kBin + "/dobcsim-pki", s, "--run-id", "sec", "--domain", "157", "--out", other.string()}, dir_ / "o.log").exit_code, 0);

  testing::Child runner({kBin + "/dobcsim-run", s, "--out", (dir_ / "secure").string(), "--domain", "157", "--run-id", "sec",
                         "--secure", "--no-plots", "-q"},
                        dir_ / "secure.log");
  const auto pki = dir_ / "secure/pki";
  for (int i = 0; i < 200 && !fs::exists(pki / "plant/permissions.p7s"); ++i) std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(fs::exists(pki / "plant/permissions.p7s")) << testing::read_file(dir_ / "secure.log");
  std::this_thread::sleep_for(1500ms);  // the components are up and authenticated
  const std::vector<std::string> run = {"--domain", "157", "--run-id", "sec"};
  // All at once, while the run goes on (each tries for 5 s):
  //   r1, w1   outsiders without a certificate: nothing to read, nobody to write to;
  //   w2       a controller's certificate from another CA: not authenticated either;
  //   w3, r2   insiders with valid certificates beyond their grants: the observer may not command, the disturbance
  //            may not read y;
  //   r3       the same grant works for whom it is made: the observer's certificate reads y (the checks can fail).
  const std::map<std::string, std::vector<std::string>> tries = {
      {"r1", {"--kind", "read-output"}},
      {"w1", {"--kind", "control"}},
      {"w2", {"--kind", "control", "--pki", other.string(), "--identity", "controller.dobc"}},
      {"w3", {"--kind", "control", "--pki", pki.string(), "--identity", "observer.dob"}},
      {"r2", {"--kind", "read-output", "--pki", pki.string(), "--identity", "disturbance"}},
      {"r3", {"--kind", "read-output", "--pki", pki.string(), "--identity", "observer.dob"}}};
  std::map<std::string, std::unique_ptr<testing::Child>> rogues;
  for (const auto& [name, extra] : tries) {
    std::vector<std::string> args = {kBin + "/dobcsim-rogue", "--qos", testing::source_dir() + "/config/dds/dobcsim_qos.xml"};
    args.insert(args.end(), run.begin(), run.end());
    args.insert(args.end(), extra.begin(), extra.end());
    rogues[name] = std::make_unique<testing::Child>(args, dir_ / (name + ".log"));
  }
  std::map<std::string, std::pair<int, std::string>> got;
  for (auto& [name, child] : rogues) {
    const int code = child->wait(60s);
    got[name] = {code, testing::read_file(dir_ / (name + ".log"))};
  }
  EXPECT_EQ(got["r1"].first, 0) << got["r1"].second;
  EXPECT_TRUE(has(got["r1"].second, "samples read: 0\n") && has(got["r1"].second, "matched writers: 0\n")) << got["r1"].second;
  EXPECT_TRUE(has(got["w1"].second, "matched readers: 0\n")) << got["w1"].second;
  EXPECT_TRUE(has(got["w2"].second, "matched readers: 0\n")) << got["w2"].second;
  EXPECT_EQ(got["w3"].first, 4) << got["w3"].second;
  EXPECT_TRUE(has(got["w3"].second, "refused by access control")) << got["w3"].second;
  EXPECT_EQ(got["r2"].first, 4) << got["r2"].second;
  EXPECT_EQ(got["r3"].first, 0) << got["r3"].second;
  EXPECT_FALSE(has(got["r3"].second, "samples read: 0\n")) << got["r3"].second;
  EXPECT_FALSE(has(got["r3"].second, "matched writers: 0\n")) << got["r3"].second;

  ASSERT_EQ(runner.wait(180s), 0) << testing::read_file(dir_ / "secure.log");
  EXPECT_EQ(testing::read_file(dir_ / "secure/recording.csv"), testing::read_file(dir_ / "plain/recording.csv"));
  EXPECT_EQ(testing::read_file(dir_ / "secure/metrics.json"), testing::read_file(dir_ / "plain/metrics.json"));
  const auto j = nlohmann::json::parse(testing::read_file(dir_ / "secure/run.json"));
  EXPECT_EQ(j["security"]["enabled"], true) << j.dump(1);
  // Nothing from the outsiders even reached a member (in a plain run the same writers are dropped and counted).
  EXPECT_TRUE(j["dropped"]["unbound"].empty() && j["dropped"]["malformed"].empty()) << j.dump(1);

  // A component of the secure run started without the run's PKI is told what it needs.
  const auto bare = testing::run({kBin + "/dobcsim-controller", "--scenario", (dir_ / "secure/scenario.yaml").string(), "--name",
                                  "dobc", "--domain", "157", "--run-id", "sec"},
                                 dir_ / "bare.log");
  EXPECT_EQ(bare.exit_code, dobcsim::kExitBadInput) << bare.output;
  EXPECT_TRUE(has(bare.output, "pass --pki")) << bare.output;
}

std::string stress_ng() {
  for (const char* p : {"/usr/bin/stress-ng", "/bin/stress-ng"}) {
    if (::access(p, X_OK) == 0) return p;
  }
  return {};
}

// The secure loop under load like that it was once seen to stall under (docs/security.md, Limits): both cores busy
// with stress-ng's CPU hogs at the components' own priority, and three secure runs at once (each its own domain, run
// id and PKI), twice. Every run completes and records the plain run's bytes. Alone in the suite (RUN_SERIAL): it
// loads both cores.
TEST_F(Security, ThreeSecureRunsAtOnceBesideStressNgOnBothCoresCompleteWithThePlainBytes) {
  const std::string stress = stress_ng();
  if (stress.empty()) GTEST_SKIP() << "stress-ng is not installed (scripts/install-deps.sh installs it)";
  const auto s = scenario("dobc.yaml", 8.0);
  const auto plain = testing::run({kBin + "/dobcsim-run", s, "--out", (dir_ / "plain").string(), "--domain", "205", "--no-plots", "-q"},
                                  dir_ / "plain.log");
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  const auto reference = testing::read_file(dir_ / "plain/recording.csv");
  testing::Child load({stress, "--cpu", "2", "--timeout", "300", "--temp-path", dir_.string()}, dir_ / "stress.log");
  std::this_thread::sleep_for(500ms);
  for (int round = 0; round < 2; ++round) {
    std::vector<std::unique_ptr<testing::Child>> runs;
    std::vector<std::string> names;
    for (int i = 0; i < 3; ++i) {
      names.push_back("secure" + std::to_string(round) + "-" + std::to_string(i));
      runs.push_back(std::make_unique<testing::Child>(
          std::vector<std::string>{kBin + "/dobcsim-run", s, "--out", (dir_ / names.back()).string(), "--domain",
                                   std::to_string(206 + i), "--run-id", names.back(), "--secure", "--no-plots", "-q"},
          dir_ / (names.back() + ".log")));
    }
    for (int i = 0; i < 3; ++i) {
      const int code = runs[static_cast<std::size_t>(i)]->wait(240s);
      const auto& name = names[static_cast<std::size_t>(i)];
      EXPECT_EQ(code, 0) << name << ": " << testing::read_file(dir_ / (name + ".log"));
      if (code != 0) continue;
      EXPECT_EQ(testing::read_file(dir_ / name / "recording.csv"), reference) << name << " differs from the plain run";
      const auto j = nlohmann::json::parse(testing::read_file(dir_ / name / "run.json"));
      EXPECT_EQ(j["security"]["enabled"], true) << name;
    }
  }
}

}  // namespace
}  // namespace dobcsim
