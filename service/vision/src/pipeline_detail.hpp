// Internal to the pipeline's translation units: small helpers both halves use.
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <string_view>

#include "irpos/vision/fix.hpp"

namespace irpos::vision::detail {

using Clock = std::chrono::steady_clock;

inline double microsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

inline Fix rejected(Fix f, FixStatus status, std::string_view detail) {
  f.status = status;
  f.detail = detail;
  return f;
}

// sqrt of the largest eigenvalue of a covariance: the worst-direction 1-sigma.
double maxSigma(const Eigen::Matrix3d& cov);

}  // namespace irpos::vision::detail
