// DDS Security for irpos participants, configured the way ROS 2 (SROS 2) does it: a keystore in
// the SROS 2 layout (scripts/irpos-keystore or `ros2 security`), an enclave per participant,
// ROS_SECURITY_* environment variables or the binaries' dds.security.* config keys. This module
// turns those into the Fast DDS participant properties (builtin PKI-DH, Access-Permissions,
// AES-GCM-GMAC) after checking the enclave's files, so a bad file is one clear error (the
// binaries exit 2) instead of a participant Fast DDS refuses to create with a vague log line.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
}

namespace irpos::dds::security {

// What to do when security is enabled but the enclave's files are missing (ROS 2's
// ROS_SECURITY_STRATEGY): Enforce refuses to start, Permissive runs unsecured with a warning.
enum class Strategy { Permissive, Enforce };

// Security settings as a binary's config gives them (dds.security.*); unset fields are taken
// from the environment (securityEnvironment), then from the defaults noted here.
struct Settings {
  std::optional<bool> enable;           // dds.security.enable; default false
  std::optional<std::string> keystore;  // dds.security.keystore: the keystore folder
  std::optional<std::string> enclave;   // dds.security.enclave: e.g. "/irpos/v1/service"
  std::optional<Strategy> strategy;     // dds.security.strategy; default Permissive (as ROS 2)
};

// Reads one environment variable: its value, or nullopt when unset.
using Environment = std::function<std::optional<std::string>(const char* name)>;

// The process environment (std::getenv).
Environment processEnvironment();

// ROS_SECURITY_ENABLE ("true"/"false"), ROS_SECURITY_KEYSTORE, ROS_SECURITY_ENCLAVE_OVERRIDE
// (ROS 2's name; ROS_SECURITY_ENCLAVE is accepted when it is unset) and ROS_SECURITY_STRATEGY
// ("Enforce"/"Permissive") as Settings. An empty variable counts as unset. Unlike rcl, a value
// that is neither of the two words is an error (nullopt, `error` set), not silently "off".
std::optional<Settings> securityEnvironment(const Environment& env, std::string& error);

// The six files of an enclave, in the SROS 2 layout <keystore>/enclaves/<enclave>/.
struct EnclaveFiles {
  std::filesystem::path dir;             // <keystore>/enclaves/<enclave>
  std::filesystem::path identity_ca;     // identity_ca.cert.pem: CA of every identity
  std::filesystem::path certificate;     // cert.pem: this participant's identity
  std::filesystem::path private_key;     // key.pem: its private key (PEM)
  std::filesystem::path permissions_ca;  // permissions_ca.cert.pem: signer of the two below
  std::filesystem::path governance;      // governance.p7s: the domain's rules, S/MIME signed
  std::filesystem::path permissions;     // permissions.p7s: this enclave's grant, S/MIME signed
};

// The files of `enclave` (an absolute ROS name, "/" for the enclaves folder itself, as rcl).
EnclaveFiles enclaveFiles(const std::filesystem::path& keystore, std::string_view enclave);

// The first problem with an enclave's files at time `now`, or "" when Fast DDS can use them:
// a missing or unreadable file, a file that is not PEM/S-MIME, a certificate expired or not yet
// valid, a certificate not signed by the identity CA, a key that does not belong to the
// certificate, governance or permissions not signed by the permissions CA. Each message names
// the file (and the date, for validity).
std::string validateEnclave(const EnclaveFiles& files, std::chrono::system_clock::time_point now);

// One Fast DDS participant property: name, value.
using Property = std::pair<std::string, std::string>;

// The participant properties that enable the builtin plugins on these files (file:// URIs of
// absolute paths), the same set rmw_fastrtps sets for an SROS 2 enclave.
std::vector<Property> participantProperties(const EnclaveFiles& files);

// What a binary does about security, decided once at start.
struct Plan {
  std::vector<Property> properties;  // empty: security off (not enabled, or Permissive fallback)
  std::string enclave;               // the enclave in use ("" when off)
  std::string notice;                // why security is off although enabled, for a warning log
};

struct PlanResult {
  std::optional<Plan> plan;  // set on success
  std::string error;         // set on failure: what is wrong, naming key/variable/file
};

// Config first, then the environment, then defaults; the enclave defaults to
// `default_enclave`. Enabled + files present: they are validated and any problem is an error,
// whatever the strategy (Fast DDS would refuse them anyway). Enabled + enclave folder or a file
// missing: an error under Enforce, security off with a notice under Permissive (as rmw does).
PlanResult planSecurity(
    const Settings& config, const Environment& env, std::string_view default_enclave,
    std::chrono::system_clock::time_point now = std::chrono::system_clock::now());

// Adds the plan's properties to a participant QoS (nothing when security is off).
void applyPlan(const Plan& plan, eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace irpos::dds::security
