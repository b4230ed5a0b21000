// The body estimate as the MAVLink link takes it: irpos_msgs/BodyState without DDS (the binary
// converts; the library and its tests need no DDS).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>

namespace irpos::mavlink {

struct BodySample {
  std::int64_t stamp_ns = 0;       // exposure time, system clock (Unix epoch), ns
  std::int64_t received_ns = 0;    // steady clock, when the reader took the sample
  bool valid = false;              // status OK: pose (and velocity, if velocity_valid) usable
  std::uint8_t reset_counter = 0;  // +1 (mod 256) on every estimate restart
  std::int8_t quality = -1;        // 0..100, -1 when invalid
  Eigen::Vector3d position_enu = Eigen::Vector3d::Zero();  // body origin in world ENU, m
  // Rotation body (REP-103 FLU) -> world (ENU).
  Eigen::Quaterniond world_from_body = Eigen::Quaterniond::Identity();
  // Row-major 6x6 of (x, y, z, rotation about world X, Y, Z), ENU: m^2, rad^2.
  std::array<double, 36> pose_covariance{};
  Eigen::Vector3d velocity_enu = Eigen::Vector3d::Zero();  // world frame, m/s
  std::array<double, 9> velocity_covariance{};             // row-major 3x3, world, (m/s)^2
  bool velocity_valid = false;                             // the filter has seen two fixes
};

}  // namespace irpos::mavlink
