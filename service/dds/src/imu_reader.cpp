#include "irpos/dds/imu_reader.hpp"

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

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
    : listener_(std::make_unique<Listener>(std::move(handler))),
      // A best-effort reader matches best-effort writers (MAVROS, rclcpp::SensorDataQoS) and
      // reliable ones alike; only the newest attitude matters.
      subscription_(participant, new sensor_msgs::msg::ImuPubSubType(), topic, 1,
                    Delivery::kBestEffort, listener_.get()) {}

ImuReader::~ImuReader() = default;

}  // namespace irpos::dds
