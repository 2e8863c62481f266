// DDS Security set-up of the fleet (deploy/include/rendezvous_deploy/security.hpp,
// keystore.hpp): the grants, the documents and the participant properties. The
// secure fleet itself is tested end to end by secure_fleet_test.py.
#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "rendezvous_deploy/keystore.hpp"
#include "rendezvous_deploy/security.hpp"

namespace rd = rendezvous::deploy;

namespace {

rd::FleetConfig shipped() {
  return rd::load_fleet_config(std::string(RENDEZVOUS_SOURCE_DIR) + "/deploy/config/experiment2.yaml");
}

const rd::Grant& grant(const std::vector<rd::Grant>& grants, const std::string& enclave) {
  const auto it = std::find_if(grants.begin(), grants.end(),
                               [&](const rd::Grant& g) { return g.enclave == enclave; });
  if (it == grants.end()) throw std::runtime_error("no grant " + enclave);
  return *it;
}

TEST(Security, AnAgentMayPublishOnlyItsOwnCommandsAndStatusAndReadOnlyItsOwnInputs) {
  const auto grants = rd::fleet_grants(shipped());
  const rd::Grant& a = grant(grants, "/rendezvous/agent_tb3_2");
  EXPECT_EQ(a.publish, (std::vector<std::string>{"rt/tb3_2/cmd_vel", "rt/tb3_2/agent_status"}));
  EXPECT_EQ(a.subscribe,
            (std::vector<std::string>{"rt/tb3_2/bearings", "rt/tb3_2/odom", "rt/tb3_2/scan"}));
}

TEST(Security, EveryCommandTopicHasExactlyOneAgentAndOnlyTheRobotsReadIt) {
  const rd::FleetConfig c = shipped();
  const auto grants = rd::fleet_grants(c);
  EXPECT_EQ(grants.size(), c.robots.size() + 6);
  for (const auto& r : c.robots) {
    const std::string cmd = "rt/" + r + "/cmd_vel";
    std::set<std::string> writers, readers;
    for (const auto& g : grants) {
      if (std::count(g.publish.begin(), g.publish.end(), cmd)) writers.insert(g.enclave);
      if (std::count(g.subscribe.begin(), g.subscribe.end(), cmd)) readers.insert(g.enclave);
    }
    EXPECT_EQ(writers, (std::set<std::string>{"/rendezvous/agent_" + r})) << r;
    EXPECT_EQ(readers, (std::set<std::string>{"/rendezvous/fleet_sim", "/rendezvous/recorder",
                                              "/rendezvous/bench"}))
        << r;
  }
  // Only the simulator reads relocations, only `relocate` writes them.
  for (const auto& g : grants) {
    const bool writes = std::count(g.publish.begin(), g.publish.end(), "rt/fleet_sim/relocate") > 0;
    EXPECT_EQ(writes, g.enclave == "/rendezvous/relocate") << g.enclave;
  }
}

TEST(Security, EnclavesAreNamedAfterTheParticipantWithoutThePrefix) {
  EXPECT_EQ(rd::enclave_of(rd::participant_names::agent("tb3_0")), "/rendezvous/agent_tb3_0");
  EXPECT_EQ(rd::enclave_of(rd::participant_names::kSimulator), "/rendezvous/fleet_sim");
  EXPECT_EQ(rd::enclave_of("other"), "/rendezvous/other");
}

TEST(Security, TheGovernanceEncryptsAndControlsEverything) {
  const std::string g = rd::governance_xml();
  for (const char* want :
       {"<allow_unauthenticated_participants>false</allow_unauthenticated_participants>",
        "<enable_join_access_control>true</enable_join_access_control>",
        "<discovery_protection_kind>ENCRYPT</discovery_protection_kind>",
        "<liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>",
        "<enable_read_access_control>true</enable_read_access_control>",
        "<enable_write_access_control>true</enable_write_access_control>",
        "<metadata_protection_kind>ENCRYPT</metadata_protection_kind>",
        "<data_protection_kind>ENCRYPT</data_protection_kind>", "<min>0</min><max>232</max>"}) {
    EXPECT_NE(g.find(want), std::string::npos) << want;
  }
}

TEST(Security, PermissionsListTheGrantAndDenyTheRest) {
  const rd::Grant g{"/rendezvous/x<&>", {"rt/a"}, {}};
  const std::string p = rd::permissions_xml(g, "2026-01-01T00:00:00", "2027-01-01T00:00:00");
  EXPECT_NE(p.find("<subject_name>CN=/rendezvous/x&lt;&amp;&gt;</subject_name>"), std::string::npos);
  EXPECT_NE(p.find("<publish>\n          <topics>\n            <topic>rt/a</topic>"), std::string::npos);
  EXPECT_EQ(p.find("<subscribe>"), std::string::npos);  // nothing to read: no element
  EXPECT_NE(p.find("<default>DENY</default>"), std::string::npos);
  EXPECT_NE(p.find("<not_after>2027-01-01T00:00:00</not_after>"), std::string::npos);
}

TEST(Security, AMissingEnclaveFileIsOneLineNamingIt) {
  const auto dir = std::filesystem::temp_directory_path() / "rendezvous_security_test_missing";
  std::filesystem::remove_all(dir);
  try {
    rd::enclave_files(dir.string(), "/rendezvous/agent_tb3_0");
    FAIL() << "no error";
  } catch (const rd::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("enclaves/rendezvous/agent_tb3_0/identity_ca.cert.pem does not exist"),
              std::string::npos)
        << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
}

TEST(Security, KeystoreCreateWritesEveryFileAndSecurityUsesThem) {
  const auto dir = std::filesystem::temp_directory_path() / "rendezvous_security_test_keystore";
  std::filesystem::remove_all(dir);
  const rd::FleetConfig c = shipped();
  rd::create_keystore(dir.string(), c, {});
  const rd::EnclaveFiles f = rd::enclave_files(dir.string(), "/rendezvous/agent_tb3_0");
  eprosima::fastdds::dds::DomainParticipantQos qos;
  rd::enable_security(qos, dir.string(), "/rendezvous/agent_tb3_0");
  std::map<std::string, std::string> props;
  for (const auto& p : qos.properties().properties()) props[p.name()] = p.value();
  EXPECT_EQ(props["dds.sec.auth.plugin"], "builtin.PKI-DH");
  EXPECT_EQ(props["dds.sec.access.plugin"], "builtin.Access-Permissions");
  EXPECT_EQ(props["dds.sec.crypto.plugin"], "builtin.AES-GCM-GMAC");
  EXPECT_EQ(props["dds.sec.auth.builtin.PKI-DH.identity_certificate"], "file://" + f.certificate);
  EXPECT_EQ(props["dds.sec.access.builtin.Access-Permissions.permissions"], "file://" + f.permissions);
  // A second create into the non-empty folder is refused and keeps it.
  EXPECT_THROW(rd::create_keystore(dir.string(), c, {}), rd::ConfigError);
  EXPECT_TRUE(std::filesystem::is_regular_file(f.certificate));
  rd::KeystoreOptions force;
  force.force = true;
  EXPECT_NO_THROW(rd::create_keystore(dir.string(), c, force));
  std::filesystem::remove_all(dir);
}

TEST(Security, TheSecurityBlockNamesTheKeystoreOrIsOneClearError) {
  const std::string base = "robots: [a, b]\ngraph: {edges: [[a, b]]}\n";
  EXPECT_EQ(rd::parse_fleet_config(base, "f.yaml").transport.keystore, "");
  EXPECT_EQ(rd::parse_fleet_config(base + "security: {keystore: ks}\n", "f.yaml").transport.keystore,
            "ks");
  auto error_of = [&](const std::string& extra) {
    try {
      rd::parse_fleet_config(base + extra, "f.yaml");
    } catch (const rd::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("security: {keystore: ''}\n").find("security.keystore"), std::string::npos);
  EXPECT_NE(error_of("security: {keystroe: ks}\n").find("keystroe"), std::string::npos);
}

}  // namespace
