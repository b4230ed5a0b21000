// The one way irpos makes a DDS participant (the service's publisher, the CAN bridge's link, the
// echo tool, the latency bench, the tests): XML profiles, then what the caller asks on top of
// them (UDP only, interface whitelist, unicast peers), in a checked domain.
#pragma once

#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "irpos/dds/dds_settings.hpp"
#include "irpos/dds/security.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DomainParticipantListener;
}  // namespace eprosima::fastdds::dds

namespace irpos::dds {

// Throws std::invalid_argument "DDS domain id N out of range 0..232" when `domain_id` is not
// (common::kMaxDdsDomainId).
void checkDomainId(std::uint32_t domain_id);

// Loads a Fast DDS XML profiles file into the participant factory (later loads of the same file
// find it parsed). Why it cannot be used, naming the path, or nullopt. The binaries call it
// before anything opens: a file Fast DDS cannot parse is bad configuration (exit 2, which
// systemd does not restart), not a DDS failure.
std::optional<std::string> loadXmlProfiles(const std::string& path);

// What each binary does with its `dds` settings before anything opens: the XML profiles file
// loaded (loadXmlProfiles; empty: none) and the DDS Security plan made from the config, the
// ROS_SECURITY_* environment and the binary's default enclave "/irpos/[<vehicle>/]<role>"
// (security::planSecurity). The plan, whose notice (if any) the caller logs, or the error: a
// configuration error, exit 2.
security::PlanResult prepareDds(const DdsSettings& settings, std::string_view role);

// prepareDds() as every binary starts with it: its error logged as "config: ...", its notice as
// "dds security: ...". The plan, or nullopt: exit kExitBadConfig.
std::optional<security::Plan> prepareDdsLogged(const DdsSettings& settings, std::string_view role);

// The start line's DDS Security field: "off", or "on (enclave /irpos/...)".
std::string securitySummary(const security::Plan& plan);

// What a binary does when making a DDS entity (its publisher, reader, link) threw: logs
// "dds: <what>" and returns the exit code, kExitBadConfig for std::invalid_argument (a setting
// DDS refuses: an address, a name) and 1 for anything else (the system).
int reportDdsFailure(const std::exception& e);

struct ParticipantConfig {
  std::uint32_t domain_id = 0;  // DDS domain (ROS_DOMAIN_ID), 0..common::kMaxDdsDomainId
  std::string name = "irpos";   // participant name (shown by discovery tools)
  // Fast DDS XML profiles loaded first (empty: none; Fast DDS still reads
  // FASTRTPS_DEFAULT_PROFILES_FILE). Its default participant profile (is_default_profile) is the
  // base; XML profiles are process-wide in Fast DDS, so it is the last default profile loaded in
  // the process. The settings below are applied on top only where they are set, so a profile's
  // transports are kept unless udp_only or interface_whitelist ask for others.
  std::string xml_profiles_file;
  // Shared-memory transport off, one UDPv4 transport (on the whitelisted interfaces, or every
  // interface): for hosts and containers where SHM does not reach the reader.
  bool udp_only = false;
  // IPv4 addresses of the interfaces UDP may use, empty for all. Non-empty replaces the
  // profile's transports by UDPv4 on these (plus shared memory unless udp_only), and the
  // participant announces only these addresses: {"127.0.0.1"} for a reader bound to lo.
  std::vector<std::string> interface_whitelist;
  // IPv4 addresses of unicast discovery peers (e.g. "127.0.0.1" where lo has no multicast). When
  // set they replace the profile's peers and the default multicast discovery peer.
  std::vector<std::string> initial_peers;
  // DDS Security (docs/security.md): the plugin properties of a validated enclave, from
  // security::planSecurity(); empty properties: an unsecured participant.
  security::Plan security;
};

// The participant a binary's `dds` settings ask for: their domain, UDP-only switch and XML
// profiles, the security plan prepareDds() made, and the name "<name>[_<vehicle>]" (what
// discovery tools show).
ParticipantConfig participantConfig(const DdsSettings& settings, const security::Plan& plan,
                                    std::string name);

// Deletes the participant's contained entities (publishers, subscribers, topics), then it.
struct ParticipantDeleter {
  void operator()(eprosima::fastdds::dds::DomainParticipant* p) const;
};
using ParticipantPtr =
    std::unique_ptr<eprosima::fastdds::dds::DomainParticipant, ParticipantDeleter>;

// Makes the participant; `listener` (may be null, must outlive it) gets its discovery callbacks
// (on_publisher_discovery...). Throws std::invalid_argument (domain, addresses) or
// std::runtime_error (XML file that does not load, participant that cannot be made), each naming
// the value.
ParticipantPtr makeParticipant(
    const ParticipantConfig& config,
    eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr);

}  // namespace irpos::dds
