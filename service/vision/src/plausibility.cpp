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
  return why.str();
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
