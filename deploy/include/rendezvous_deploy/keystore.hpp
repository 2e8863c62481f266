#pragma once

#include <string>

#include "rendezvous_deploy/config.hpp"
#include "rendezvous_deploy/security.hpp"

namespace rendezvous::deploy {

struct KeystoreOptions {
  int validity_days = 365;          ///< of the CAs, the certificates and the permissions
  bool force = false;               ///< replace a non-empty `dir` (what it held is deleted)
  std::string openssl = "openssl";  ///< the openssl(1) executable (Debian: openssl)
};

/// Creates an SROS2-style keystore for `config`'s fleet in `dir` with openssl(1):
///   public/{identity_ca,permissions_ca}.cert.pem and private/*.key.pem (mode 0600):
///     two ECDSA P-256 certificate authorities, one for identities, one for permissions;
///   enclaves/governance.{xml,p7s}: DDS Security governance for domains 0-232, signed by
///     the permissions CA: no unauthenticated participants, join access control, and
///     discovery, liveliness, metadata and data encrypted (AES-GCM) on every topic;
///   enclaves/rendezvous/<process>/: per fleet_grants() enclave its key (0600) and
///     certificate (CN = the enclave, signed by the identity CA), both CA certificates,
///     governance.p7s and permissions.{xml,p7s} granting exactly its topics, DENY otherwise.
/// The keystore is built in a sibling folder and renamed into place when complete.
/// Throws ConfigError when `dir` is not empty (without force) or openssl fails (its
/// first error line).
void create_keystore(const std::string& dir, const FleetConfig& config,
                     const KeystoreOptions& options = {});

/// The governance and the permissions documents create_keystore() signs (exposed for tests).
std::string governance_xml();
std::string permissions_xml(const Grant& grant, const std::string& not_before,
                            const std::string& not_after);

}  // namespace rendezvous::deploy
