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
#include "irpos/body/estimator.hpp"
#include "irpos/dds/body_convert.hpp"
#include "irpos/dds/convert.hpp"
#include "irpos/dds/foreign_writers.hpp"
#include "irpos/dds/participant.hpp"
#include "irpos/dds/topic.hpp"
#include "irpos/dds/topics.hpp"
#include "irpos/vision/fix.hpp"
#include "irpos_msgs/msg/BodyStatePubSubTypes.h"
#include "irpos_msgs/msg/FixPubSubTypes.h"
#include "irpos_msgs/msg/SiteMapPubSubTypes.h"
#include "irpos_msgs/msg/StatusPubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "px4_msgs/msg/VehicleOdometryPubSubTypes.h"
#include "tf2_msgs/msg/TFMessagePubSubTypes.h"

namespace irpos::dds {

// The vehicle body's outputs (issue #14): irpos/body always; the others by switch.
struct BodyOutputs {
  std::string body_frame_id = "base_link";     // child_frame_id (vehicle.body_frame_id)
  bool odom = true;                            // irpos/odom (odometry.enable)
  bool tf = false;                             // /tf (odometry.tf)
  bool px4 = false;                            // PX4's vehicle_visual_odometry (px4.enable)
  std::string px4_ns;                          // PX4 namespace (px4.namespace), empty: none
  Px4PoseFrame px4_frame = Px4PoseFrame::Frd;  // px4.pose_frame
};

struct PublisherConfig {
  // Domain, XML profiles, transports and peers of the participant (participant.hpp).
  ParticipantConfig participant;
  std::string ns = "irpos";             // topic namespace (see topicNames)
  std::string vehicle;                  // vehicle name prefixed to the namespace, empty: none
  std::string frame_id = "world";       // header.frame_id of every pose and fix
  double fix_deadline_s = 0.1;          // offered deadline on the fix topic, seconds (0: none)
  double fix_liveliness_lease_s = 0.1;  // automatic liveliness lease on the fix topic, seconds
  BodyOutputs body;                     // the vehicle body's topics
};

// QoS: every writer but irpos/site's has the ROS 2 default (reliable, volatile, keep-last 10);
// irpos/site is latched (reliable, transient-local, keep-last 1, qos.hpp). The fix writer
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

  // The body estimate of a frame: irpos/body always; irpos/odom, /tf and PX4's topic (each if
  // on) only for a valid fix. stamp_ns as for publish() (the exposure, ROS clock); PX4's
  // timestamp is now, its timestamp_sample stamp_ns, both in microseconds. False if a write
  // failed.
  bool publishBody(const body::BodyEstimate& estimate, std::int64_t stamp_ns);

  // Writes irpos/status, stamped with now on the system clock.
  bool publishStatus(const ServiceStatus& status);

  // Writes irpos/site (toSiteMapMsg), stamped with now on the system clock: once per run, before
  // the first fix. The topic is latched (latchedWriterQos): readers that join later still get
  // this map; a second call replaces it. Throws std::invalid_argument for an id off the wire.
  bool publishSite(const vision::SiteMap& site);

  const TopicNames& topics() const { return topics_; }
  // PX4's topic name (px4VisualOdometryTopic), whether or not it is on.
  const std::string& px4Topic() const { return px4_topic_; }
  // The participant, for the service's other entities on it (CanStatusReader); they must be
  // deleted before this publisher.
  eprosima::fastdds::dds::DomainParticipant& participant() { return *participant_; }
  // Readers currently matched with each writer (what the writer side knows).
  struct Subscriptions {
    int fix = 0;       // on topics().fix
    int pose = 0;      // on topics().pose
    int pose_cov = 0;  // on topics().pose_cov
    int status = 0;    // on topics().status
    int body = 0;      // on topics().body
    int odom = 0;      // on topics().odom (0 when off)
    int tf = 0;        // on /tf (0 when off)
    int px4 = 0;       // on PX4's topic (0 when off)
    int site = 0;      // on topics().site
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
  std::optional<TopicWriter<irpos_msgs::msg::SiteMapPubSubType>> site_writer_;  // latched
  BodyFrames body_frames_;
  std::string px4_topic_;
  std::optional<TopicWriter<irpos_msgs::msg::BodyStatePubSubType>> body_writer_;
  std::optional<TopicWriter<nav_msgs::msg::OdometryPubSubType>> odom_writer_;
  std::optional<TopicWriter<tf2_msgs::msg::TFMessagePubSubType>> tf_writer_;
  std::optional<TopicWriter<px4_msgs::msg::VehicleOdometryPubSubType>> px4_writer_;
};

}  // namespace irpos::dds
