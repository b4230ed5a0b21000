// PosePublisher: one DDS participant publishing the vision core's fixes and the service's
// health on the ROS 2-compatible topics of topics.hpp.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "irpos/dds/convert.hpp"
#include "irpos/dds/topics.hpp"
#include "irpos/vision/fix.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class Publisher;
class DataWriter;
}  // namespace eprosima::fastdds::dds

namespace irpos::dds {

struct PublisherConfig {
  std::uint32_t domain_id = 0;     // DDS domain (ROS_DOMAIN_ID), 0..232
  std::string ns = "irpos";        // topic namespace (see topicNames)
  std::string vehicle;             // vehicle name prefixed to the namespace, empty for none
  std::string frame_id = "world";  // header.frame_id of every pose and fix
  // Shared-memory transport off, one UDPv4 transport on every interface (loopback included):
  // for hosts and containers where SHM does not reach the reader, and for loopback tests.
  bool udp_only = false;
  // IPv4 addresses of the interfaces UDP may use, empty for all. Fast DDS announces only
  // non-loopback addresses unless told otherwise, so a reader bound to lo alone (Cyclone with
  // NetworkInterface 127.0.0.1, ROS_LOCALHOST_ONLY) needs {"127.0.0.1"} here.
  std::vector<std::string> interface_whitelist;
  // IPv4 addresses of unicast discovery peers (e.g. "127.0.0.1" where lo has no multicast). When
  // set they replace the default multicast discovery peer; add "239.255.0.1" to keep it.
  std::vector<std::string> initial_peers;
  // Fast DDS XML profiles loaded before the participant is made (empty: none; Fast DDS still
  // reads FASTRTPS_DEFAULT_PROFILES_FILE). The default profiles are the base QoS; the settings
  // above and the topic QoS below are applied on top.
  std::string xml_profiles_file;
  double fix_deadline_s = 0.1;             // offered deadline on the fix topic, seconds (0: none)
  double fix_liveliness_lease_s = 0.1;     // automatic liveliness lease on the fix topic, seconds
  std::string participant_name = "irpos";  // DDS participant name (shown by discovery tools)
};

// QoS: every writer has the ROS 2 default (reliable, volatile, keep-last 10). The fix writer
// also offers a deadline and an automatic liveliness lease (asserted every lease / 2), so a
// reader requesting them learns within about a lease when irpos stops or dies.
// publish() and publishStatus() may be called from different threads (DDS writes are
// thread-safe); the object itself must outlive them.
class PosePublisher {
 public:
  // Creates participant, topics and writers; throws std::runtime_error (what failed) or
  // std::invalid_argument (bad names or values).
  explicit PosePublisher(const PublisherConfig& config);
  ~PosePublisher();
  PosePublisher(const PosePublisher&) = delete;
  PosePublisher& operator=(const PosePublisher&) = delete;

  // Writes irpos/fix always, irpos/pose and irpos/pose_cov only for a valid fix. header.stamp is
  // stamp_ns (nanoseconds since the epoch on the ROS clock), or now on the system clock.
  // False if a write failed.
  bool publish(const vision::Fix& fix, std::int64_t stamp_ns);
  bool publish(const vision::Fix& fix);

  // Writes irpos/status, stamped with now on the system clock.
  bool publishStatus(const ServiceStatus& status);

  const TopicNames& topics() const { return topics_; }
  // The participant, for the service's other entities on it (CanStatusReader); they must be
  // deleted before this publisher.
  eprosima::fastdds::dds::DomainParticipant& participant() { return *participant_; }
  // Readers currently matched with each writer (what the writer side knows).
  struct Subscriptions {
    int fix = 0;       // on topics().fix
    int pose = 0;      // on topics().pose
    int pose_cov = 0;  // on topics().pose_cov
    int status = 0;    // on topics().status
  };
  Subscriptions subscriptions() const;

 private:
  struct ParticipantDeleter {
    void operator()(eprosima::fastdds::dds::DomainParticipant* p) const;
  };

  PublisherConfig config_;
  TopicNames topics_;
  // Owns every entity: the deleter deletes the contained publisher, topics and writers first.
  std::unique_ptr<eprosima::fastdds::dds::DomainParticipant, ParticipantDeleter> participant_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;  // owned by participant_
  eprosima::fastdds::dds::DataWriter* fix_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* pose_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* pose_cov_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* status_writer_ = nullptr;
};

// Now on the system clock, nanoseconds since the epoch.
std::int64_t systemNowNs();

}  // namespace irpos::dds
