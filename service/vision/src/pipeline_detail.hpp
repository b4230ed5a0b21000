// Internal to the pipeline's translation units: small helpers both halves use.
#pragma once

#include <Eigen/Core>
#include <array>
#include <chrono>
#include <opencv2/core.hpp>
#include <optional>
#include <span>
#include <string_view>

#include "irpos/vision/blobs.hpp"
#include "irpos/vision/camera_model.hpp"
#include "irpos/vision/fix.hpp"
#include "irpos/vision/geometry.hpp"
#include "irpos/vision/resection.hpp"

namespace irpos::vision::detail {

using Clock = std::chrono::steady_clock;

inline double microsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

// The stage clocks: one clock read per stage boundary, the end of one stage being the start of the
// next (as apriltag's timeprofile_stamp), instead of a read before and after each stage.
class StageClock {
 public:
  StageClock() : last_(Clock::now()) {}
  // Microseconds since the previous lap (or the construction); the next stage starts now.
  double lap() {
    const Clock::time_point now = Clock::now();
    const double us = std::chrono::duration<double, std::micro>(now - last_).count();
    last_ = now;
    return us;
  }

 private:
  Clock::time_point last_;  // the last clock read
};

inline Fix rejected(Fix f, FixStatus status, std::string_view detail) {
  f.status = status;
  f.detail = detail;
  return f;
}

// What a resected triple says about the frame, whatever its own verdict: whether it is a rival of
// the chosen pose (locate()'s ranked triples, neighbourRival's neighbours).
enum class RivalKind {
  None,         // no explanation of the frame
  Pose,         // a plausible pose, or one that is no fix only for a rival's reasons (marginal)
  Photometric,  // without the attitude: a pose rejected only for its blob sizes
};

// x: the Fix that solveTriple judged; marginal and only_photometry: what solveTriple said of it
// (locate() also calls a pose that contradicts the map of static sources marginal);
// with_attitude: the frame had an attitude. A pose outside only the aligned attitude gate still
// explains the frame as well as a fix; without the attitude, one rejected only for its blob
// sizes still says that look-alikes of the LEDs are in view. Either, left out, would let another
// look-alike triple win alone (stray_leds_hidden).
inline RivalKind rivalKind(const Fix& x, bool marginal, bool only_photometry, bool with_attitude) {
  if (x.valid() || marginal) return RivalKind::Pose;
  if (only_photometry && !with_attitude) return RivalKind::Photometric;
  return RivalKind::None;
}

// What a pose predicts besides its own triple (the LEDs' floor reflections, another set's LEDs),
// checked against the frame: of `points` (metres, in the frame that `camera_from_points` maps to
// the camera), how many project inside the image and how many of those land on a blob outside
// the triple `abc`, within max(2 px, half the blob's radius). With `distinct`, each point needs a
// blob of its own (two LEDs are never one blob); without, a blob may serve several points.
struct ProjectedMatch {
  int in_view = 0;  // points that project inside the image
  int matched = 0;  // of those, points with a blob where they project
};

ProjectedMatch matchProjected(const CameraModel& camera, const Pose& camera_from_points,
                              std::span<const Eigen::Vector3d> points,
                              const std::vector<Blob>& blobs, const std::array<int, 3>& abc,
                              bool distinct);

// sqrt of the largest eigenvalue of a covariance: the worst-direction 1-sigma.
double maxSigma(const Eigen::Matrix3d& cov);

// The three LED centres undistorted (issue #13: undistort / resect / pose are separate steps).
struct UndistortedTriple {
  std::array<Eigen::Vector2d, 3> normalized{};  // undistorted normalised image points, A, B, C
  Bearings bearings{};                          // unit rays through them, camera frame
  // Covariance of (x_A, y_A, x_B, y_B, x_C, y_C) from centroid_sigma_px through the local
  // Jacobian of the undistortion, unitless.
  Eigen::Matrix<double, 6, 6> cov_xy = Eigen::Matrix<double, 6, 6>::Zero();
};

UndistortedTriple undistortTriple(const std::array<cv::Point2d, 3>& image_px,
                                  const CameraModel& camera, double centroid_sigma_px);

// The camera position from three bearings: Newton from previous_m (undamped) or the default start
// (damped), AP3P as cross-check (always when cross_check or without previous_m) and as restart.
struct ResectedTriple {
  NewtonResult newton;  // the final Newton run (position in the tripod frame)
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // tripod_from_camera
  bool admissible = false;         // the paper's constraints hold (isAdmissible)
  double p3p_disagreement_m = -1;  // |Newton - matching AP3P|, -1 if AP3P did not run
};

ResectedTriple resectTriple(const Bearings& bearings, const LedPoints& leds,
                            const std::optional<Eigen::Vector3d>& previous_m,
                            const NewtonParams& newton, bool cross_check,
                            double max_p3p_disagreement_m);

// RMS distance between the LEDs projected with the pose and the measured centres, pixels;
// nullopt if an LED projects behind the camera.
std::optional<double> reprojectionResidualPx(const CameraModel& camera,
                                             const Pose& tripod_from_camera, const LedPoints& leds,
                                             const std::array<cv::Point2d, 3>& image_px);

}  // namespace irpos::vision::detail
