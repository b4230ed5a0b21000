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

using detail::maxSigma;
using detail::rejected;

}  // namespace

namespace detail {

ProjectedMatch matchProjected(const CameraModel& camera, const Pose& camera_from_points,
                              std::span<const Eigen::Vector3d> points,
                              const std::vector<Blob>& blobs, const std::array<int, 3>& abc,
                              bool distinct) {
  ProjectedMatch m;
  std::vector<int> taken(abc.begin(), abc.end());  // blobs no point may land on
  for (const Eigen::Vector3d& p : points) {
    const auto px = project(camera, camera_from_points * p);
    if (!px || px->x < 0 || px->y < 0 || px->x > camera.width_px - 1 ||
        px->y > camera.height_px - 1) {
      continue;  // out of the image: says nothing
    }
    ++m.in_view;
    for (int b = 0; b < static_cast<int>(blobs.size()); ++b) {
      if (std::find(taken.begin(), taken.end(), b) != taken.end()) continue;
      const double reach = std::max(2.0, 0.5 * blobs[b].radius_px);
      if (cv::norm(blobs[b].centroid_px - *px) < reach) {
        ++m.matched;
        if (distinct) taken.push_back(b);
        break;
      }
    }
  }
  return m;
}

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
  std::array<Eigen::Vector3d, 3> reflections = config_.leds.imageOrder();
  for (auto& led : reflections) led -= Eigen::Vector3d(0, 0, 2 * h);
  const auto m = detail::matchProjected(config_.camera, camera_from_tripod, reflections, blobs_,
                                        abc, /*distinct=*/false);
  return m.in_view > 0 && m.matched == m.in_view;
}

bool Pipeline::otherSetConfirmed(const Fix& fix, const std::array<int, 3>& abc) const {
  if (config_.other_sets_world_m.empty() || blobs_.size() < 6) return false;
  // Where the other sets' LEDs appear if this pose is right. A rival pose of the same frame
  // (another set's LEDs taken for this set's, or a look-alike triple) predicts them where there
  // is nothing, or onto this pose's own blobs.
  const Pose camera_from_world = Pose{fix.orientation, fix.position_m}.inverse();
  for (const auto& set : config_.other_sets_world_m) {
    const auto m = detail::matchProjected(config_.camera, camera_from_world, set, blobs_, abc,
                                          /*distinct=*/true);
    // Two LEDs where the pose puts them, each within ~2 px: a chance coincidence of two blobs of
    // the frame is ~1e-6 (40 blobs in 752 x 480 px); one could be a stray.
    if (m.in_view >= 2 && m.matched == m.in_view) return true;
  }
  return false;
}

std::optional<std::string_view> Pipeline::strayContradiction(const Fix& x,
                                                             const std::array<int, 3>& abc) const {
  if (mapped_strays_.empty()) return std::nullopt;
  const Pose tripod_from_camera = tripod_from_world_ * Pose{x.orientation, x.position_m};
  const cv::Rect& roi = search_roi_;
  const bool full_frame = roi.x == 0 && roi.y == 0 && roi.width == config_.camera.width_px &&
                          roi.height == config_.camera.height_px;
  for (const StraySource& s : mapped_strays_) {
    const auto pred = StrayMap::predict(s, tripod_from_camera, x.position_sigma_m, config_.camera,
                                        config_.stray_map);
    if (!pred) continue;
    const double g = config_.stray_map.gate_sigmas * pred->sigma_px;
    const cv::Point2d& q = pred->image_px;
    // Only where the searched area (the tracking window, or the frame) holds the whole gate.
    if (q.x - g < roi.x || q.y - g < roi.y || q.x + g > roi.x + roi.width - 1 ||
        q.y + g > roi.y + roi.height - 1) {
      continue;
    }
    int nearest = -1;
    double best = g;
    for (int b = 0; b < static_cast<int>(blobs_.size()); ++b) {
      const double d = cv::norm(blobs_[b].centroid_px - q);
      if (d <= best) best = d, nearest = b;
    }
    // Only a search of the whole frame may call a source missing: the tracking window cuts an
    // extended source (a lamp) at its edge, and the cut blob's centre is elsewhere (measured:
    // occlusion 99.2 -> 87.8 % valid with the window's blobs counted).
    if (nearest < 0 && full_frame) {
      return "a mapped static IR source is not where this pose puts it";
    }
    if (nearest < 0) continue;
    if (nearest == abc[0] || nearest == abc[1] || nearest == abc[2]) {
      return "an LED of this pose is where a mapped static IR source appears";
    }
  }
  return std::nullopt;
}

