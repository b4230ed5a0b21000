// Pure conversions from the vision core's Fix (and the service's health) to the DDS messages.
//
// Conventions:
//  - header.stamp is the caller's stamp on the ROS clock (the service passes the capture time on
//    the system clock); the source's own timestamp travels unchanged in Fix.source_stamp_ns.
//  - The pose is that of the camera optical frame (x right, y down, z forward) in frame_id (the
//    world frame); a consumer wanting the vehicle body needs the camera mounting transform.
//  - PoseWithCovariance: the position block is the Fix's 3x3 position covariance; the vision
//    core estimates no orientation covariance, so the orientation block is diagonal with a large
//    variance (default 1e6 rad^2, the robot_localization convention for "do not trust").
//    REP-145's -1 in element 0 would mark the whole matrix unknown, including the good position
//    block, so it is not used. Cross terms are 0.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "builtin_interfaces/msg/Time.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/PoseWithCovarianceStamped.h"
#include "irpos/vision/fix.hpp"
#include "irpos/vision/site.hpp"
#include "irpos_msgs/msg/Fix.h"
#include "irpos_msgs/msg/SiteMap.h"
#include "irpos_msgs/msg/Status.h"

namespace irpos::dds {

// Variance put on the diagonal of the orientation block of the 6x6 covariance, rad^2.
inline constexpr double kUnknownOrientationVariance = 1e6;

// Nanoseconds since the epoch -> ROS Time (sec = floor(ns / 1e9), nanosec in [0, 1e9)); seconds
// outside int32 saturate (to INT32_MIN / INT32_MAX with nanosec 0 / 999999999).
builtin_interfaces::msg::Time toTime(std::int64_t stamp_ns);
// ROS Time -> nanoseconds since the epoch.
std::int64_t toNanoseconds(const builtin_interfaces::msg::Time& stamp);

// The wire code of a status (equal to the Fix_Constants::STATUS_* values).
std::uint8_t toStatusCode(vision::FixStatus status);

// Every frame's message, whatever the status. `detail` is copied; pose fields are copied as the
// Fix has them (meaningful for Ok and Implausible).
irpos_msgs::msg::Fix toFixMsg(const vision::Fix& fix, std::string_view frame_id,
                              const builtin_interfaces::msg::Time& stamp);

// The inverse of toFixMsg, for subscribers (the CAN bridge): status (a code the vision core does
// not know becomes BadInput), sequence, source stamp, pose, covariance, residual, range, image
// points, blob count and tracking. `detail` stays empty (vision::Fix holds static text only) and
// the stage timings are not restored.
vision::Fix fromFixMsg(const irpos_msgs::msg::Fix& msg);

// The pose of a fix (meant for valid fixes; the caller decides).
geometry_msgs::msg::PoseStamped toPoseStamped(const vision::Fix& fix, std::string_view frame_id,
                                              const builtin_interfaces::msg::Time& stamp);

// The pose with the 6x6 covariance described above.
geometry_msgs::msg::PoseWithCovarianceStamped toPoseWithCovarianceStamped(
    const vision::Fix& fix, std::string_view frame_id, const builtin_interfaces::msg::Time& stamp,
    double orientation_variance_rad2 = kUnknownOrientationVariance);

// The LED sets of a site map (irpos/site): each set's id, pose in the world frame and LEDs in its
// own frame and in the world frame, in map order; header.frame_id is the world frame. Throws
// std::invalid_argument naming the set whose id does not fit the wire (0..kMaxLedSetId).
irpos_msgs::msg::SiteMap toSiteMapMsg(const vision::SiteMap& site, std::string_view frame_id,
                                      const builtin_interfaces::msg::Time& stamp);

// The service's health, as irpos-service measures it (see irpos_msgs/msg/Status.idl).
struct ServiceStatus {
  float frames_in_hz = 0;            // camera frames received per second, last interval
  float frames_out_hz = 0;           // fixes (any status) published per second, last interval
  std::uint64_t frames_dropped = 0;  // frames dropped since start
  std::string camera_state;          // e.g. "streaming", "reconnecting", "stopped"
  std::string last_error;            // last error message, empty if none
  float processing_p50_us = 0;       // median per-frame processing time, microseconds
  float processing_p90_us = 0;       // 90th percentile, microseconds
  float processing_p99_us = 0;       // 99th percentile, microseconds
  double uptime_s = 0;               // time since start, seconds
  std::string version;               // irpos version string
  std::uint64_t recorder_frames_written = 0;  // frames recorded (--record); 0: not recording
  std::uint64_t recorder_frames_dropped = 0;  // frames the recorder dropped (its queue was full)
  std::uint64_t attitude_samples = 0;         // IMU samples taken as the attitude (0: feed off)
  std::uint64_t attitude_rejected = 0;        // IMU samples dropped as unusable
  std::uint64_t attitude_frames = 0;          // frames processed with a current attitude
};

irpos_msgs::msg::Status toStatusMsg(const ServiceStatus& status, std::string_view frame_id,
                                    const builtin_interfaces::msg::Time& stamp);

}  // namespace irpos::dds
