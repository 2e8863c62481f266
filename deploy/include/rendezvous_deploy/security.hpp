#pragma once

#include <string>
#include <vector>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "rendezvous_deploy/config.hpp"

namespace rendezvous::deploy {

// DDS Security for the fleet, the way SROS2 sets it up (docs/deployment.md, "A secure
// fleet"): every process is an enclave of an SROS2-style keystore, authenticated by
// its certificate (builtin.PKI-DH), allowed exactly the topics its signed permissions
// list (builtin.Access-Permissions), and everything it sends is encrypted
// (builtin.AES-GCM-GMAC).

/// What one process may publish and subscribe: DDS topic names ("rt/tb3_0/cmd_vel").
struct Grant {
  std::string enclave;  ///< "/rendezvous/<process>" (enclave_of), also the certificate's CN
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

/// The enclave of the process whose DDS participant is called `participant_name`:
/// "/rendezvous/agent_tb3_0" for "rendezvous_agent_tb3_0" (the prefix is dropped).
std::string enclave_of(const std::string& participant_name);

/// Participant names of the fleet's processes, as the processes name themselves.
namespace participant_names {
inline const std::string kSimulator = "rendezvous_fleet_sim";
inline const std::string kBearingService = "rendezvous_bearing_service";
inline const std::string kRecorder = "rendezvous_recorder";
inline const std::string kRelocate = "rendezvous_relocate";
inline const std::string kFleetUp = "rendezvous_fleet_up";
inline const std::string kBench = "rendezvous_bench";
std::string agent(const std::string& robot);
}  // namespace participant_names

/// Every process of `config`'s fleet with exactly the topics it uses: an agent
/// publishes only its own cmd_vel and status and reads only its own bearings (and
/// odometry); the simulator reads every cmd_vel and the relocations and writes the
/// poses and odometry; the bearing service reads the poses and writes the bearings
/// and the rendezvous status; the recorder only reads; `relocate` only writes the
/// relocation topic; the launcher reads the status; `bench-latency` plays the poses.
std::vector<Grant> fleet_grants(const FleetConfig& config);

/// The files of one enclave in `keystore` (SROS2 layout:
/// <keystore>/enclaves/<enclave>/{cert.pem,key.pem,identity_ca.cert.pem,
/// permissions_ca.cert.pem,governance.p7s,permissions.p7s}); throws ConfigError
/// naming the first missing file.
struct EnclaveFiles {
  std::string identity_ca, certificate, private_key, permissions_ca, governance, permissions;
};
EnclaveFiles enclave_files(const std::string& keystore, const std::string& enclave);

/// Turns DDS Security on in `qos` for `enclave` of `keystore` (the builtin plug-ins'
/// properties, file:// URIs of enclave_files()). ROS_SECURITY_ENCLAVE_OVERRIDE, when
/// set, names the enclave instead, as in ROS 2.
void enable_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& keystore,
                     const std::string& enclave);

}  // namespace rendezvous::deploy
