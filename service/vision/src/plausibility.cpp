#include "irpos/vision/plausibility.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace irpos::vision {

std::string validate(const PlausibilityParams& p) {
  std::ostringstream why;
  if (!p.volume_min_m.allFinite() || !p.volume_max_m.allFinite() ||
      !(p.volume_min_m.array() < p.volume_max_m.array()).all()) {
    why << "flight volume min must be below max on every axis; ";
  }
  if (!(p.max_speed_mps > 0)) why << "max_speed_mps must be > 0; ";
  if (!(p.loss_timeout_s > 0)) why << "loss_timeout_s must be > 0; ";
  if (p.confirm_frames < 1 || p.confirm_frames > 3) {
    why << "confirm_frames must be 1..3 (fixes must be back within 3 frames); ";
  }
  if (!(p.max_residual_px > 0)) why << "max_residual_px must be > 0; ";
  if (!(p.max_position_sigma_m > 0)) why << "max_position_sigma_m must be > 0; ";
  if (!(p.size_distance_ratio == 0 || p.size_distance_ratio >= 1)) {
    why << "size_distance_ratio must be 0 (off) or >= 1; ";
  }
  if (!(p.size_irradiance_ratio == 0 || p.size_irradiance_ratio >= 1)) {
    why << "size_irradiance_ratio must be 0 (off) or >= 1; ";
  }
  if (!(p.max_row_stretch >= 0)) why << "max_row_stretch must be >= 0 (0: off); ";
  if (!(p.stretch_min_area_px >= 1)) why << "stretch_min_area_px must be >= 1; ";
  return why.str();
}

namespace {

// Irradiance at the camera, up to the LEDs' common intensity: a Lambertian LED (cos beam, the
// model of docs/vision.md; half intensity at 60 deg) at distance d. The cosine is floored so that
// an LED the pose puts edge-on stays finite (its ratio is then large, not infinite).
double irradiance(double cos_emission, double distance_m) {
  constexpr double kMinCos = 0.05;
  return std::max(cos_emission, kMinCos) / std::max(distance_m * distance_m, 1e-12);
}

// The smallest eigenvalue of a 2x2 covariance (xx, yy, xy).
double narrowestVariance(const std::array<double, 3>& c) {
  const double mean = 0.5 * (c[0] + c[1]);
  return mean - std::sqrt(0.25 * (c[0] - c[1]) * (c[0] - c[1]) + c[2] * c[2]);
}

}  // namespace

double sizeIrradianceExcess(const PlausibilityInput& c) {
  constexpr double kPi = 3.141592653589793;
  double worst = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      if (i == j || !(c.blob_radius_px[i] < c.blob_radius_px[j])) continue;
      const double ratio = irradiance(c.led_cos_emission[i], c.led_distance_m[i]) /
                           irradiance(c.led_cos_emission[j], c.led_distance_m[j]);
      // The lens's vignetting is not calibrated: between none and the natural cos^4 law, the
      // one that makes blob i's LED the dimmer counts.
      const double field = std::max(c.led_field_cos[i], 1e-3) / std::max(c.led_field_cos[j], 1e-3);
      const double least = std::min(ratio, ratio * field * field * field * field);
      // The least area ratio a_i / a_j a right pose allows. A saturated core's area never falls
      // as its irradiance rises and grows at most in proportion to it (a PSF of finite energy
      // falls faster than r^-2; blooming spills at most the excess charge): min(1, E_i / E_j).
      // Times what the emitter's own image gives: resolved at close range, it scales as 1 / d^2,
      // so a farther LED's blob may be smaller by (d_j / d_i)^2 at any irradiance.
      const double nearness = c.led_distance_m[j] / std::max(c.led_distance_m[i], 1e-12);
      const double allowed = std::min(1.0, least) * std::min(1.0, nearness * nearness);
      // One pixel of area more for the smaller blob and one less for the larger: the count of a
      // blob's pixels moves by about one with the pixel phase.
      const double area_i = kPi * c.blob_radius_px[i] * c.blob_radius_px[i] + 1.0;
      const double area_j = std::max(kPi * c.blob_radius_px[j] * c.blob_radius_px[j] - 1.0, 1.0);
      worst = std::max(worst, allowed / (area_i / area_j));
    }
  }
  return worst;
}

