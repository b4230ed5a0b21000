// The pipeline's output for one frame: a position fix or the reason there is none.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string_view>

namespace irpos::vision {

// Stable numeric codes: they go on the wire (DDS, CAN) unchanged.
enum class FixStatus : std::uint8_t {
  Ok = 0,            // valid fix
  NoLeds = 1,        // no bright peak: nothing that could be an LED
  Saturated = 2,     // the frame is mostly saturated (flash, lamp in view)
  NoTriplet = 3,     // bright blobs, but no three with the LEDs' size and geometry
  Ambiguous = 4,     // two different triples fit about equally well
  NoSolution = 5,    // the resection did not converge to an admissible pose
  Implausible = 6,   // a pose, but outside the flight volume, too fast or a poor fit
  BadInput = 7,      // the frame itself is unusable (empty, wrong type or size)
  TooManyBlobs = 8,  // so many bright regions that the frame is noise, not LEDs
};

std::string_view toString(FixStatus status);

// Fix::led_set when no LED set is known: no pose, or which set is in view cannot be known.
inline constexpr std::uint8_t kNoLedSet = 255;

// Wall-clock time spent per stage on this frame, microseconds.
struct StageTimings {
  double threshold_us = 0;     // histogram threshold
  double blobs_us = 0;         // connected components and centroids
  double triplet_us = 0;       // LED triple selection
  double undistort_us = 0;     // undistortion of the three centres (undistortPoint)
  double resection_us = 0;     // Newton (and AP3P cross-check / fallback)
  double pose_us = 0;          // orientation, covariance, residual
  double plausibility_us = 0;  // plausibility checks
  double total_us = 0;         // the whole frame, including the above
};

struct Fix {
  FixStatus status = FixStatus::NoLeds;
  std::string_view detail;     // why, for a non-Ok status (static text)
  std::uint64_t sequence = 0;  // the source's frame sequence number
  std::int64_t stamp_ns = 0;   // the source's capture timestamp, nanoseconds

  // Valid when status is Ok (and also filled for Implausible, for diagnosis):
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // camera optical centre, world frame
  // world_from_camera rotation of the camera optical frame (x right, y down, z forward).
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Matrix3d position_cov_m2 = Eigen::Matrix3d::Zero();  // position covariance, world, m^2
  // Worst-direction 1-sigma of the position: sqrt of position_cov_m2's largest eigenvalue, metres.
  double position_sigma_m = 0;
  double residual_px = 0;  // RMS reprojection error of the three LEDs with the full pose, pixels
  double range_m = 0;      // distance from the tripod origin to the camera, metres
  // The id of the LED set (site map, site.hpp) the pose is resected from; kNoLedSet without a
  // pose or when the set cannot be known. With no site map the one tripod is set 0.
  std::uint8_t led_set = kNoLedSet;
  // Several LED sets in view (site.hpp): the id of the set whose LEDs were solved jointly with
  // led_set's (the second one; kNoLedSet when the pose is led_set's three LEDs alone), and how
  // many LEDs the pose rests on (3 per set: 3 from one set, 6 from two; 0 without a pose).
  // position_cov_m2, position_sigma_m and residual_px are then of all those LEDs.
  std::uint8_t joint_led_set = kNoLedSet;
  std::uint8_t leds_in_pose = 0;

  // Detector output (valid from NoTriplet on):
  std::array<cv::Point2d, 3> image_points_px{};  // centroids of A, B, C, distorted pixels
  std::array<double, 3> blob_radius_px{};        // radii of the blobs taken for A, B, C, pixels
  // Covariance of each of those blobs' pixel area (Blob::area_cov_px2: xx, yy, xy), pixels^2.
  std::array<std::array<double, 3>, 3> blob_area_cov_px2{};
  int threshold_dn = 0;            // binarisation threshold used
  int background_dn = 0;           // background level found
  int blob_count = 0;              // bright regions found
  bool tracking = false;           // found by the tracking search near the last fix
  int newton_iterations = 0;       // Newton steps of the final resection
  double p3p_disagreement_m = -1;  // |Newton - matching AP3P solution|, -1 if not checked
  StageTimings timings;

  bool valid() const { return status == FixStatus::Ok; }
};

}  // namespace irpos::vision
