#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "irpos/vision/pipeline.hpp"
#include "pipeline_detail.hpp"

namespace irpos::vision {
namespace {

using detail::Clock;

using detail::maxSigma;
using detail::microsSince;
using detail::rejected;

// Step for the numerical undistortion Jacobian, pixels.
constexpr double kJacobianStepPx = 0.5;

}  // namespace

namespace detail {

double maxSigma(const Eigen::Matrix3d& cov) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eig.eigenvalues().maxCoeff()));
}

}  // namespace detail

bool Pipeline::mirrorConfirmed(const Fix& fix, const std::array<int, 3>& abc) const {
  const double h = config_.led_height_above_floor_m;
  if (h <= 0 || blobs_.size() < 4) return false;
  // Where the LEDs' reflections in the floor (the LEDs mirrored 2h below) would appear if this
  // pose is right. Mixed-up triples predict them where there is nothing.
  const Pose camera_from_tripod =
      (tripod_from_world_ * Pose{fix.orientation, fix.position_m}).inverse();
  const auto leds = config_.leds.imageOrder();
  int in_view = 0;
  int matched = 0;
  for (const auto& led : leds) {
    const auto px =
        project(config_.camera, camera_from_tripod * (led - Eigen::Vector3d(0, 0, 2 * h)));
    if (!px || px->x < 0 || px->y < 0 || px->x > config_.camera.width_px - 1 ||
        px->y > config_.camera.height_px - 1) {
      continue;
    }
    ++in_view;
    for (int b = 0; b < static_cast<int>(blobs_.size()); ++b) {
      if (b == abc[0] || b == abc[1] || b == abc[2]) continue;
      const double reach = std::max(2.0, 0.5 * blobs_[b].radius_px);
      if (cv::norm(blobs_[b].centroid_px - *px) < reach) {
        ++matched;
        break;
      }
    }
  }
  return in_view > 0 && matched == in_view;
}