double rowStretchExcess(const PlausibilityInput& c, const PlausibilityParams& p) {
  constexpr double kPi = 3.141592653589793;
  // Spread along the rows beyond the narrowest axis: blooming spills charge along the columns
  // only, so a disc with a blooming streak has none; two LED images side by side have
  // (separation^2 / 4) cos^2 of their direction's angle to the rows.
  std::array<double, 3> stretch{};
  for (std::size_t i = 0; i < 3; ++i) {
    stretch[i] = c.blob_area_cov_px2[i][0] - narrowestVariance(c.blob_area_cov_px2[i]);
  }
  double worst = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const double narrowest = narrowestVariance(c.blob_area_cov_px2[i]);
    if (kPi * c.blob_radius_px[i] * c.blob_radius_px[i] < p.stretch_min_area_px ||
        !(narrowest > 0)) {
      continue;
    }
    // A motion blur (and the rolling shutter's shear) stretches the three images alike: what the
    // least stretched other blob has is not this blob's own.
    const double shared = std::min(stretch[(i + 1) % 3], stretch[(i + 2) % 3]);
    worst = std::max(worst, (stretch[i] - shared) / narrowest);
  }
  return worst;
}

std::optional<std::string_view> checkPlausibility(const PlausibilityInput& c,
                                                  const std::optional<PreviousFix>& previous,
                                                  const PlausibilityParams& p) {
  if (!c.position_m.allFinite()) return "position is not finite";
  if (!insideVolume(c.position_m, p)) return "outside the flight volume";
  if (!(c.residual_px <= p.max_residual_px)) return "reprojection residual too large";
  if (!(c.max_position_sigma_m <= p.max_position_sigma_m)) return "position too uncertain";
  if (p.size_distance_ratio > 0) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        if (c.led_distance_m[i] * p.size_distance_ratio < c.led_distance_m[j] &&
            c.blob_radius_px[i] < c.blob_radius_px[j]) {
          return "a nearer LED looks smaller than a farther one";
        }
      }
    }
  }
  if (previous) return checkMotion(c.position_m, c.stamp_ns, c.max_position_sigma_m, *previous, p);
  return std::nullopt;
}

std::optional<std::string_view> checkBlobEvidence(const PlausibilityInput& c,
                                                  const PlausibilityParams& p) {
  if (p.size_irradiance_ratio > 0 && sizeIrradianceExcess(c) > p.size_irradiance_ratio) {
    return "a more brightly lit LED looks smaller than a dimmer one";
  }
  if (p.max_row_stretch > 0 && rowStretchExcess(c, p) > p.max_row_stretch) {
    return "a blob is stretched along the rows like two merged LEDs";
  }
  return std::nullopt;
}

bool insideVolume(const Eigen::Vector3d& position_m, const PlausibilityParams& p) {
  return position_m.allFinite() && (position_m.array() >= p.volume_min_m.array()).all() &&
         (position_m.array() <= p.volume_max_m.array()).all();
}

double motionBoundM(double dt_s, double sigma_m, const PlausibilityParams& p) {
  return p.max_speed_mps * std::min(dt_s, p.loss_timeout_s) + 4.0 * std::sqrt(2.0) * sigma_m;
}

TrackRelation relateToTrack(const Eigen::Vector3d& position_m, std::int64_t stamp_ns,
                            double sigma_m, const PreviousFix& previous,
                            const PlausibilityParams& p) {
  const double dt = static_cast<double>(stamp_ns - previous.stamp_ns) * 1e-9;
  // A clock step back says nothing about where we can be.
  if (!(dt > 0)) return TrackRelation::NewTrack;
  if ((position_m - previous.position_m).norm() <= motionBoundM(dt, sigma_m, p)) {
    return TrackRelation::Continues;
  }
  return dt <= p.loss_timeout_s ? TrackRelation::TooFast : TrackRelation::NewTrack;
}

bool confirmNewTrack(std::optional<TrackCandidate>& candidate, const Eigen::Vector3d& position_m,
                     std::int64_t stamp_ns, double sigma_m, const PlausibilityParams& p) {
  const bool continues =
      candidate && relateToTrack(position_m, stamp_ns, sigma_m,
                                 PreviousFix{candidate->position_m, candidate->stamp_ns},
                                 p) == TrackRelation::Continues;
  if (continues) {
    candidate->position_m = position_m;
    candidate->stamp_ns = stamp_ns;
    ++candidate->frames;
  } else {
    candidate = TrackCandidate{position_m, stamp_ns, 1};
  }
  return candidate->frames >= p.confirm_frames;
}

std::optional<std::string_view> checkMotion(const Eigen::Vector3d& position_m,
                                            std::int64_t stamp_ns, double sigma_m,
                                            const PreviousFix& previous,
                                            const PlausibilityParams& p) {
  if (relateToTrack(position_m, stamp_ns, sigma_m, previous, p) == TrackRelation::TooFast) {
    return "moved faster than max_speed_mps since the last fix";
  }
  return std::nullopt;
}

}  // namespace irpos::vision
