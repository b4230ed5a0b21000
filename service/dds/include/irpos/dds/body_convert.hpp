// Pure conversions from the body estimate (irpos_body) to the DDS messages of issue #14:
// irpos_msgs/BodyState (every frame), nav_msgs/Odometry and tf2_msgs/TFMessage (valid fixes, ROS
// conventions), px4_msgs/VehicleOdometry (valid fixes, NED/FRD, PX4 conventions).
//
// Covariances: the pose block is body::BodyPose::covariance (world axes; the orientation block
// is the "unknown" 1e6 rad^2 while the vision core estimates none). Odometry's twist is in the
// child (body) frame as ROS wants it: the world velocity turned by the body orientation, its
// covariance likewise; angular velocity is not estimated: 0 with 1e6 (rad/s)^2 on the diagonal.
// PX4: unknown values are NaN (PX4's convention): the orientation variance, angular velocity,
// and the velocity while the filter has none.
#pragma once

#include <cstdint>
#include <string>

#include "builtin_interfaces/msg/Time.h"
#include "geometry_msgs/msg/PoseWithCovarianceStamped.h"
#include "irpos/body/estimator.hpp"
#include "irpos_msgs/msg/BodyState.h"
#include "nav_msgs/msg/Odometry.h"
#include "px4_msgs/msg/VehicleOdometry.h"
#include "tf2_msgs/msg/TFMessage.h"

namespace irpos::dds {

struct BodyFrames {
  std::string world = "world";     // header.frame_id: the world frame (dds.frame_id)
  std::string body = "base_link";  // child_frame_id: the body frame (vehicle.body_frame_id)
};

// Every frame, whatever its status (status, quality -1 and velocity_valid false say what holds).
irpos_msgs::msg::BodyState toBodyStateMsg(const body::BodyEstimate& estimate,
                                          const BodyFrames& frames,
                                          const builtin_interfaces::msg::Time& stamp);

// For a valid fix. twist: zero with the "unknown" variance until the velocity is valid.
nav_msgs::msg::Odometry toOdometryMsg(const body::BodyEstimate& estimate, const BodyFrames& frames,
                                      const builtin_interfaces::msg::Time& stamp);

// For a valid fix: the body pose with its covariance (what Odometry's pose carries), for the
// Foxglove channel and MCAP recordings (service/channels); no DDS topic of its own.
geometry_msgs::msg::PoseWithCovarianceStamped toBodyPoseMsg(
    const body::BodyEstimate& estimate, const BodyFrames& frames,
    const builtin_interfaces::msg::Time& stamp);

// For a valid fix: one transform world -> body.
tf2_msgs::msg::TFMessage toTfMessage(const body::BodyEstimate& estimate, const BodyFrames& frames,
                                     const builtin_interfaces::msg::Time& stamp);

// PX4's pose frame: world-fixed FRD with an arbitrary heading (our world's y axis is its x), or
// NED when the world's y axis points to true north. The numbers are the same (body/ned.hpp).
enum class Px4PoseFrame : std::uint8_t { Frd, Ned };

// For a valid fix. `timestamp_us`: now, `sample_us`: the exposure, both microseconds.
px4_msgs::msg::VehicleOdometry toVehicleOdometryMsg(const body::BodyEstimate& estimate,
                                                    Px4PoseFrame frame, std::uint64_t timestamp_us,
                                                    std::uint64_t sample_us);

}  // namespace irpos::dds
