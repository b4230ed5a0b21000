// ImuReader: the vehicle's IMU (ROS 2 sensor_msgs/Imu, e.g. MAVROS's /mavros/imu/data) read on
// the service's own participant, for the vision core's attitude prior (runtime::AttitudeFeed
// turns a sample into gravity in the camera frame).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "irpos/dds/topic.hpp"

namespace sensor_msgs::msg {
class Imu;
}  // namespace sensor_msgs::msg

namespace irpos::dds {

// What the service takes from one sensor_msgs/Imu sample, unchecked
// (idl/sensor_msgs/msg/Imu.idl has the meaning of every field).
struct ImuSample {
  // world_from_body rotation as received (not normalised; may be zero or NaN in a bad message).
  Eigen::Quaterniond world_from_body{0, 0, 0, 0};
  // Row-major 3x3 covariance of the rotation about X, Y, Z, rad^2; [0] = -1: no orientation.
  std::array<double, 9> orientation_covariance{};
  std::int64_t stamp_ns = 0;  // header.stamp on the ROS clock (= system clock), nanoseconds
};

ImuSample toImuSample(const sensor_msgs::msg::Imu& message);

class ImuReader {
 public:
  // Each sample; called on a Fast DDS thread, so it must not block.
  using Handler = std::function<void(const ImuSample&)>;

  // Subscribes to the DDS topic `topic` (e.g. "rt/mavros/imu/data") on `participant`, which must
  // outlive this. Best effort, keep-last 1: matches MAVROS's sensor-data QoS and reliable
  // writers alike; only the newest attitude matters. Throws std::runtime_error naming the topic.
  ImuReader(eprosima::fastdds::dds::DomainParticipant& participant, const std::string& topic,
            Handler handler);
  ~ImuReader();
  ImuReader(const ImuReader&) = delete;
  ImuReader& operator=(const ImuReader&) = delete;

 private:
  class Listener;
  std::unique_ptr<Listener> listener_;  // outlives subscription_'s reader (declared first)
  Subscription subscription_;
};

}  // namespace irpos::dds
