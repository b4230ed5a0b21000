#include "irpos/vision/pipeline.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace irpos::vision {
namespace {

using Clock = std::chrono::steady_clock;

double microsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

Fix rejected(Fix f, FixStatus status, std::string_view detail) {
  f.status = status;
  f.detail = detail;
  return f;
}

double maxSigma(const Eigen::Matrix3d& cov) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eig.eigenvalues().maxCoeff()));
}

// How far around a blob's box the centroid refinement looks, pixels.
constexpr int kHaloPadPx = 3;

// Step for the numerical undistortion Jacobian, pixels.
constexpr double kJacobianStepPx = 0.5;

}  // namespace

std::string_view toString(FixStatus s) {
  switch (s) {
    case FixStatus::Ok:
      return "OK";
    case FixStatus::NoLeds:
      return "NO_LEDS";
    case FixStatus::Saturated:
      return "SATURATED";
    case FixStatus::NoTriplet:
      return "NO_TRIPLET";
    case FixStatus::Ambiguous:
      return "AMBIGUOUS";
    case FixStatus::NoSolution:
      return "NO_SOLUTION";
    case FixStatus::Implausible:
      return "IMPLAUSIBLE";
    case FixStatus::BadInput:
      return "BAD_INPUT";
    case FixStatus::TooManyBlobs:
      return "TOO_MANY_BLOBS";
  }
  return "UNKNOWN";
}

std::string validate(const VisionConfig& c) {
  std::string why;
  const auto add = [&](const std::string& section, const std::string& text) {
    if (!text.empty()) why += section + ": " + text + "\n";
  };
  if (const auto cam = validate(c.camera)) add("camera", *cam);
  add("threshold", validate(c.threshold));
  add("triplet", validate(c.triplet));
  add("plausibility", validate(c.plausibility));
  const auto leds = c.leds.imageOrder();
  for (const auto& p : leds) {
    if (!p.allFinite()) add("leds", "positions must be finite");
  }
  if ((leds[0] - leds[2]).norm() < 1e-3) add("leds", "left and right LED coincide");
  if (std::abs(c.world_from_tripod.rotation.norm() - 1.0) > 1e-6 ||
      !c.world_from_tripod.translation.allFinite()) {
    add("world_from_tripod", "rotation must be a unit quaternion, translation finite");
  }
  if (c.newton.max_iterations < 1 || c.newton.damped_iterations < 0 ||
      !(c.newton.damping > 0 && c.newton.damping <= 1)) {
    add("newton", "need max_iterations >= 1, damped_iterations >= 0, 0 < damping <= 1");
  }
  if (c.blobs.max_runs < 1 || c.blobs.max_blobs < 3) add("blobs", "max_runs >= 1, max_blobs >= 3");
  if (!(c.centroid_sigma_px > 0)) add("centroid_sigma_px", "must be > 0");
  if (!(c.centroid_halo_fraction >= 0 && c.centroid_halo_fraction < 1)) {
    add("centroid_halo_fraction", "must be in [0, 1)");
  }
  if (!(c.max_p3p_disagreement_m > 0)) add("max_p3p_disagreement_m", "must be > 0");
  if (!(c.led_height_above_floor_m >= 0)) add("led_height_above_floor_m", "must be >= 0");
  if (c.tracking.max_age_frames < 1 || !(c.tracking.margin_px > 0)) {
    add("tracking", "max_age_frames >= 1 and margin_px > 0");
  }
  return why;
}

Pipeline::Pipeline(VisionConfig config) : config_(std::move(config)) {
  if (const std::string why = validate(config_); !why.empty()) {
    throw std::invalid_argument("invalid vision configuration:\n" + why);
  }
  tripod_from_world_ = config_.world_from_tripod.inverse();
}

void Pipeline::reset() {
  last_.reset();
}

