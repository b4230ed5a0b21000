// The MAVLink messages irpos-mavlink sends and reads (common.xml), each as a struct in the spec's
// units and a payload writer/reader in MAVLink 2 wire order: fields sorted by type size, largest
// first (stable within a size), extension fields last in declaration order, little-endian.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "irpos/mavlink/frame.hpp"

namespace irpos::mavlink {

// Message ids, CRC_EXTRA and payload lengths (base fields, with extensions) from common.xml.
inline constexpr MessageSpec kHeartbeat{0, 50, 9, 9};
inline constexpr MessageSpec kSetGpsGlobalOrigin{48, 41, 13, 21};
inline constexpr MessageSpec kVisionPositionEstimate{102, 158, 32, 117};
inline constexpr MessageSpec kTimesync{111, 34, 16, 18};
inline constexpr MessageSpec kOdometry{331, 91, 230, 233};
inline constexpr std::array<MessageSpec, 5> kKnownMessages{
    kHeartbeat, kSetGpsGlobalOrigin, kVisionPositionEstimate, kTimesync, kOdometry};

// Enum values used here (common.xml / minimal.xml).
inline constexpr std::uint8_t kMavTypeOnboardController = 18;  // MAV_TYPE_ONBOARD_CONTROLLER
inline constexpr std::uint8_t kMavAutopilotInvalid = 8;        // MAV_AUTOPILOT_INVALID
inline constexpr std::uint8_t kMavStateStandby = 3;            // MAV_STATE_STANDBY
inline constexpr std::uint8_t kMavStateActive = 4;             // MAV_STATE_ACTIVE
inline constexpr std::uint8_t kMavStateCritical = 5;           // MAV_STATE_CRITICAL
inline constexpr std::uint8_t kMavFrameLocalFrd = 20;          // MAV_FRAME_LOCAL_FRD
inline constexpr std::uint8_t kMavFrameBodyFrd = 12;           // MAV_FRAME_BODY_FRD
inline constexpr std::uint8_t kMavEstimatorTypeVision = 2;     // MAV_ESTIMATOR_TYPE_VISION
inline constexpr std::uint8_t kMavCompIdVio = 197;  // MAV_COMP_ID_VISUAL_INERTIAL_ODOMETRY
inline constexpr std::uint8_t kMavlinkVersion = 3;  // HEARTBEAT.mavlink_version

// HEARTBEAT (#0): "I am here", 1 Hz.
struct Heartbeat {
  std::uint32_t custom_mode = 0;                   // autopilot-specific, 0 for us
  std::uint8_t type = kMavTypeOnboardController;   // MAV_TYPE
  std::uint8_t autopilot = kMavAutopilotInvalid;   // MAV_AUTOPILOT: not a flight controller
  std::uint8_t base_mode = 0;                      // MAV_MODE_FLAG bits
  std::uint8_t system_status = kMavStateStandby;   // MAV_STATE
  std::uint8_t mavlink_version = kMavlinkVersion;  // always 3
};

// TIMESYNC (#111): a request has tc1 = 0 and ts1 = the sender's time; the answer carries the
// answerer's time in tc1 and the request's ts1 back. Nanoseconds.
struct Timesync {
  std::int64_t tc1 = 0;               // answerer's time, ns (0 in a request)
  std::int64_t ts1 = 0;               // requester's time, ns
  std::uint8_t target_system = 0;     // extension: who the answer is for (0: broadcast)
  std::uint8_t target_component = 0;  // extension
};

// ODOMETRY (#331): pose, velocity, covariances; see ned.hpp for how ours are filled.
struct Odometry {
  std::uint64_t time_usec = 0;                        // exposure time, µs
  float x = 0, y = 0, z = 0;                          // position in frame_id, m
  std::array<float, 4> q{1, 0, 0, 0};                 // w x y z: rotation child (body) -> frame_id
  float vx = 0, vy = 0, vz = 0;                       // velocity in child_frame_id, m/s
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;  // rad/s
  std::array<float, 21> pose_covariance{};            // upper triangle, row-major, (x y z r p y)
  std::array<float, 21> velocity_covariance{};        // upper triangle, row-major
  std::uint8_t frame_id = kMavFrameLocalFrd;          // MAV_FRAME of the pose
  std::uint8_t child_frame_id = kMavFrameBodyFrd;     // MAV_FRAME of the velocity
  std::uint8_t reset_counter = 0;                     // extension: +1 on every estimate restart
  std::uint8_t estimator_type = kMavEstimatorTypeVision;  // extension: MAV_ESTIMATOR_TYPE
  std::int8_t quality = 0;  // extension: 0..100 %, -1: failed, 0: unknown
};

// VISION_POSITION_ESTIMATE (#102): the older stacks' vision message (local NED).
struct VisionPositionEstimate {
  std::uint64_t usec = 0;              // exposure time, µs
  float x = 0, y = 0, z = 0;           // position, m, NED
  float roll = 0, pitch = 0, yaw = 0;  // rad, ZYX Euler angles of body FRD in NED
  std::array<float, 21> covariance{};  // extension: as Odometry::pose_covariance
  std::uint8_t reset_counter = 0;      // extension
};

// SET_GPS_GLOBAL_ORIGIN (#48): where the local frame's origin is on Earth (needed by ArduPilot
// and PX4 to fly in modes that need a global position with vision only).
struct SetGpsGlobalOrigin {
  std::int32_t latitude = 0;       // degE7 (WGS84)
  std::int32_t longitude = 0;      // degE7
  std::int32_t altitude = 0;       // mm above mean sea level
  std::uint8_t target_system = 0;  // the flight controller's system id
  std::uint64_t time_usec = 0;     // extension, µs; 0: unknown
};

// Full payloads (spec.max_length bytes; encodeFrame truncates).
std::vector<std::uint8_t> payloadOf(const Heartbeat& m);
std::vector<std::uint8_t> payloadOf(const Timesync& m);
std::vector<std::uint8_t> payloadOf(const Odometry& m);
std::vector<std::uint8_t> payloadOf(const VisionPositionEstimate& m);
std::vector<std::uint8_t> payloadOf(const SetGpsGlobalOrigin& m);

// Readers of received frames; nullopt for another message id.
std::optional<Heartbeat> readHeartbeat(const Frame& f);
std::optional<Timesync> readTimesync(const Frame& f);

}  // namespace irpos::mavlink
