#include "irpos/dds/participant.hpp"

#include <arpa/inet.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/spdlog.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <stdexcept>

#include "irpos/common/dds_domain.hpp"
#include "irpos/common/exit_codes.hpp"
#include "irpos/dds/security_config.hpp"

namespace irpos::dds {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

fdds::DomainParticipantFactory& factory() {
  return *fdds::DomainParticipantFactory::get_instance();
}

bool isIpv4(const std::string& address) {
  in_addr parsed{};
  return inet_pton(AF_INET, address.c_str(), &parsed) == 1;
}

rtps::Locator_t udpPeer(const std::string& address) {
  if (!isIpv4(address)) {
    throw std::invalid_argument("initial peer '" + address + "' is not an IPv4 address");
  }
  rtps::Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  loc.port = 0;  // 0: Fast DDS tries the well-known discovery ports of the domain
  rtps::IPLocator::setIPv4(loc, address);
  return loc;
}

// The caller's transport and peer settings over the profile's participant QoS.
void applyOverrides(const ParticipantConfig& config, fdds::DomainParticipantQos& qos) {
  if (config.udp_only || !config.interface_whitelist.empty()) {
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.clear();
    // An empty whitelist means every interface, 127.0.0.1 included.
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    for (const std::string& a : config.interface_whitelist) {
      if (!isIpv4(a)) throw std::invalid_argument("interface '" + a + "' is not an IPv4 address");
      udp->interfaceWhiteList.push_back(a);
    }
    qos.transport().user_transports.push_back(udp);
    if (!config.udp_only) {  // keep the builtin shared memory beside the restricted UDP
      qos.transport().user_transports.push_back(
          std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    }
  }
  if (!config.initial_peers.empty()) {
    auto& peers = qos.wire_protocol().builtin.initialPeersList;
    peers.clear();
    for (const std::string& a : config.initial_peers) peers.push_back(udpPeer(a));
  }
}

// The default participant profile of the XML files loaded so far (the file's, if it has one),
// `file` loaded first when given. Fast DDS 2.9 copies an XML default profile into the factory's
// default QoS only when it reads its own default file (once, before the first participant):
// load_XML_profiles_file parses a file but leaves that copy alone, so a loopback profile would be
// ignored. Setting the default to PARTICIPANT_QOS_DEFAULT (by address) makes the factory copy
// the XML default again. Profiles are process-wide in Fast DDS: the last default loaded wins.
fdds::DomainParticipantQos profileQos(const std::string& file) {
  factory().load_profiles();  // its own default file first, so that ours is read after it
  if (!file.empty() && factory().load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("cannot load Fast DDS XML profiles '" + file + "'");
  }
  factory().set_default_participant_qos(fdds::PARTICIPANT_QOS_DEFAULT);
  return factory().get_default_participant_qos();
}

}  // namespace

std::optional<std::string> loadXmlProfiles(const std::string& path) {
  if (factory().load_XML_profiles_file(path) == ReturnCode_t::RETCODE_OK) return std::nullopt;
  return "dds.xml_profiles: '" + path +
         "' is not a Fast DDS XML profiles file Fast DDS can load (its own log line above says "
         "why)";
}

security::PlanResult prepareDds(const DdsSettings& settings, std::string_view role) {
  if (!settings.xml_profiles.empty()) {
    if (auto why = loadXmlProfiles(settings.xml_profiles)) return {std::nullopt, std::move(*why)};
  }
  return security::planSecurity(settings.security, security::processEnvironment(),
                                security::defaultEnclave(settings.vehicle, role));
}

std::optional<security::Plan> prepareDdsLogged(const DdsSettings& settings, std::string_view role) {
  security::PlanResult r = prepareDds(settings, role);
  if (!r.plan) {
    spdlog::error("config: {}", r.error);
    return std::nullopt;
  }
  if (!r.plan->notice.empty()) spdlog::warn("dds security: {}", r.plan->notice);
  return std::move(r.plan);
}

std::string securitySummary(const security::Plan& plan) {
  return plan.enclave.empty() ? "off" : "on (enclave " + plan.enclave + ")";
}

int reportDdsFailure(const std::exception& e) {
  spdlog::error("dds: {}", e.what());
  return dynamic_cast<const std::invalid_argument*>(&e) != nullptr ? common::kExitBadConfig : 1;
}

ParticipantConfig participantConfig(const DdsSettings& settings, const security::Plan& plan,
                                    std::string name) {
  ParticipantConfig c;
  c.domain_id = static_cast<std::uint32_t>(settings.domain_id);  // validated: 0..232
  c.name = settings.vehicle.empty() ? std::move(name) : name + "_" + settings.vehicle;
  c.xml_profiles_file = settings.xml_profiles;
  c.udp_only = settings.udp_only;
  c.security = plan;
  return c;
}

void checkDomainId(std::uint32_t domain_id) {
  if (domain_id > common::kMaxDdsDomainId) {
    throw std::invalid_argument("DDS domain id " + std::to_string(domain_id) + " out of range 0.." +
                                std::to_string(common::kMaxDdsDomainId));
  }
}

void ParticipantDeleter::operator()(fdds::DomainParticipant* p) const {
  p->delete_contained_entities();
  factory().delete_participant(p);
}

ParticipantPtr makeParticipant(const ParticipantConfig& config,
                               fdds::DomainParticipantListener* listener) {
  checkDomainId(config.domain_id);
  fdds::DomainParticipantQos qos = profileQos(config.xml_profiles_file);
  qos.name(config.name);
  applyOverrides(config, qos);
  security::applyPlan(config.security, qos);
  // StatusMask::none(): the listener's discovery callbacks only; entity events stay with the
  // entities' own listeners.
  ParticipantPtr p(
      factory().create_participant(config.domain_id, qos, listener, fdds::StatusMask::none()));
  if (!p) {
    throw std::runtime_error("cannot create DDS participant in domain " +
                             std::to_string(config.domain_id) +
                             (config.security.properties.empty()
                                  ? std::string()
                                  : " with DDS Security (enclave " + config.security.enclave +
                                        "; Fast DDS's log line above says why)"));
  }
  return p;
}

}  // namespace irpos::dds