Fix Pipeline::process(const cv::Mat& frame, const FrameInfo& info) {
  const auto t0 = Clock::now();
  Fix fix;
  fix.sequence = info.sequence;
  fix.stamp_ns = info.stamp_ns;
  blobs_.clear();
  const cv::Mat* gray = &frame;
  if (frame.empty()) {
    fix = rejected(fix, FixStatus::BadInput, "empty frame");
  } else if (frame.depth() != CV_8U) {
    fix = rejected(fix, FixStatus::BadInput, "frame is not 8-bit");
  } else if (frame.cols != config_.camera.width_px || frame.rows != config_.camera.height_px) {
    fix = rejected(fix, FixStatus::BadInput, "frame size differs from the calibration's");
  } else if (frame.channels() == 3 || frame.channels() == 4) {
    cv::cvtColor(frame, gray_, frame.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
    gray = &gray_;
  } else if (frame.channels() != 1) {
    fix = rejected(fix, FixStatus::BadInput, "frame has an unsupported channel count");
  }
  if (fix.status != FixStatus::BadInput) {
    std::optional<Fix> found;
    if (config_.tracking.enabled && lastFixRecent(info.stamp_ns)) {
      const auto& pts = last_->fix.image_points_px;
      const auto [x0, x1] = std::minmax({pts[0].x, pts[1].x, pts[2].x});
      const auto [y0, y1] = std::minmax({pts[0].y, pts[1].y, pts[2].y});
      const double m = std::max(config_.tracking.margin_px,
                                config_.tracking.margin_span_fraction * cv::norm(pts[2] - pts[0]));
      const cv::Rect roi(cv::Point(static_cast<int>(x0 - m), static_cast<int>(y0 - m)),
                         cv::Point(static_cast<int>(x1 + m) + 1, static_cast<int>(y1 + m) + 1));
      Fix tracked = locate(*gray, roi, true, info);
      if (tracked.valid()) found = tracked;
    }
    fix = found ? *found : locate(*gray, cv::Rect(0, 0, gray->cols, gray->rows), false, info);
  }
  if (fix.valid()) {
    last_ = Last{fix, tripod_from_world_ * fix.position_m, 0};
  } else if (last_) {
    ++last_->frames_since;
  }
  fix.timings.total_us = microsSince(t0);
  return fix;
}

Fix Pipeline::locate(const cv::Mat& gray, const cv::Rect& roi, bool tracking,
                     const FrameInfo& info) {
  Fix f;
  f.sequence = info.sequence;
  f.stamp_ns = info.stamp_ns;
  f.tracking = tracking;
  const auto& cfg = config_;

  auto t = Clock::now();
  const ThresholdResult th = histogramThreshold(gray, roi, cfg.threshold, &bright_blocks_);
  f.timings.threshold_us = microsSince(t);
  f.threshold_dn = th.threshold_dn;
  f.background_dn = th.background_dn;
  if (th.status == ThresholdStatus::Saturated) {
    return rejected(f, FixStatus::Saturated, "frame is mostly saturated");
  }
  if (th.status == ThresholdStatus::NoBrightPeak) {
    return rejected(f, FixStatus::NoLeds, "no bright peak in the histogram");
  }

  t = Clock::now();
  const BlobStatus bs = findBlobs(gray, roi, th.threshold_dn, th.background_dn, cfg.blobs,
                                  workspace_, blobs_, &bright_blocks_);
  f.timings.blobs_us = microsSince(t);
  f.blob_count = static_cast<int>(blobs_.size());
  if (bs == BlobStatus::TooMany) {
    return rejected(f, FixStatus::TooManyBlobs, "too many bright regions");
  }

  t = Clock::now();
  const bool recent = lastFixRecent(info.stamp_ns);
  std::optional<std::array<cv::Point2d, 3>> predicted;
  if (recent && tracking) predicted = last_->fix.image_points_px;
  const TripletResult tr = selectTriplet(blobs_, cfg.triplet, cfg.camera.fx_px, predicted);
  f.timings.triplet_us = microsSince(t);
  if (tr.status == TripletStatus::TooFewBlobs) {
    return rejected(f, FixStatus::NoTriplet, "fewer than three LED-sized blobs");
  }
  if (tr.status == TripletStatus::NoMatch) {
    return rejected(f, FixStatus::NoTriplet, "no three blobs with the LEDs' size and geometry");
  }

  // Resect the best triple. Rivals are resected too while no triple has given a plausible pose,
  // or when they score within rival_margin of the best plausible one; then resection and
  // plausibility decide. A triple whose floor reflection is seen where its pose predicts it is
  // the LEDs (see VisionConfig::led_height_above_floor_m); otherwise two rivals with different
  // plausible poses are Ambiguous: no guess.
  constexpr int kMax = TripletResult::kMaxRanked;
  const int halo_level =
      th.background_dn + static_cast<int>(std::lround(cfg.centroid_halo_fraction *
                                                      (th.threshold_dn - th.background_dn)));
  std::array<Fix, kMax> plausible;
  std::array<double, kMax> plausible_score{};
  int n_plausible = 0;
  std::optional<Fix> first_failure;
  std::optional<Fix> chosen;
  StageTimings spent = f.timings;
  for (int r = 0; r < tr.ranked_count; ++r) {
    const RankedTriple& cand = tr.ranked[r];
    if (n_plausible > 0 && cand.score - plausible_score[0] >= cfg.triplet.rival_margin) break;
    Fix c = f;
    for (int i = 0; i < 3; ++i) {
      const Blob& b = blobs_[cand.abc[i]];
      c.image_points_px[i] = cfg.centroid_halo_fraction > 0
                                 ? refineCentroid(gray, b, halo_level, kHaloPadPx)
                                 : b.centroid_px;
    }
    solveTriple(c,
                {blobs_[cand.abc[0]].radius_px, blobs_[cand.abc[1]].radius_px,
                 blobs_[cand.abc[2]].radius_px},
                recent);
    spent.undistort_us += c.timings.undistort_us;
    spent.resection_us += c.timings.resection_us;
    spent.pose_us += c.timings.pose_us;
    spent.plausibility_us += c.timings.plausibility_us;
    if (c.valid()) {
      // The LEDs' floor reflection, where it is in view, confirms a triple beyond doubt: no
      // need to look at further rivals.
      if (mirrorConfirmed(c, cand.abc)) {
        chosen = c;
        break;
      }
      plausible_score[n_plausible] = cand.score;
      plausible[n_plausible++] = c;
    } else if (!first_failure) {
      first_failure = c;
    }
  }
  if (!chosen && n_plausible == 0) {
    first_failure->timings = spent;
    return *first_failure;
  }
  if (!chosen) {
    const double tolerance = 0.1 + 0.05 * plausible[0].range_m;
    for (int i = 1; i < n_plausible; ++i) {
      if ((plausible[i].position_m - plausible[0].position_m).norm() > tolerance) {
        plausible[0].timings = spent;
        return rejected(plausible[0], FixStatus::Ambiguous,
                        "two triples of blobs give plausible poses");
      }
    }
    chosen = plausible[0];
  }
  chosen->timings = spent;
  // The motion check comes last, on the chosen pose only: were it applied to every rival, a
  // correct pose after a jump would be dropped as too fast and a wrong triple near the old
  // position kept.
  if (last_) {
    const auto t_motion = Clock::now();
    const auto why =
        checkMotion(chosen->position_m, chosen->stamp_ns, maxSigma(chosen->position_cov_m2),
                    PreviousFix{last_->fix.position_m, last_->fix.stamp_ns}, cfg.plausibility);
    chosen->timings.plausibility_us += microsSince(t_motion);
    if (why) return rejected(*chosen, FixStatus::Implausible, *why);
  }
  return *chosen;
}

bool Pipeline::lastFixRecent(std::int64_t stamp_ns) const {
  if (!last_ ||
      last_->frames_since >= static_cast<std::uint64_t>(config_.tracking.max_age_frames)) {
    return false;
  }
  // Frame counts alone would carry a fix into an unrelated scene (a replay of snapshots, a
  // camera that was away for seconds): the fix must also be recent in time.
  const double dt = static_cast<double>(stamp_ns - last_->fix.stamp_ns) * 1e-9;
  return dt > 0 && dt <= config_.plausibility.speed_window_s;
}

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
