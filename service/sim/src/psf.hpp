// The simulated lens's point spread function: an (astigmatic) Gaussian core, a narrow halo, a wide
// Moffat skirt and a veiling glare, optionally smeared along the image motion over the exposure.
// The same model draws a spot and evaluates it noise-free at a point (for the truth's
// separability rule), so both always agree.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "irpos/sim/scenario.hpp"

namespace irpos::sim {

// One point light in the image.
struct Spot {
  cv::Point2d centre;     // image position at mid-exposure, pixels
  cv::Point2d motion_px;  // image displacement over the exposure (end - start), pixels
  double amp_dn = 0;      // core peak above background, DN (unclipped)
  double sigma_px = 1.0;  // round core sigma before astigmatism, pixels
};

class Psf {
 public:
  Psf(const vision::CameraModel& camera, const OpticsConfig& optics);

  // Core sigmas along and across the radius from the principal point at `centre`, and the unit
  // radial direction.
  struct Shape {
    double radial_px;      // sigma along the radius
    double tangential_px;  // sigma across it
    cv::Point2d dir;       // unit radial direction (x axis at the principal point)
  };
  Shape shape(const cv::Point2d& centre, double sigma_px) const;

  // Adds the spot to the signal (DN above the pedestal); appends the rectangles it touched.
  void add(cv::Mat& signal, std::vector<cv::Rect>& touched, const Spot& spot) const;
  // Noise-free signal of the spot at `p` (no motion blur, no clipping), DN.
  double value(const Spot& spot, const cv::Point2d& p) const;

 private:
  cv::Point2d principal_;  // principal point, pixels
  double half_diag_px_;    // half the image diagonal, pixels
  OpticsConfig optics_;
};

// Halo: a wider, weaker Gaussian around the core (the optics' near scatter).
inline constexpr double kHaloFraction = 0.001;  // halo peak / core peak
inline constexpr double kHaloSigmaScale = 3.0;  // halo sigma = scale * core sigma + add
inline constexpr double kHaloSigmaAddPx = 2.0;

}  // namespace irpos::sim
