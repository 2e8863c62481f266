#include "rendezvous_deploy/keystore.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

extern char** environ;

namespace rendezvous::deploy {

namespace fs = std::filesystem;

namespace {

// The OMG DDS Security schemas (omg_shared_ca_governance.xsd, omg_shared_ca_permissions.xsd).
constexpr const char* kGovernanceSchema =
    "http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd";
constexpr const char* kPermissionsSchema =
    "http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd";
// Every domain a ROS 2 fleet can use (ROS_DOMAIN_ID is 0-232).
constexpr const char* kDomains = "<domains><id_range><min>0</min><max>232</max></id_range></domains>";

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw ConfigError("keystore: cannot write " + p.string());
}

std::string first_line_of(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) return line;
  }
  return "(no message)";
}

/// Runs openssl with `args` (no shell); its stderr goes to `log`. Throws on failure.
void openssl(const KeystoreOptions& o, std::vector<std::string> args, const fs::path& log) {
  args.insert(args.begin(), o.openssl);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, o.openssl.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    throw ConfigError("keystore: cannot run '" + o.openssl + "' (" + std::strerror(rc) +
                      "; Debian package: openssl)");
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw ConfigError("keystore: openssl " + args[1] + " failed: " + first_line_of(log));
  }
}

/// OpenSSL's -subj syntax: '/' separates the fields, so the enclave's slashes are escaped.
std::string subject_for(const std::string& common_name) {
  std::string out = "/CN=";
  for (char c : common_name) {
    if (c == '/' || c == '\\' || c == '+' || c == ',') out += '\\';
    out += c;
  }
  return out;
}

std::string utc(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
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

}  // namespace

std::string governance_xml() {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" xsi:noNamespaceSchemaLocation=\""
    << kGovernanceSchema << "\">\n"
    << "  <domain_access_rules>\n"
    << "    <domain_rule>\n"
    << "      " << kDomains << "\n"
    << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
    << "      <enable_join_access_control>true</enable_join_access_control>\n"
    << "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
    << "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
    << "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
    << "      <topic_access_rules>\n"
    << "        <topic_rule>\n"
    << "          <topic_expression>*</topic_expression>\n"
    << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
    << "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
    << "          <enable_read_access_control>true</enable_read_access_control>\n"
    << "          <enable_write_access_control>true</enable_write_access_control>\n"
    << "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
    << "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
    << "        </topic_rule>\n"
    << "      </topic_access_rules>\n"
    << "    </domain_rule>\n"
    << "  </domain_access_rules>\n"
    << "</dds>\n";
  return x.str();
}

std::string permissions_xml(const Grant& grant, const std::string& not_before,
                            const std::string& not_after) {
  auto topics = [](const char* what, const std::vector<std::string>& names) {
    if (names.empty()) return std::string();
    std::string s = std::string("        <") + what + ">\n          <topics>\n";
    for (const auto& n : names) s += "            <topic>" + xml_escape(n) + "</topic>\n";
    return s + "          </topics>\n        </" + what + ">\n";
  };
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" xsi:noNamespaceSchemaLocation=\""
    << kPermissionsSchema << "\">\n"
    << "  <permissions>\n"
    << "    <grant name=\"" << xml_escape(grant.enclave) << "\">\n"
    << "      <subject_name>CN=" << xml_escape(grant.enclave) << "</subject_name>\n"
    << "      <validity>\n"
    << "        <not_before>" << not_before << "</not_before>\n"
    << "        <not_after>" << not_after << "</not_after>\n"
    << "      </validity>\n"
    << "      <allow_rule>\n"
    << "        " << kDomains << "\n"
    << topics("publish", grant.publish) << topics("subscribe", grant.subscribe)
    << "      </allow_rule>\n"
    << "      <default>DENY</default>\n"
    << "    </grant>\n"
    << "  </permissions>\n"
    << "</dds>\n";
  return x.str();
}

