// The 0..100 quality of a fix that MAVLink ODOMETRY and PX4's VehicleOdometry carry (-1: invalid).
//
// Mapping: from the position 1-sigma sigma = sqrt(trace(Cov) / 3) on a log scale between
// best_sigma_m (100) and worst_sigma_m (0), times a residual factor that is 1 up to
// good_residual_px and falls linearly to 0 at bad_residual_px (a fit that poor is suspect
// whatever the covariance says). Rounded to the nearest integer. With the defaults: 5 mm -> 100,
// 5 cm -> 50, 50 cm -> 0; residual 0.5 px -> x1, 1.75 px -> x0.5, 3 px -> 0.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace irpos::body {

struct QualityParams {
  double best_sigma_m = 0.005;    // position 1-sigma that scores 100, metres
  double worst_sigma_m = 0.5;     // position 1-sigma that scores 0, metres
  double good_residual_px = 0.5;  // RMS reprojection residual with no penalty, pixels
  double bad_residual_px = 3.0;   // residual that scores 0, pixels
};

// 0..100 for a valid fix; a non-finite covariance or residual gives 0.
std::int8_t quality(const Eigen::Matrix3d& position_cov_m2, double residual_px,
                    const QualityParams& params = {});

inline constexpr std::int8_t kInvalidQuality = -1;  // no valid fix (MAVLink, PX4 convention)

}  // namespace irpos::body