namespace detail {

UndistortedTriple undistortTriple(const std::array<cv::Point2d, 3>& image_px,
                                  const CameraModel& camera, double centroid_sigma_px) {
  // Only the three centres, by Newton with the analytic Jacobian, which the noise propagation
  // needs as well (issue #15; before: cv::undistortPoints on nine points, the centres and each
  // nudged by 0.5 px for a secant Jacobian).
  UndistortedTriple u;
  const double var = centroid_sigma_px * centroid_sigma_px;
  for (int i = 0; i < 3; ++i) {
    const UndistortedPoint p = undistortPoint(camera, image_px[i]);
    u.normalized[i] = p.normalized;
    u.bearings[i] = bearingFromNormalized(p.normalized);
    u.cov_xy.block<2, 2>(2 * i, 2 * i) =
        var * p.d_normalized_d_px * p.d_normalized_d_px.transpose();
  }
  return u;
}

ResectedTriple resectTriple(const Bearings& bearings, const LedPoints& leds,
                            const std::optional<Eigen::Vector3d>& previous_m,
                            const NewtonParams& newton, bool cross_check,
                            double max_p3p_disagreement_m) {
  // The paper's Newton from the last fix (or its default start), AP3P as cross-check and as the
  // start when Newton fails or lands on another P3P root.
  const ResectionAngles measured = anglesFromBearings(bearings);
  // The paper damps the first steps because its start is far; from the last fix it is not, and
  // undamped Newton converges quadratically there.
  NewtonParams near = newton;
  near.damped_iterations = 0;
  ResectedTriple r;
  r.newton = previous_m ? resectNewton(measured, leds, *previous_m, near)
                        : resectNewton(measured, leds, newton.default_start_m, newton);
  if (r.newton.converged) {
    r.orientation = orientationFromBearings(r.newton.position_m, bearings, leds);
    r.admissible = isAdmissible(Pose{r.orientation, r.newton.position_m}, leds);
  }
  if (cross_check || !previous_m || !r.admissible) {
    const auto choice =
        chooseSolution(solveAp3p(bearings, leds),
                       r.admissible ? std::optional(r.newton.position_m) : previous_m, leds);
    if (choice) {
      const Eigen::Vector3d p3p = choice->tripod_from_camera.translation;
      r.p3p_disagreement_m = r.admissible ? (p3p - r.newton.position_m).norm() : -1.0;
      if (!r.admissible || r.p3p_disagreement_m > max_p3p_disagreement_m) {
        r.newton = resectNewton(measured, leds, p3p, near);
        if (r.newton.converged) {
          r.orientation = orientationFromBearings(r.newton.position_m, bearings, leds);
          r.admissible = isAdmissible(Pose{r.orientation, r.newton.position_m}, leds);
          r.p3p_disagreement_m = (p3p - r.newton.position_m).norm();
        }
      }
    }
  }
  return r;
}

std::optional<double> reprojectionResidualPx(const CameraModel& camera,
                                             const Pose& tripod_from_camera, const LedPoints& leds,
                                             const std::array<cv::Point2d, 3>& image_px) {
  const Pose camera_from_tripod = tripod_from_camera.inverse();
  double sq = 0;
  for (int i = 0; i < 3; ++i) {
    const auto px = project(camera, camera_from_tripod * leds[i]);
    if (!px) return std::nullopt;
    const cv::Point2d e = *px - image_px[i];
    sq += e.dot(e);
  }
  return std::sqrt(sq / 3.0);
}

}  // namespace detail

