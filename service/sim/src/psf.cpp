#include "psf.hpp"

#include <algorithm>
#include <cmath>

#include "draw.hpp"

namespace irpos::sim {

namespace {
constexpr double kMinElongation = 1e-3;  // below this the core is drawn as a round Gaussian
constexpr int kMaxBlurSamples = 24;      // motion blur: at most this many core copies
}  // namespace

Psf::Psf(const vision::CameraModel& camera, const OpticsConfig& optics)
    : principal_(camera.cx_px, camera.cy_px),
      half_diag_px_(0.5 * std::hypot(camera.width_px, camera.height_px)),
      optics_(optics) {}

Psf::Shape Psf::shape(const cv::Point2d& centre, double sigma_px) const {
  const cv::Point2d d = centre - principal_;
  const double r = std::hypot(d.x, d.y);
  const double rho2 = (r / half_diag_px_) * (r / half_diag_px_);
  Shape s;
  s.radial_px = sigma_px * (1.0 + optics_.astigmatism_radial * rho2);
  s.tangential_px = sigma_px * (1.0 + optics_.astigmatism_tangential * rho2);
  s.dir = r > 1e-9 ? cv::Point2d(d.x / r, d.y / r) : cv::Point2d(1, 0);
  return s;
}

void Psf::add(cv::Mat& signal, std::vector<cv::Rect>& touched, const Spot& spot) const {
  const Shape sh = shape(spot.centre, spot.sigma_px);
  // Motion blur: copies of the core along the path, spaced at most half a sigma apart.
  const double path = std::hypot(spot.motion_px.x, spot.motion_px.y);
  const int n =
      std::clamp(static_cast<int>(std::ceil(path / (0.5 * sh.tangential_px))), 1, kMaxBlurSamples);
  for (int k = 0; k < n; ++k) {
    const double u = n == 1 ? 0.0 : (k + 0.5) / n - 0.5;
    const cv::Point2d c = spot.centre + u * spot.motion_px;
    const double amp = spot.amp_dn / n;
    if (sh.radial_px - sh.tangential_px < kMinElongation * sh.tangential_px) {
      touched.push_back(addGaussian(signal, c, amp, sh.radial_px));
    } else {
      touched.push_back(addEllipticalGaussian(signal, c, amp, sh.radial_px, sh.tangential_px,
                                              sh.dir.x, sh.dir.y));
    }
  }
  // The wide parts: much wider than any blur of a short exposure, drawn once at mid-exposure.
  touched.push_back(addGaussian(signal, spot.centre, kHaloFraction * spot.amp_dn,
                                kHaloSigmaScale * spot.sigma_px + kHaloSigmaAddPx));
  touched.push_back(
      addMoffat(signal, spot.centre, optics_.skirt_fraction * spot.amp_dn, optics_.skirt_alpha_px));
  touched.push_back(addGaussian(signal, spot.centre, optics_.glare_fraction * spot.amp_dn,
                                optics_.glare_sigma_px));
}

double Psf::value(const Spot& spot, const cv::Point2d& p) const {
  const Shape sh = shape(spot.centre, spot.sigma_px);
  const cv::Point2d d = p - spot.centre;
  const double u = d.x * sh.dir.x + d.y * sh.dir.y, v = -d.x * sh.dir.y + d.y * sh.dir.x;
  const double r2 = d.x * d.x + d.y * d.y;
  const double core = std::exp(-0.5 * (u * u / (sh.radial_px * sh.radial_px) +
                                       v * v / (sh.tangential_px * sh.tangential_px)));
  const double hs = kHaloSigmaScale * spot.sigma_px + kHaloSigmaAddPx;
  const double halo = kHaloFraction * std::exp(-0.5 * r2 / (hs * hs));
  const double s = 1.0 + r2 / (optics_.skirt_alpha_px * optics_.skirt_alpha_px);
  const double skirt = optics_.skirt_alpha_px > 0 ? optics_.skirt_fraction / (s * std::sqrt(s)) : 0;
  const double gs = optics_.glare_sigma_px;
  const double glare = gs > 0 ? optics_.glare_fraction * std::exp(-0.5 * r2 / (gs * gs)) : 0;
  return spot.amp_dn * (core + halo + skirt + glare);
}

}  // namespace irpos::sim
