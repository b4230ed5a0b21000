#include "irpos/vision/stray_map.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace irpos::vision {
namespace {

// Two rays meet only in front of both cameras and farther than this from each: rays from one
// camera position (consecutive frames of a hover) always "meet" at the camera, which says nothing
// about where the source is. Nothing nearer the lens than this is an LED-sized point in focus.
constexpr double kMinDepthM = 0.1;

Eigen::Matrix3d perpendicular(const Eigen::Vector3d& d) {
  return Eigen::Matrix3d::Identity() - d * d.transpose();
}

// The chi^2 of k degrees of freedom within `sigmas` of its mean k (sd sqrt(2k)).
double chi2Bound(double k, double sigmas) {
  return k + sigmas * std::sqrt(2.0 * k);
}

}  // namespace

std::string validate(const StrayMapParams& p) {
  std::string why;
  if (p.max_entries < 0 || p.max_entries > 4096) why += "max_entries must be in [0, 4096]; ";
  if (p.min_rays < 3) why += "min_rays must be >= 3; ";
  if (!(p.gate_sigmas > 0) || !std::isfinite(p.gate_sigmas)) why += "gate_sigmas must be > 0; ";
  return why;
}

std::optional<Eigen::Vector3d> StrayMap::point(const Entry& e) {
  if (e.n < 2) return std::nullopt;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(e.a, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d ev = eig.eigenvalues();
  if (!(ev(0) > 1e-12 * ev(2))) return std::nullopt;  // parallel rays: no point
  return Eigen::Vector3d(e.a.ldlt().solve(e.b));
}

double StrayMap::chi2(const Entry& e, const Eigen::Vector3d& x) {
  return std::max(0.0, x.dot(e.a * x) - 2.0 * x.dot(e.b) + e.s);
}

bool StrayMap::add(const StrayRay& ray, const StrayMapParams& p) {
  if (p.max_entries <= 0 || !(ray.sigma_rad > 0)) return false;
  ++added_;
  const Eigen::Vector3d d = ray.direction.normalized();
  const Eigen::Vector3d& c = ray.origin_m;
  // The entry this ray meets best, in normalised distance, and the depth of the meeting.
  int best = -1;
  double best_z = p.gate_sigmas;
  double best_depth = 0;
  double best_first_depth = 0;
  for (std::size_t k = 0; k < entries_.size(); ++k) {
    const Entry& e = entries_[k];
    if (const auto x = point(e)) {
      const Eigen::Vector3d v = *x - c;
      const double t = v.dot(d);
      if (t < kMinDepthM) continue;
      const double angle = (v - t * d).norm() / v.norm();
      // The point's own uncertainty seen from here, as an angle.
      const double dof = 2.0 * e.n - 3.0;
      const double inflate = std::max(1.0, dof > 0 ? chi2(e, *x) / dof : 1.0);
      const Eigen::Matrix3d cov = e.a.inverse() * inflate;
      const Eigen::Matrix3d pp = perpendicular(d);
      const double point_rad = std::sqrt(std::max(0.0, (pp * cov * pp).trace() / 2.0)) / v.norm();
      const double z = angle / std::hypot(ray.sigma_rad, point_rad);
      if (z < best_z) best = static_cast<int>(k), best_z = z, best_depth = v.norm();
      continue;
    }
    // An entry of one ray: the closest points of the two lines.
    const Eigen::Vector3d& c1 = e.first.origin_m;
    const Eigen::Vector3d d1 = e.first.direction.normalized();
    const Eigen::Vector3d w = c1 - c;
    const double bb = d1.dot(d), dd = d1.dot(w), ee = d.dot(w);
    const double den = 1.0 - bb * bb;
    if (den < 1e-12) continue;  // parallel
    const double t1 = (bb * ee - dd) / den;
    const double t2 = (ee - bb * dd) / den;
    if (t1 < kMinDepthM || t2 < kMinDepthM) continue;
    const double gap = ((c1 + t1 * d1) - (c + t2 * d)).norm();
    const double z = gap / std::hypot(e.first.sigma_rad * t1, ray.sigma_rad * t2);
    if (z < best_z) {
      best = static_cast<int>(k), best_z = z, best_depth = t2, best_first_depth = t1;
    }
  }
  const auto accumulate = [](Entry& e, const StrayRay& r, double depth) {
    const Eigen::Vector3d dir = r.direction.normalized();
    const double s = r.sigma_rad * depth;
    const double wgt = 1.0 / (s * s);
    const Eigen::Matrix3d pp = perpendicular(dir);
    e.a += wgt * pp;
    e.b += wgt * (pp * r.origin_m);
    e.s += wgt * r.origin_m.dot(pp * r.origin_m);
  };
  if (best >= 0) {
    Entry& e = entries_[static_cast<std::size_t>(best)];
    if (e.n == 1) accumulate(e, e.first, best_first_depth);
    accumulate(e, ray, best_depth);
    ++e.n;
    e.sigma_sum_rad += ray.sigma_rad;
    e.last_added = added_;
    return true;
  }
  Entry fresh;
  fresh.first = ray;
  fresh.first.direction = d;
  fresh.n = 1;
  fresh.sigma_sum_rad = ray.sigma_rad;
  fresh.last_added = added_;
  if (entries_.size() < static_cast<std::size_t>(p.max_entries)) {
    entries_.push_back(fresh);
    return true;
  }
  // Full: the least supported entry goes (the oldest of those), never a better one.
  auto victim =
      std::min_element(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
        return a.n != b.n ? a.n < b.n : a.last_added < b.last_added;
      });
  if (victim->n > 1) return false;
  *victim = fresh;
  return true;
}

