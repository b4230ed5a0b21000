// The vehicle's attitude into the vision pipeline: a sensor_msgs/Imu sample (dds::ImuReader, on a
// Fast DDS thread) becomes gravity in the camera optical frame on the frames' clock, kept in a
// latest-value slot that the vision thread reads before each frame (Service::run). The DDS thread
// never touches the pipeline.
//
// Frames: the IMU's orientation is world_from_body with world z up (ENU) and the body as REP 103
// (x forward, y left, z up: FLU), as MAVROS publishes it; yaw does not matter, only gravity.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include "irpos/app/config.hpp"
#include "irpos/body/mounting.hpp"
#include "irpos/dds/imu_reader.hpp"
#include "irpos/vision/evidence.hpp"

namespace irpos::runtime {

// How the camera sits on the vehicle, and what an IMU message without a covariance is worth.
struct ImuMounting {
  // Rotation of the camera optical frame (x right, y down, z forward) into the body frame (FLU).
  // Default: level, looking forward along body x.
  Eigen::Quaterniond body_from_camera = body::forwardLookingCamera();
  double default_sigma_rad = 0.035;  // 1-sigma when orientation_covariance is all zero, radians
};

// The camera's rotation on the body is one mounting: attitude.camera_from_body_rpy_deg when set
// (non-zero), else vehicle.body_from_camera (validate() refuses the two set and different).
ImuMounting imuMounting(const app::ServiceConfig& config);

// One sample as the pipeline's attitude, or why it is dropped (static text).
struct AttitudeConversion {
  std::optional<vision::AttitudeObservation> attitude;  // set if the sample is usable
  std::string_view problem;                             // why not, if not
};

// `steady_minus_system_ns`: steady clock minus system clock, measured when the sample arrived.
// The IMU's header stamp is ROS time (the system clock); the frames are stamped on the steady
// clock (live sources, app::steadyNowNs), so the stamp is moved by this offset. Dropped: a
// non-finite or zero quaternion (or one far from unit norm), a non-finite covariance,
// orientation_covariance[0] = -1 (ROS: "no orientation estimate"), a negative roll or pitch
// variance, a zero stamp.
AttitudeConversion toAttitude(const dds::ImuSample& sample, const ImuMounting& mounting,
                              std::int64_t steady_minus_system_ns);

// The feed's counters, for the status topic.
struct AttitudeCounters {
  std::uint64_t samples = 0;   // IMU samples taken as the latest attitude
  std::uint64_t rejected = 0;  // IMU samples dropped as unusable (toAttitude)
  std::uint64_t frames = 0;    // frames processed with a current attitude (Service counts them)
};

class AttitudeFeed {
 public:
  // `topic` names the source in the log line of the first dropped sample.
  AttitudeFeed(ImuMounting mounting, std::string topic);

  // From the DDS thread: converts and keeps the sample (latest wins), or counts it as rejected
  // (the first rejection is logged with its reason, later ones only counted).
  void offer(const dds::ImuSample& sample);
  // From the vision thread: the latest usable attitude, if any arrived.
  std::optional<vision::AttitudeObservation> latest() const;
  // samples and rejected (frames is the Service's).
  AttitudeCounters counters() const;

 private:
  ImuMounting mounting_;
  std::string topic_;
  mutable std::mutex mutex_;
  std::optional<vision::AttitudeObservation> latest_;  // guarded by mutex_
  std::atomic<std::uint64_t> samples_{0};
  std::atomic<std::uint64_t> rejected_{0};
};

// The DDS topic of the attitude: attitude.topic mangled ("/mavros/imu/data" ->
// "rt/mavros/imu/data"), or the instance's own imu topic when it is empty. Throws
// std::invalid_argument for a name validate() refuses.
std::string attitudeDdsTopic(const app::ServiceConfig& config);

}  // namespace irpos::runtime
