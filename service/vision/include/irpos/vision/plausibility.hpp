// Stage 7: is the pose "probable and possible" (the paper)? A pose that fails is reported as
// Implausible, never as a fix.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>

namespace irpos::vision {

struct PlausibilityParams {
  Eigen::Vector3d volume_min_m{0.2, -15.0, -3.0};  // flight volume, world frame, lower corner
  Eigen::Vector3d volume_max_m{25.0, 15.0, 5.0};   // upper corner
  double max_speed_mps = 8.0;     // faster than this against the last fix is implausible
  double speed_window_s = 0.5;    // the last fix counts for the speed check this long
  double max_residual_px = 1.5;   // RMS reprojection error bound, pixels
  double max_position_sigma_m = 2.0;  // sqrt of the largest covariance eigenvalue bound, metres
};

std::string validate(const PlausibilityParams& params);

struct PreviousFix {
  Eigen::Vector3d position_m;  // world frame
  std::int64_t stamp_ns;       // capture time
};

struct PlausibilityInput {
  Eigen::Vector3d position_m;          // world frame
  std::int64_t stamp_ns;               // capture time
  double residual_px;                  // RMS reprojection error
  double max_position_sigma_m;         // sqrt of the largest covariance eigenvalue
};

// nullopt if plausible, otherwise why not (static text).
std::optional<std::string_view> checkPlausibility(const PlausibilityInput& candidate,
                                                  const std::optional<PreviousFix>& previous,
                                                  const PlausibilityParams& params);

}  // namespace irpos::vision