std::vector<StraySource> StrayMap::mapped(const std::array<Eigen::Vector3d, 3>& leds,
                                          const StrayMapParams& p) const {
  std::vector<StraySource> out;
  for (const Entry& e : entries_) {
    if (e.n < p.min_rays) continue;
    const auto x = point(e);
    if (!x) continue;
    // Rays that do not meet in one point (a moving source, a blob that is sometimes one thing,
    // sometimes another) are no static source.
    const double dof = 2.0 * e.n - 3.0;
    const double c2 = chi2(e, *x);
    if (c2 > chi2Bound(dof, p.gate_sigmas)) continue;
    StraySource s;
    s.position_m = *x;
    const double inflate = std::max(1.0, c2 / dof);
    s.cov_m2 = e.a.inverse() * inflate;
    s.rays = e.n;
    s.sighting_sigma_rad = e.sigma_sum_rad / e.n * std::sqrt(inflate);
    // An LED must never be mapped as a stray: an entry whose uncertainty reaches an LED is not
    // told from it.
    const Eigen::Matrix3d info = s.cov_m2.inverse();
    bool clear = true;
    for (const auto& led : leds) {
      const Eigen::Vector3d dl = led - *x;
      clear = clear && dl.dot(info * dl) > p.gate_sigmas * p.gate_sigmas;
    }
    if (clear) out.push_back(s);
  }
  return out;
}

std::optional<StrayPrediction> StrayMap::predict(const StraySource& source,
                                                 const Pose& tripod_from_camera,
                                                 double position_sigma_m, const CameraModel& camera,
                                                 const StrayMapParams& p) {
  const Pose camera_from_tripod = tripod_from_camera.inverse();
  const Eigen::Vector3d xc = camera_from_tripod * source.position_m;
  const auto px = project(camera, xc);
  if (!px) return std::nullopt;
  // Pinhole Jacobian of the projection (the distortion's own slope is near 1 where it matters).
  const double f = 0.5 * (camera.fx_px + camera.fy_px);
  Eigen::Matrix<double, 2, 3> j;
  j << 1, 0, -xc.x() / xc.z(), 0, 1, -xc.y() / xc.z();
  j *= f / xc.z();
  const Eigen::Matrix3d r = camera_from_tripod.rotation.toRotationMatrix();
  const Eigen::Matrix2d cov = j * r * source.cov_m2 * r.transpose() * j.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov, Eigen::EigenvaluesOnly);
  // The pose was resected from the LEDs: an error in its position is compensated by its
  // orientation at the LEDs' distance, and shows at the source as parallax.
  const double range = tripod_from_camera.translation.norm();
  const double parallax =
      range > 0 ? f * position_sigma_m * std::abs(1.0 / xc.z() - 1.0 / range) : 0.0;
  StrayPrediction out;
  out.image_px = *px;
  const double sighting = f * source.sighting_sigma_rad;
  out.sigma_px = std::sqrt(std::max(0.0, eig.eigenvalues().maxCoeff()) + parallax * parallax +
                           sighting * sighting);
  const double g = p.gate_sigmas * out.sigma_px;
  if (px->x < -g || px->y < -g || px->x > camera.width_px - 1 + g ||
      px->y > camera.height_px - 1 + g) {
    return std::nullopt;
  }
  return out;
}

}  // namespace irpos::vision
