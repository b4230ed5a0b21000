// The installation's map of static IR point sources that are not the LEDs (issue #11, mechanism 3).
// A stray LED of another device, a small lamp or a floor reflection does not move: seen from
// confirmed fixes, each non-LED blob is a bearing ray in the tripod frame, and rays from several
// camera positions that meet triangulate it. A pose that puts a mapped source where no blob is, or
// an LED where a mapped source appears, contradicts what the installation has shown.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "irpos/vision/camera_model.hpp"
#include "irpos/vision/geometry.hpp"

namespace irpos::vision {

struct StrayMapParams {
  // Entries (mapped sources and sources still being triangulated) kept at most; a new ray that
  // meets none of them replaces the entry with the fewest rays when the map is full. 0: no map,
  // no check. Off by default: measured on, it costs valid fixes where a mapped source is
  // sometimes not seen where it should be (docs/accuracy.md, "Static IR sources"); 32 is the
  // measured setting.
  int max_entries = 0;
  // Rays an entry needs before it counts as a mapped source (and a pose is checked against it).
  int min_rays = 10;
  // Gate, in standard deviations: a ray meets an entry, a blob is a mapped source's image, an LED
  // lies inside an entry's uncertainty (then the entry is never mapped), within this many sigma
  // of the triangulated point and the pose's uncertainty.
  double gate_sigmas = 4.0;
};

// Why the parameters are unusable ("" if fine): max_entries in [0, 4096], min_rays >= 3 (two rays
// always meet in some point: a third is the first test of a static source), gate_sigmas > 0.
std::string validate(const StrayMapParams& p);

// One sighting of a blob that is not an LED, from a confirmed fix.
struct StrayRay {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();    // camera centre, tripod frame, metres
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit bearing of the blob, tripod frame
  // 1-sigma of the direction, radians: the pose's orientation (position sigma / range: the
  // camera must keep pointing at the LEDs) and the blob centroid's noise over the focal length.
  double sigma_rad = 1e-3;
};

// A mapped static source.
struct StraySource {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // triangulated point, tripod frame, m
  Eigen::Matrix3d cov_m2 = Eigen::Matrix3d::Zero();      // its covariance, m^2
  int rays = 0;                                          // rays it was triangulated from
  // 1-sigma of one sighting's direction, radians: the rays' mean sigma_rad, scaled by the
  // observed spread where the rays scatter more than their sigma says (reduced chi^2 > 1).
  double sighting_sigma_rad = 0;
};

// Where a mapped source appears under a camera pose.
struct StrayPrediction {
  cv::Point2d image_px;  // projection of the triangulated point, pixels
  // 1-sigma of that projection, pixels: the point's covariance, the pose's position sigma
  // (parallax of the source against the LEDs the pose was resected from) and one sighting's
  // scatter, in quadrature.
  double sigma_px = 0;
};

class StrayMap {
 public:
  // Adds one ray: it joins the entry it meets best (within gate_sigmas), else starts a new one.
  // True when an entry changed (joined, started or replaced), i.e. mapped() may differ; false
  // when the ray was dropped (the map off, no sigma, or full of entries of two rays or more).
  bool add(const StrayRay& ray, const StrayMapParams& p);
  // The entries triangulated from at least min_rays rays whose rays converge (reduced chi^2 of
  // the angular residuals within the gate) and whose uncertainty excludes every LED.
  std::vector<StraySource> mapped(const std::array<Eigen::Vector3d, 3>& leds,
                                  const StrayMapParams& p) const;
  std::size_t entries() const { return entries_.size(); }
  void clear() { entries_.clear(); }

  // Where `source` appears seen from tripod_from_camera with the pose's position sigma, or nullopt
  // when it is behind the camera or outside the image by more than its gate.
  static std::optional<StrayPrediction> predict(const StraySource& source,
                                                const Pose& tripod_from_camera,
                                                double position_sigma_m, const CameraModel& camera,
                                                const StrayMapParams& p);

 private:
  // Normal equations of the angularly weighted least-squares point closest to the rays:
  // sum of w P (X - c) = 0 with P = I - d d^T and w = 1 / (sigma_rad * depth)^2.
  struct Entry {
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();  // sum of w P
    Eigen::Vector3d b = Eigen::Vector3d::Zero();  // sum of w P c
    double s = 0;                                 // sum of w c^T P c (for the chi^2)
    int n = 0;                                    // rays
    double sigma_sum_rad = 0;                     // sum of the rays' sigma_rad
    StrayRay first;                               // the first ray (an entry of one ray)
    std::uint64_t last_added = 0;                 // add() counter at its latest ray
  };
  // The entry's point, once two rays have met (nullopt for one ray or parallel rays).
  static std::optional<Eigen::Vector3d> point(const Entry& e);
  // Sum of squared normalised angular residuals of the entry's rays about its point.
  static double chi2(const Entry& e, const Eigen::Vector3d& x);
  std::vector<Entry> entries_;
  std::uint64_t added_ = 0;
};

}  // namespace irpos::vision
