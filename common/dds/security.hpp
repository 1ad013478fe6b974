// DDS Security credentials of one process (docs/DEPLOYMENT.md "DDS Security"): the files of a
// `swarm keys` folder, checked before any participant exists, and the Fast DDS participant
// properties that enable PKI-DH authentication, Access-Permissions and AES-GCM-GMAC.
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
}

namespace swarm::dds {

/// A credential that is missing, unreadable, expired, not yet valid, wrongly signed or
/// inconsistent; what() names the file and the rule.
class CredentialError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The files one participant needs, as laid out by launch/keys.sh.
struct Credentials {
  std::filesystem::path identity_ca;     ///< DIR/identity_ca.pem
  std::filesystem::path permissions_ca;  ///< DIR/permissions_ca.pem
  std::filesystem::path governance;      ///< DIR/governance.p7s
  std::filesystem::path certificate;     ///< DIR/<name>/cert.pem
  std::filesystem::path private_key;     ///< DIR/<name>/key.pem
  std::filesystem::path permissions;     ///< DIR/<name>/permissions.p7s
};

/// The credentials of process `name` (world, agent-<id>, observer) in folder `dir`.
/// Checks, in this order, with OpenSSL as Fast DDS does and throws CredentialError naming
/// the first file that fails: every file readable; the certificate and the CAs inside
/// their validity period; the certificate signed by the identity CA; the key the
/// certificate's; governance and permissions S/MIME-signed by the permissions CA; the
/// permissions' grant inside its <validity> and its <subject_name> equal to the
/// certificate's subject (RFC 2253, as Fast DDS compares them).
Credentials load_credentials(const std::filesystem::path& dir, const std::string& name);

/// Adds the dds.sec.* properties of `c` (file: URIs) to a participant QoS.
void set_security_properties(eprosima::fastdds::dds::DomainParticipantQos& pqos, const Credentials& c);

/// The credentials every Participant of this process uses from now on (nullopt: none,
/// plain DDS). Set once by resolve_dds_options, before any participant is created: like
/// the QoS profiles, security is a property of the process.
void use_credentials(std::optional<Credentials> c);
std::optional<Credentials> process_credentials();

}  // namespace swarm::dds
