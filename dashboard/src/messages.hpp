// The JSON messages of /ws and /api/status (formats in dashboard/README.md). Pure functions, so
// the formats are tested without a server.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "irpos/dashboard/dashboard.hpp"

namespace irpos::dashboard {

// What a fix message carries, copied out of the Fix on the vision thread (small, no heap).
struct FixRecord {
  std::uint64_t seq = 0;      // source frame sequence number
  std::int64_t stamp_ns = 0;  // capture time, system clock, ns since the epoch
  vision::FixStatus status = vision::FixStatus::NoLeds;  // why there is (no) fix
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // camera position, world frame, m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // world_from_camera
  double range_m = 0;                                               // tripod origin to camera, m
  std::uint8_t led_set = vision::kNoLedSet;  // LED set of the pose (site map id), none: 255
  // The second set of a pose solved jointly from two sets' LEDs (Fix::joint_led_set), none: 255.
  std::uint8_t joint_led_set = vision::kNoLedSet;
  int leds_in_pose = 0;  // LEDs the pose rests on: 3 from one set, 6 from two, 0 without a pose
  Eigen::Vector3d sigma_m = Eigen::Vector3d::Zero();  // sqrt of the covariance diagonal, m
  double residual_px = 0;                             // RMS reprojection error, pixels
  std::array<Eigen::Vector2d, 3> image_points_px{};   // A, B, C (right, front, left), px
  double latency_ms = 0;                   // capture to hand-over to the dashboard, milliseconds
  double processing_ms = 0;                // the pipeline's time for this frame, milliseconds
  std::optional<Eigen::Vector3d> truth_m;  // simulator's true camera position, m
};

FixRecord toFixRecord(const FrameView& frame, std::int64_t now_system_ns);

// Lower-case status name, e.g. "ok", "no_leds" (vision::toString, lower-cased).
std::string statusName(vision::FixStatus status);

// Everything the status message needs, gathered by State.
struct StatusFigures {
  app::StatsSnapshot stats;                         // the service's rates and drops
  app::SourceStatus source;                         // camera state and last error
  std::map<std::string, std::uint64_t> fix_counts;  // status name -> fixes seen
  int mjpeg_clients = 0;                            // MJPEG streams open
  int ws_clients = 0;                               // WebSocket clients open
  int foxglove_clients = 0;                         // Foxglove clients open (/foxglove)
  std::optional<CanStatus> can;                     // nullopt: "can": null
  double can_age_s = 0;                             // since the CAN status was set, s
};

// Seconds since the epoch with 6 decimals, as ustreamer's X-Timestamp: "1700000000.123456".
std::string timestampText(std::int64_t stamp_ns);

// q / |q| without overflow or underflow (scaled by its largest component first, so
// (1e300, 1e300, 0, 0) stays a 90° rotation); nullopt when it has no direction (zero, NaN,
// inf). fixJson sends nullopt as "orientation_q": null and the fix as not valid.
std::optional<Eigen::Quaterniond> unitQuaternion(const Eigen::Quaterniond& q);

std::string helloJson(const SceneInfo& scene);
std::string fixJson(const FixRecord& fix);
std::string statusJson(const StatusFigures& figures);

}  // namespace irpos::dashboard