void create_keystore(const std::string& dir, const FleetConfig& config, const KeystoreOptions& o) {
  if (o.validity_days < 1)
    throw ConfigError("keystore: --days must be >= 1, got " + std::to_string(o.validity_days));
  const fs::path target = fs::absolute(dir).lexically_normal();
  const bool exists = fs::exists(target);
  if (exists && !fs::is_directory(target))
    throw ConfigError("keystore: " + dir + " exists and is not a directory");
  if (exists && !fs::is_empty(target) && !o.force) {
    throw ConfigError("keystore: " + dir +
                      " is not empty; choose another directory, or pass --force to replace it "
                      "and everything in it");
  }
  const fs::path staging =
      target.parent_path() / ("." + target.filename().string() + ".partial-keystore");
  fs::remove_all(staging);
  fs::create_directories(staging);
  const fs::path log = staging / "openssl.log";
  const fs::path pub = staging / "public", priv = staging / "private", enclaves = staging / "enclaves";
  fs::create_directories(pub);
  fs::create_directories(priv);
  fs::permissions(priv, fs::perms::owner_all, fs::perm_options::replace);
  fs::create_directories(enclaves);
  const std::string days = std::to_string(o.validity_days);
  auto new_key = [&](const fs::path& key) {
    openssl(o,
            {"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256", "-out", key.string()},
            log);
    fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
  };
  // The two certificate authorities.
  for (const char* ca : {"identity_ca", "permissions_ca"}) {
    const fs::path key = priv / (std::string(ca) + ".key.pem");
    new_key(key);
    openssl(o,
            {"req", "-x509", "-new", "-key", key.string(), "-sha256", "-days", days, "-subj",
             subject_for(std::string("rendezvous ") + ca + " " + config.name), "-addext",
             "basicConstraints=critical,CA:TRUE", "-addext",
             "keyUsage=critical,digitalSignature,keyCertSign,cRLSign", "-out",
             (pub / (std::string(ca) + ".cert.pem")).string()},
            log);
  }
  const fs::path perm_cert = pub / "permissions_ca.cert.pem", perm_key = priv / "permissions_ca.key.pem";
  auto sign = [&](const fs::path& xml, const fs::path& p7s) {
    openssl(o,
            {"smime", "-sign", "-text", "-in", xml.string(), "-out", p7s.string(), "-signer",
             perm_cert.string(), "-inkey", perm_key.string()},
            log);
  };
  write_file(enclaves / "governance.xml", governance_xml());
  sign(enclaves / "governance.xml", enclaves / "governance.p7s");

  const auto now = std::chrono::system_clock::now();
  const std::string not_before = utc(now - std::chrono::hours(1));
  const std::string not_after = utc(now + std::chrono::hours(24) * o.validity_days);
  long serial = 1;
  for (const Grant& g : fleet_grants(config)) {
    const fs::path e = enclaves / fs::path(g.enclave).relative_path();
    fs::create_directories(e);
    new_key(e / "key.pem");
    openssl(o,
            {"req", "-new", "-key", (e / "key.pem").string(), "-subj", subject_for(g.enclave), "-out",
             (e / "request.csr").string()},
            log);
    openssl(o,
            {"x509", "-req", "-in", (e / "request.csr").string(), "-CA",
             (pub / "identity_ca.cert.pem").string(), "-CAkey", (priv / "identity_ca.key.pem").string(),
             "-set_serial", std::to_string(++serial), "-days", days, "-sha256", "-out",
             (e / "cert.pem").string()},
            log);
    fs::remove(e / "request.csr");
    fs::copy_file(pub / "identity_ca.cert.pem", e / "identity_ca.cert.pem");
    fs::copy_file(perm_cert, e / "permissions_ca.cert.pem");
    fs::copy_file(enclaves / "governance.p7s", e / "governance.p7s");
    write_file(e / "permissions.xml", permissions_xml(g, not_before, not_after));
    sign(e / "permissions.xml", e / "permissions.p7s");
  }
  fs::remove(log);
  if (exists) fs::remove_all(target);
  fs::rename(staging, target);
}

}  // namespace rendezvous::deploy
