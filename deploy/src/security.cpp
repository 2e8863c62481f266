#include "rendezvous_deploy/security.hpp"

#include <cstdlib>
#include <filesystem>

#include "rendezvous_deploy/dds.hpp"

namespace rendezvous::deploy {

namespace fs = std::filesystem;

std::string enclave_of(const std::string& participant_name) {
  const std::string prefix = "rendezvous_";
  const bool prefixed = participant_name.rfind(prefix, 0) == 0;
  return "/rendezvous/" + (prefixed ? participant_name.substr(prefix.size()) : participant_name);
}

std::string participant_names::agent(const std::string& robot) { return "rendezvous_agent_" + robot; }

std::vector<Grant> fleet_grants(const FleetConfig& config) {
  const TopicConfig& t = config.topics;
  auto each = [&](const std::string& pattern) {
    std::vector<std::string> out;
    for (const auto& r : config.robots)
      out.push_back(dds_topic_name(FleetConfig::topic_for(pattern, r)));
    return out;
  };
  auto join = [](std::vector<std::vector<std::string>> parts) {
    std::vector<std::string> out;
    for (auto& p : parts) out.insert(out.end(), p.begin(), p.end());
    return out;
  };
  namespace pn = participant_names;
  std::vector<Grant> grants;
  for (const auto& r : config.robots) {
    auto own = [&](const std::string& pattern) {
      return dds_topic_name(FleetConfig::topic_for(pattern, r));
    };
    grants.push_back({enclave_of(pn::agent(r)),
                      {own(t.cmd_vel), own(t.agent_status)},
                      {own(t.bearings), own(t.odom), own(t.scan)}});
  }
  grants.push_back({enclave_of(pn::kSimulator), join({each(t.mocap_pose), each(t.odom), each(t.scan)}),
                    join({each(t.cmd_vel), {dds_topic_name(t.relocate)}})});
  grants.push_back({enclave_of(pn::kBearingService),
                    join({each(t.bearings), {dds_topic_name(t.rendezvous_status)}}),
                    each(t.mocap_pose)});
  grants.push_back({enclave_of(pn::kRecorder),
                    {},
                    join({each(t.mocap_pose),
                          each(t.bearings),
                          each(t.cmd_vel),
                          each(t.odom),
                          each(t.scan),
                          each(t.agent_status),
                          {dds_topic_name(t.rendezvous_status), dds_topic_name(t.relocate)}})});
  grants.push_back({enclave_of(pn::kRelocate), {dds_topic_name(t.relocate)}, {}});
  grants.push_back({enclave_of(pn::kFleetUp), {}, {dds_topic_name(t.rendezvous_status)}});
  grants.push_back({enclave_of(pn::kBench), each(t.mocap_pose), each(t.cmd_vel)});
  return grants;
}

EnclaveFiles enclave_files(const std::string& keystore, const std::string& enclave) {
  const fs::path dir = fs::path(keystore) / "enclaves" / fs::path(enclave).relative_path();
  auto file = [&](const char* name) {
    const fs::path p = dir / name;
    if (!fs::is_regular_file(p)) {
      throw ConfigError("security.keystore: " + p.string() +
                        " does not exist (create the keystore with "
                        "`rendezvous-fleet keystore create " +
                        keystore + " --config FLEET.yaml`)");
    }
    return fs::absolute(p).string();
  };
  return {file("identity_ca.cert.pem"),    file("cert.pem"),       file("key.pem"),
          file("permissions_ca.cert.pem"), file("governance.p7s"), file("permissions.p7s")};
}

void enable_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& keystore,
                     const std::string& enclave) {
  // ROS 2's override (rcl): run a process as another enclave of the keystore.
  const char* override_enclave = std::getenv("ROS_SECURITY_ENCLAVE_OVERRIDE");
  const EnclaveFiles f =
      enclave_files(keystore, override_enclave != nullptr && *override_enclave != '\0' ? override_enclave
                                                                                       : enclave);
  auto& props = qos.properties().properties();
  auto set = [&](const std::string& name, const std::string& value) { props.emplace_back(name, value); };
  // The three builtin plug-ins of the DDS Security specification (OMG DDS-SECURITY 1.1, 9).
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + f.identity_ca);
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + f.certificate);
  set("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + f.private_key);
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + f.permissions_ca);
  set("dds.sec.access.builtin.Access-Permissions.governance", "file://" + f.governance);
  set("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + f.permissions);
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace rendezvous::deploy
