#include "irpos/dds/publisher.hpp"

#include <arpa/inet.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <chrono>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <stdexcept>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "geometry_msgs/msg/PoseWithCovarianceStampedPubSubTypes.h"
#include "irpos/dds/qos.hpp"
#include "irpos_msgs/msg/FixPubSubTypes.h"
#include "irpos_msgs/msg/StatusPubSubTypes.h"

namespace irpos::dds {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

fdds::DomainParticipantFactory& factory() {
  return *fdds::DomainParticipantFactory::get_instance();
}

// Registers a generated type and checks it carries the ROS 2 name (-typeros2 was used).
void registerType(fdds::DomainParticipant& p, fdds::TopicDataType* type, std::string_view name) {
  fdds::TypeSupport ts(type);
  if (ts.get_type_name() != name) {
    throw std::runtime_error("DDS type registered as '" + ts.get_type_name() + "', expected '" +
                             std::string(name) + "' (fastddsgen without -typeros2?)");
  }
  if (ts.register_type(&p) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("cannot register DDS type " + std::string(name));
  }
}

rtps::Locator_t udpPeer(const std::string& address) {
  in_addr parsed{};
  if (inet_pton(AF_INET, address.c_str(), &parsed) != 1) {
    throw std::invalid_argument("initial peer '" + address + "' is not an IPv4 address");
  }
  rtps::Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  loc.port = 0;  // 0: Fast DDS tries the well-known discovery ports of the domain
  eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, address);
  return loc;
}

bool write(fdds::DataWriter* writer, void* sample) {
  return writer->write(sample);
}

}  // namespace

std::int64_t systemNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void PosePublisher::ParticipantDeleter::operator()(fdds::DomainParticipant* p) const {
  p->delete_contained_entities();
  factory().delete_participant(p);
}

PosePublisher::PosePublisher(const PublisherConfig& config)
    : config_(config), topics_(topicNames(config.ns, config.vehicle)) {
  if (config.domain_id > 232) {
    throw std::invalid_argument("DDS domain id " + std::to_string(config.domain_id) +
                                " out of range 0..232");
  }
  if (config.fix_deadline_s < 0 || !(config.fix_liveliness_lease_s > 0)) {
    throw std::invalid_argument("fix deadline must be >= 0 s and liveliness lease > 0 s");
  }
  if (!config.xml_profiles_file.empty() &&
      factory().load_XML_profiles_file(config.xml_profiles_file) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("cannot load Fast DDS XML profiles '" + config.xml_profiles_file +
                             "'");
  }

  fdds::DomainParticipantQos pqos = factory().get_default_participant_qos();
  pqos.name(config.participant_name);
  if (config.udp_only || !config.interface_whitelist.empty()) {
    pqos.transport().use_builtin_transports = false;
    pqos.transport().user_transports.clear();
    // An empty whitelist means every interface, 127.0.0.1 included.
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    for (const std::string& a : config.interface_whitelist) {
      in_addr parsed{};
      if (inet_pton(AF_INET, a.c_str(), &parsed) != 1) {
        throw std::invalid_argument("interface '" + a + "' is not an IPv4 address");
      }
      udp->interfaceWhiteList.push_back(a);
    }
    pqos.transport().user_transports.push_back(udp);
    if (!config.udp_only) {  // keep the builtin shared memory beside the restricted UDP
      pqos.transport().user_transports.push_back(
          std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    }
  }
  if (!config.initial_peers.empty()) {
    auto& peers = pqos.wire_protocol().builtin.initialPeersList;
    peers.clear();
    for (const std::string& a : config.initial_peers) peers.push_back(udpPeer(a));
  }
  participant_.reset(factory().create_participant(config.domain_id, pqos));
  if (!participant_) {
    throw std::runtime_error("cannot create DDS participant in domain " +
                             std::to_string(config.domain_id));
  }

  registerType(*participant_, new irpos_msgs::msg::FixPubSubType(), kFixTypeName);
  registerType(*participant_, new irpos_msgs::msg::StatusPubSubType(), kStatusTypeName);
  registerType(*participant_, new geometry_msgs::msg::PoseStampedPubSubType(),
               kPoseStampedTypeName);
  registerType(*participant_, new geometry_msgs::msg::PoseWithCovarianceStampedPubSubType(),
               kPoseWithCovarianceStampedTypeName);

  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (publisher_ == nullptr) throw std::runtime_error("cannot create DDS publisher");

  auto makeWriter = [&](const std::string& topic_name, std::string_view type,
                        const fdds::DataWriterQos& qos) {
    fdds::Topic* topic =
        participant_->create_topic(topic_name, std::string(type), fdds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) throw std::runtime_error("cannot create DDS topic " + topic_name);
    fdds::DataWriter* w = publisher_->create_datawriter(topic, qos);
    if (w == nullptr) throw std::runtime_error("cannot create DDS writer on " + topic_name);
    return w;
  };

  const fdds::DataWriterQos ros = rosDefaultWriterQos(*publisher_);
  fdds::DataWriterQos fix_qos = ros;
  if (config.fix_deadline_s > 0)
    fix_qos.deadline().period = eprosima::fastrtps::Duration_t(config.fix_deadline_s);
  fix_qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  fix_qos.liveliness().lease_duration =
      eprosima::fastrtps::Duration_t(config.fix_liveliness_lease_s);
  // Asserted at half the lease so one late announcement does not lose liveliness.
  fix_qos.liveliness().announcement_period =
      eprosima::fastrtps::Duration_t(config.fix_liveliness_lease_s / 2);

  fix_writer_ = makeWriter(topics_.fix, kFixTypeName, fix_qos);
  pose_writer_ = makeWriter(topics_.pose, kPoseStampedTypeName, ros);
  pose_cov_writer_ = makeWriter(topics_.pose_cov, kPoseWithCovarianceStampedTypeName, ros);
  status_writer_ = makeWriter(topics_.status, kStatusTypeName, ros);
}

PosePublisher::~PosePublisher() = default;

bool PosePublisher::publish(const vision::Fix& fix, std::int64_t stamp_ns) {
  const builtin_interfaces::msg::Time stamp = toTime(stamp_ns);
  irpos_msgs::msg::Fix fix_msg = toFixMsg(fix, config_.frame_id, stamp);
  bool ok = write(fix_writer_, &fix_msg);
  if (fix.valid()) {
    geometry_msgs::msg::PoseStamped pose = toPoseStamped(fix, config_.frame_id, stamp);
    ok = write(pose_writer_, &pose) && ok;
    geometry_msgs::msg::PoseWithCovarianceStamped pose_cov =
        toPoseWithCovarianceStamped(fix, config_.frame_id, stamp);
    ok = write(pose_cov_writer_, &pose_cov) && ok;
  }
  return ok;
}

bool PosePublisher::publish(const vision::Fix& fix) {
  return publish(fix, systemNowNs());
}

bool PosePublisher::publishStatus(const ServiceStatus& status) {
  irpos_msgs::msg::Status msg = toStatusMsg(status, "", toTime(systemNowNs()));
  return write(status_writer_, &msg);
}

namespace {

int matched(fdds::DataWriter* w) {
  fdds::PublicationMatchedStatus s;
  w->get_publication_matched_status(s);
  return s.current_count;
}

}  // namespace

PosePublisher::Subscriptions PosePublisher::subscriptions() const {
  return {matched(fix_writer_), matched(pose_writer_), matched(pose_cov_writer_),
          matched(status_writer_)};
}

}  // namespace irpos::dds
