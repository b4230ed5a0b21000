#include "irpos/dds/imu_reader.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <stdexcept>

#include "irpos/dds/qos.hpp"
#include "irpos/dds/sample_listener.hpp"
#include "irpos/dds/topic.hpp"
#include "sensor_msgs/msg/ImuPubSubTypes.h"

namespace irpos::dds {

namespace fdds = eprosima::fastdds::dds;

ImuSample toImuSample(const sensor_msgs::msg::Imu& m) {
  ImuSample s;
  const auto& q = m.orientation();
  s.world_from_body = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
  s.orientation_covariance = m.orientation_covariance();
  s.stamp_ns = static_cast<std::int64_t>(m.header().stamp().sec()) * 1'000'000'000 +
               static_cast<std::int64_t>(m.header().stamp().nanosec());
  return s;
}

class ImuReader::Listener final : public SampleListener<sensor_msgs::msg::ImuPubSubType> {
 public:
  explicit Listener(Handler handler) : handler_(std::move(handler)) {}

  void onSample(const sensor_msgs::msg::Imu& m, const fdds::SampleInfo&) override {
    handler_(toImuSample(m));
  }

 private:
  Handler handler_;
};

ImuReader::ImuReader(fdds::DomainParticipant& participant, const std::string& topic,
                     Handler handler)
    : participant_(participant), listener_(std::make_unique<Listener>(std::move(handler))) {
  subscriber_ = participant_.create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (subscriber_ == nullptr) {
    throw std::runtime_error("cannot create the DDS subscriber for " + topic);
  }
  try {
    // A best-effort reader matches best-effort writers (MAVROS, rclcpp::SensorDataQoS) and
    // reliable ones; a reliable reader would not match the former.
    fdds::DataReaderQos qos = rosDefaultReaderQos(*subscriber_, 1);
    qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    makeReader<sensor_msgs::msg::ImuPubSubType>(participant_, *subscriber_, topic, qos,
                                                listener_.get());
    topic_ = dynamic_cast<fdds::Topic*>(participant_.lookup_topicdescription(topic));
  } catch (...) {
    participant_.delete_subscriber(subscriber_);
    throw;
  }
}

ImuReader::~ImuReader() {
  // The reader first (no more listener calls), then what it used; the listener goes last.
  subscriber_->delete_contained_entities();
  participant_.delete_subscriber(subscriber_);
  if (topic_ != nullptr) participant_.delete_topic(topic_);
}

}  // namespace irpos::dds