void Pipeline::solveTriple(Fix& f, const std::array<double, 3>& radii, bool recent) const {
  const auto& cfg = config_;
  // Undistort only the three centres, plus each nudged in u and v for the noise Jacobian.
  auto t = Clock::now();
  std::array<cv::Point2d, 9> raw;
  std::array<cv::Point2d, 9> und;
  for (int i = 0; i < 3; ++i) {
    raw[i] = f.image_points_px[i];
    raw[3 + 2 * i] = raw[i] + cv::Point2d(kJacobianStepPx, 0);
    raw[4 + 2 * i] = raw[i] + cv::Point2d(0, kJacobianStepPx);
  }
  cv::Mat raw_mat(9, 1, CV_64FC2, raw.data());
  cv::Mat und_mat(9, 1, CV_64FC2, und.data());
  cv::undistortPoints(raw_mat, und_mat, cfg.camera.cameraMatrix(), cfg.camera.distortion,
                      cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT, 20, 0));
  CV_Assert(und_mat.data == reinterpret_cast<uchar*>(und.data()));
  std::array<Eigen::Vector2d, 3> normalized;
  Bearings bearings;
  Eigen::Matrix<double, 6, 6> cov_xy = Eigen::Matrix<double, 6, 6>::Zero();
  const double var = cfg.centroid_sigma_px * cfg.centroid_sigma_px;
  for (int i = 0; i < 3; ++i) {
    normalized[i] = {und[i].x, und[i].y};
    bearings[i] = bearingFromNormalized(normalized[i]);
    Eigen::Matrix2d d;  // d(normalised) / d(pixel)
    d << und[3 + 2 * i].x - und[i].x, und[4 + 2 * i].x - und[i].x, und[3 + 2 * i].y - und[i].y,
        und[4 + 2 * i].y - und[i].y;
    d /= kJacobianStepPx;
    cov_xy.block<2, 2>(2 * i, 2 * i) = var * d * d.transpose();
  }
  f.timings.undistort_us = microsSince(t);

  // Resection: the paper's Newton from the last fix (or its default start), AP3P as cross-check
  // and as the start when Newton fails or lands on another P3P root.
  t = Clock::now();
  const LedPoints leds = cfg.leds.imageOrder();
  const ResectionAngles measured = anglesFromBearings(bearings);
  const std::optional<Eigen::Vector3d> previous =
      recent ? std::optional(last_->tripod_position_m) : std::nullopt;
  // The paper damps the first steps because its start is far; from the last fix it is not, and
  // undamped Newton converges quadratically there.
  NewtonParams near = cfg.newton;
  near.damped_iterations = 0;
  NewtonResult nr = previous ? resectNewton(measured, leds, *previous, near)
                             : resectNewton(measured, leds, cfg.newton.default_start_m, cfg.newton);
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  bool admissible = false;
  if (nr.converged) {
    q = orientationFromBearings(nr.position_m, bearings, leds);
    admissible = isAdmissible(Pose{q, nr.position_m}, leds);
  }
  if (cfg.cross_check_every_frame || !previous || !admissible) {
    const auto choice = chooseSolution(solveAp3p(bearings, leds),
                                       admissible ? std::optional(nr.position_m) : previous, leds);
    if (choice) {
      const Eigen::Vector3d p3p = choice->tripod_from_camera.translation;
      f.p3p_disagreement_m = admissible ? (p3p - nr.position_m).norm() : -1.0;
      if (!admissible || f.p3p_disagreement_m > cfg.max_p3p_disagreement_m) {
        nr = resectNewton(measured, leds, p3p, near);
        if (nr.converged) {
          q = orientationFromBearings(nr.position_m, bearings, leds);
          admissible = isAdmissible(Pose{q, nr.position_m}, leds);
          f.p3p_disagreement_m = (p3p - nr.position_m).norm();
        }
      }
    }
  }
  f.newton_iterations = nr.iterations;
  f.timings.resection_us = microsSince(t);
  if (!nr.converged) {
    f = rejected(f, FixStatus::NoSolution, "resection did not converge");
    return;
  }
  if (!admissible) {
    f = rejected(f, FixStatus::NoSolution, "no admissible resection solution");
    return;
  }

  // Full pose, covariance, residual.
  t = Clock::now();
  const Pose tripod_from_camera{q, nr.position_m};
  const Pose world_from_camera = cfg.world_from_tripod * tripod_from_camera;
  f.position_m = world_from_camera.translation;
  f.orientation = world_from_camera.rotation;
  f.range_m = nr.position_m.norm();
  // Most rivals of a cluttered frame land outside the flight volume: say so before the
  // covariance and residual are computed for nothing.
  if (!insideVolume(f.position_m, cfg.plausibility)) {
    f.timings.pose_us = microsSince(t);
    f = rejected(f, FixStatus::Implausible, "outside the flight volume");
    return;
  }
  const auto cov = positionCovariance(normalized, cov_xy, nr.position_m, leds);
  if (!cov) {
    f = rejected(f, FixStatus::NoSolution, "degenerate geometry (singular Jacobian)");
    return;
  }
  const Eigen::Matrix3d r = cfg.world_from_tripod.rotation.toRotationMatrix();
  f.position_cov_m2 = r * *cov * r.transpose();
  const Pose camera_from_tripod = tripod_from_camera.inverse();
  double sq = 0;
  for (int i = 0; i < 3; ++i) {
    const auto px = project(cfg.camera, camera_from_tripod * leds[i]);
    if (!px) {
      f = rejected(f, FixStatus::NoSolution, "an LED projects behind the camera");
      return;
    }
    const cv::Point2d e = *px - f.image_points_px[i];
    sq += e.dot(e);
  }
  f.residual_px = std::sqrt(sq / 3.0);
  const double max_sigma = std::sqrt(std::max(
      0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(f.position_cov_m2, Eigen::EigenvaluesOnly)
               .eigenvalues()
               .maxCoeff()));
  f.timings.pose_us = microsSince(t);

  t = Clock::now();
  // Without the motion check: that one is for the chosen pose only (see locate()).
  PlausibilityInput input{f.position_m, f.stamp_ns, f.residual_px, max_sigma, {}, radii};
  for (int i = 0; i < 3; ++i) input.led_distance_m[i] = (leds[i] - nr.position_m).norm();
  const auto why = checkPlausibility(input, std::nullopt, cfg.plausibility);
  f.timings.plausibility_us = microsSince(t);
  if (why) {
    f = rejected(f, FixStatus::Implausible, *why);
    return;
  }
  f.status = FixStatus::Ok;
  f.detail = {};
}

}  // namespace irpos::vision