bool Pipeline::solveTriple(Fix& f, bool recent, const std::optional<AttitudeObservation>& attitude,
                           bool* marginal, bool pose_only) const {
  if (marginal != nullptr) *marginal = false;
  detail::ResectedTriple r;
  if (!resolvePose(f, recent, r)) return false;
  return judgePose(f, r, recent, attitude, marginal, pose_only);
}

bool Pipeline::resolvePose(Fix& f, bool recent, detail::ResectedTriple& r) const {
  const auto& cfg = config_;
  detail::StageClock clock;
  const detail::UndistortedTriple u =
      detail::undistortTriple(f.image_points_px, cfg.camera, cfg.centroid_sigma_px);
  f.timings.undistort_us = clock.lap();

  const LedPoints leds = cfg.leds.imageOrder();
  const std::optional<Eigen::Vector3d> previous =
      recent ? std::optional(last_->tripod_position_m) : std::nullopt;
  r = detail::resectTriple(u.bearings, leds, previous, cfg.newton, cfg.cross_check_every_frame,
                           cfg.max_p3p_disagreement_m);
  f.newton_iterations = r.newton.iterations;
  f.p3p_disagreement_m = r.p3p_disagreement_m;
  f.timings.resection_us = clock.lap();
  if (!r.newton.converged) {
    f = rejected(f, FixStatus::NoSolution, "resection did not converge");
    return false;
  }
  if (!r.admissible) {
    f = rejected(f, FixStatus::NoSolution, "no admissible resection solution");
    return false;
  }

  // Full pose, covariance, residual.
  const Pose tripod_from_camera{r.orientation, r.newton.position_m};
  const Pose world_from_camera = cfg.world_from_tripod * tripod_from_camera;
  f.position_m = world_from_camera.translation;
  f.orientation = world_from_camera.rotation;
  f.range_m = r.newton.position_m.norm();
  // Most rivals of a cluttered frame land outside the flight volume: say so before the
  // covariance and residual are computed for nothing.
  if (!insideVolume(f.position_m, cfg.plausibility)) {
    f.timings.pose_us = clock.lap();
    f = rejected(f, FixStatus::Implausible, "outside the flight volume");
    return false;
  }
  const auto cov = positionCovariance(u.normalized, u.cov_xy, r.newton.position_m, leds);
  if (!cov) {
    f = rejected(f, FixStatus::NoSolution, "degenerate geometry (singular Jacobian)");
    return false;
  }
  const Eigen::Matrix3d rot = cfg.world_from_tripod.rotation.toRotationMatrix();
  f.position_cov_m2 = rot * *cov * rot.transpose();
  const auto residual =
      detail::reprojectionResidualPx(cfg.camera, tripod_from_camera, leds, f.image_points_px);
  if (!residual) {
    f = rejected(f, FixStatus::NoSolution, "an LED projects behind the camera");
    return false;
  }
  f.residual_px = *residual;
  // Once per covariance: the rival evidence, the motion check and a new track's confirmation
  // read it from the fix.
  f.position_sigma_m = maxSigma(f.position_cov_m2);
  f.timings.pose_us = clock.lap();
  return true;
}

