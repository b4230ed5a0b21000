// ServicePublisher: irpos-service's DDS participant and its writers: the vision core's fixes
// (irpos/fix, pose, pose_cov) and the service's health (irpos/status) on the ROS 2-compatible
// topics of topics.hpp.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "geometry_msgs/msg/PoseWithCovarianceStampedPubSubTypes.h"
#include "irpos/dds/convert.hpp"
#include "irpos/dds/foreign_writers.hpp"
#include "irpos/dds/participant.hpp"
#include "irpos/dds/topic.hpp"
#include "irpos/dds/topics.hpp"
#include "irpos/vision/fix.hpp"
#include "irpos_msgs/msg/FixPubSubTypes.h"
#include "irpos_msgs/msg/StatusPubSubTypes.h"

namespace irpos::dds {

struct PublisherConfig {
  // Domain, XML profiles, transports and peers of the participant (participant.hpp).
  ParticipantConfig participant;
  std::string ns = "irpos";             // topic namespace (see topicNames)
  std::string vehicle;                  // vehicle name prefixed to the namespace, empty: none
  std::string frame_id = "world";       // header.frame_id of every pose and fix
  double fix_deadline_s = 0.1;          // offered deadline on the fix topic, seconds (0: none)
  double fix_liveliness_lease_s = 0.1;  // automatic liveliness lease on the fix topic, seconds
};

// QoS: every writer has the ROS 2 default (reliable, volatile, keep-last 10). The fix writer
// also offers a deadline and an automatic liveliness lease (asserted every lease / 2), so a
// reader requesting them learns within about a lease when irpos stops or dies.
// publish() and publishStatus() may be called from different threads (DDS writes are
// thread-safe); the object itself must outlive them.
class ServicePublisher {
 public:
  // Creates participant, topics and writers; throws std::runtime_error (what failed) or
  // std::invalid_argument (bad names or values).
  explicit ServicePublisher(const PublisherConfig& config);
  ~ServicePublisher();
  ServicePublisher(const ServicePublisher&) = delete;
  ServicePublisher& operator=(const ServicePublisher&) = delete;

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
  // Writers of these topics in other participants (foreign_writers.hpp); also on irpos/status.
  ForeignWriters foreignWriters() const { return foreign_writers_.snapshot(); }

 private:
  PublisherConfig config_;
  TopicNames topics_;
  ForeignWriterWatch foreign_writers_;  // the participant's listener: outlives it
  // Owns every entity: deleted with their participant, after the writers below.
  ParticipantPtr participant_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;  // owned by participant_
  std::optional<TopicWriter<irpos_msgs::msg::FixPubSubType>> fix_writer_;
  std::optional<TopicWriter<geometry_msgs::msg::PoseStampedPubSubType>> pose_writer_;
  std::optional<TopicWriter<geometry_msgs::msg::PoseWithCovarianceStampedPubSubType>>
      pose_cov_writer_;
  std::optional<TopicWriter<irpos_msgs::msg::StatusPubSubType>> status_writer_;
};

}  // namespace irpos::dds
