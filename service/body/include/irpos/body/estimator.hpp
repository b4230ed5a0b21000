// BodyEstimator: every frame's camera fix -> the body's pose, velocity, quality and reset counter
// (what irpos/body, irpos/odom, /tf and the flight-controller links publish). Used from one
// thread (the vision thread's sink).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "irpos/body/body_pose.hpp"
#include "irpos/body/mounting.hpp"
#include "irpos/body/quality.hpp"
#include "irpos/body/velocity_filter.hpp"
#include "irpos/vision/fix.hpp"

namespace irpos::body {

struct EstimatorParams {
  Mounting mounting;            // the camera on the vehicle
  VelocityFilterParams filter;  // velocity filter, gate, stale timeout
  QualityParams quality;        // the 0..100 mapping
};

struct BodyEstimate {
  std::uint64_t frame_sequence = 0;  // the fix's source frame sequence number
  std::int64_t source_stamp_ns = 0;  // the fix's capture stamp, source clock, ns
  vision::FixStatus status = vision::FixStatus::NoLeds;  // the fix's status: valid when Ok
  // The body pose of the raw fix (no smoothing); filled as the Fix's pose is (Ok, Implausible).
  BodyPose pose;
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  // body origin velocity, world, m/s
  Eigen::Matrix3d velocity_cov = Eigen::Matrix3d::Zero();  // its covariance, world, (m/s)^2
  bool velocity_valid = false;            // Ok fix and the filter has two fixes of this track
  std::uint8_t reset_counter = 0;         // restarts so far, mod 256
  std::int8_t quality = kInvalidQuality;  // 0..100 for a valid fix, -1 otherwise
  Restart restart = Restart::None;        // what this frame did to the filter

  bool valid() const { return status == vision::FixStatus::Ok; }
  // The velocity in the body frame (FLU), as nav_msgs/Odometry's twist wants it.
  Eigen::Vector3d velocityInBody() const { return pose.orientation.conjugate() * velocity_mps; }
  // Its covariance in the body frame.
  Eigen::Matrix3d velocityCovInBody() const;
};

class BodyEstimator {
 public:
  explicit BodyEstimator(EstimatorParams params = {});

  // Every frame, valid or not, in order. `discontinuity`: the frames do not continue (the source
  // said so, the pipeline was reset): the next valid fix restarts the velocity.
  BodyEstimate update(const vision::Fix& fix, bool discontinuity = false);

  const EstimatorParams& params() const { return params_; }

 private:
  EstimatorParams params_;
  VelocityFilter filter_;
};

}  // namespace irpos::body