bool Pipeline::judgePose(Fix& f, const detail::ResectedTriple& r, bool recent,
                         const std::optional<AttitudeObservation>& attitude, bool* marginal,
                         bool pose_only) const {
  if (marginal != nullptr) *marginal = false;
  const auto& cfg = config_;
  detail::StageClock clock;
  const LedPoints leds = cfg.leds.imageOrder();
  // Without the motion check: that one is for the chosen pose only (see locate()).
  const double max_sigma = f.position_sigma_m;
  PlausibilityInput input;
  input.position_m = f.position_m;
  input.stamp_ns = f.stamp_ns;
  input.residual_px = f.residual_px;
  input.max_position_sigma_m = max_sigma;
  input.blob_radius_px = f.blob_radius_px;
  input.blob_area_cov_px2 = f.blob_area_cov_px2;
  const auto seen =
      sightingsOf(r.newton.position_m, leds, f.blob_radius_px, cfg.photometry.led_axis_tripod);
  for (std::size_t i = 0; i < 3; ++i) {
    input.led_distance_m[i] = seen[i].range_m;
    input.led_cos_emission[i] = seen[i].cos_emission;
    // The LED in the camera frame: its angle off the optical axis (the lens's vignetting).
    const Eigen::Vector3d in_camera = r.orientation.inverse() * (leds[i] - r.newton.position_m);
    input.led_field_cos[i] = in_camera.norm() > 0 ? in_camera.z() / in_camera.norm() : 0.0;
  }
  auto why = checkPlausibility(input, std::nullopt, cfg.plausibility);
  // Outside the aligned gate, inside the raw attitude's mounting floor: checked on as a rival.
  std::optional<std::string_view> rival_only;
  if (!why) {
    const OrientationCheck o =
        checkOrientation(f.orientation, f.stamp_ns, attitude, frame_attitude_, cfg.orientation,
                         f.range_m > 0 ? f.position_sigma_m / f.range_m : 0.0);
    if (o.verdict == OrientationVerdict::Refused) why = o.why;
    if (o.verdict == OrientationVerdict::RivalOnly) rival_only = o.why;
  }
  bool photometric = false;
  // pose_only: the blobs' sizes and shapes are left out; the verdict below is the same.
  if (!pose_only) {
    if (!why) {
      why = checkPhotometry(seen, photometry_, cfg.photometry);
      photometric = why.has_value();
    }
    // Before anything is learned too: the blobs' sizes against the pose's irradiances, and no
    // blob two LEDs merged. A size rejection stays a rival, like a photometric one: the rule has a
    // margin, and a look-alike left alone by removing the triple it rivalled would be published
    // (stray_leds_hidden). A merged pair is no LED at all, like a blob of another shape.
    if (!why) {
      why = checkBlobEvidence(input, cfg.plausibility);
      photometric = why.has_value() && cfg.plausibility.size_irradiance_ratio > 0 &&
                    sizeIrradianceExcess(input) > cfg.plausibility.size_irradiance_ratio;
    }
    // Not a photometric rival: a blob of another shape than an LED's is no LED at all.
    if (!why) {
      std::array<BlobShape, 3> shapes;
      for (std::size_t i = 0; i < 3; ++i) shapes[i] = {f.blob_radius_px[i], f.blob_area_cov_px2[i]};
      const double blur_px = recent && last_ ? last_->image_step_px : 0.0;
      why = checkShape(shapes, photometry_, cfg.photometry, blur_px);
    }
    // Each blob of an LED's size, but not of the sizes relative to each other that the pose gives
    // the three LEDs: a stray standing in for a hidden LED (stray_leds_hidden). No fix, but a full
    // rival (as a pose outside the aligned attitude gate): it still explains the frame, so it can
    // only turn a fix into no fix, never leave another look-alike alone to win (measured: as a
    // size rival only, stray_leds_static seed 1 gained 4 wrong mirrored poses).
    if (!why && !rival_only) rival_only = checkPhotometricSpread(seen, photometry_, cfg.photometry);
  }
  f.timings.plausibility_us = clock.lap();
  if (why) {
    f = rejected(f, FixStatus::Implausible, *why);
    return photometric;
  }
  if (rival_only) {
    f = rejected(f, FixStatus::Implausible, *rival_only);
    if (marginal != nullptr) *marginal = true;
    return false;
  }
  f.status = FixStatus::Ok;
  f.detail = {};
  return false;
}

}  // namespace irpos::vision
