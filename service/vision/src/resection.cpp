#include "irpos/vision/resection.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace irpos::vision {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Angles below this are treated as an exact match: the angle functions are only accurate to a few
// ulps of ~1 rad, so a Newton step computed from a smaller residual is pure rounding noise.
constexpr double kAngleMatchedRad = 1e-12;
// A small step alone is not enough to call it converged; the residual must be small as well (it is
// ~1e-15 at a true root, this only rejects stalls at a non-root).
constexpr double kAngleAcceptRad = 1e-8;
// |det J| / (|j0| |j1| |j2|) below this: the Jacobian's columns are numerically dependent.
// Scale-free (a far camera has tiny but well-conditioned derivatives). Rounding leaves far less
// than this in a truly singular J (the finite differences it was set for left ~1e-9); a healthy
// J is > 1e-2.
constexpr double kMinHadamardRatio = 1e-7;

// The paper's angles for three rays of any non-zero length and, with d_rays, their derivatives
// by the rays (columns 0-2: d phi / d a, 3-5: by b, 6-8: by c; analytic, issue #15: before,
// central differences cost six more angle evaluations per Jacobian). Non-finite angles (and
// derivatives) when a and c are parallel (the plane, hence X, is undefined) or a ray is zero.
ResectionAngles anglesFromRays(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c, AngleRayJacobian* d_rays = nullptr) {
  // atan2 forms throughout: accurate near 0 and pi, unlike acos.
  const Eigen::Vector3d ac = a.cross(c);
  const double ac_norm = ac.norm();
  const double scale = a.norm() * c.norm();
  if (!(ac_norm > 1e-14 * scale) || !(b.squaredNorm() > 0)) {
    if (d_rays) d_rays->setConstant(kNaN);
    return {kNaN, kNaN, kNaN};
  }
  const Eigen::Vector3d m = ac / ac_norm;
  const double b_m = b.dot(m);
  const Eigen::Vector3d x = b - b_m * m;  // projection of b onto span(a, c)
  ResectionAngles out;
  out.phi1_rad = std::atan2(ac_norm, a.dot(c));
  // a and x both lie in the plane normal to m, so (a x x).m is the signed |a x x|.
  out.phi2_rad = std::atan2(a.cross(x).dot(m), a.dot(x));
  // x is the foot of b in the plane, so angle(x, b) = atan2(b.m, |x|), already signed by b.m.
  out.phi3_rad = std::atan2(b_m, x.norm());
  if (d_rays) {
    // In the orthonormal frame (a^, m x a^, m): b = |x| (cos phi2, sin phi2, 0) + (b.m) m, so
    // phi2 = atan2(q, p) with p = b.a^, q = b.(m x a^) = N / (|a| K), N = (a x b).(a x c)
    // = (a.a)(b.c) - (a.b)(a.c), K = |a x c|; phi3 = asin(b.m / |b|), m moving with a and c.
    const double a_n = a.norm();
    const double c_n = c.norm();
    const Eigen::Vector3d a_hat = a / a_n;
    const Eigen::Vector3d c_hat = c / c_n;
    const double k = ac_norm;
    const double h = x.norm();
    const double h2 = h * h;
    const double ab = a.dot(b), a_c = a.dot(c), bc = b.dot(c), aa = a_n * a_n;
    const double p = b.dot(a_hat);
    const double q = (aa * bc - ab * a_c) / (a_n * k);
    // phi1 = angle(a, c): each ray's derivative is the unit direction away from the other ray,
    // perpendicular to it, over its length.
    const Eigen::Vector3d d1_da = -m.cross(a_hat) / a_n;
    const Eigen::Vector3d d1_dc = -c_hat.cross(m) / c_n;
    // dK / da, dK / dc and dN / da, dN / dc.
    const Eigen::Vector3d dk_da = (c_n * c_n * a - a_c * c) / k;
    const Eigen::Vector3d dk_dc = (aa * c - a_c * a) / k;
    const Eigen::Vector3d dn_da = 2.0 * bc * a - a_c * b - ab * c;
    const Eigen::Vector3d dn_dc = aa * b - ab * a;
    const Eigen::Vector3d dq_da = dn_da / (a_n * k) - q * (a_hat / a_n + dk_da / k);
    const Eigen::Vector3d dq_dc = dn_dc / (a_n * k) - q * dk_dc / k;
    const Eigen::Vector3d dp_da = (b - p * a_hat) / a_n;
    const Eigen::Vector3d d2_da = (p * dq_da - q * dp_da) / h2;
    const Eigen::Vector3d d2_db = (p * m.cross(a_hat) - q * a_hat) / h2;
    const Eigen::Vector3d d2_dc = p * dq_dc / h2;
    // phi3: d(b.m) / |x|, with dm = (I - m m^T) d(a x c) / K.
    const Eigen::Vector3d d3_da = c.cross(x) / (h * k);
    const Eigen::Vector3d d3_db = (h2 * m - b_m * x) / (h * b.squaredNorm());
    const Eigen::Vector3d d3_dc = x.cross(a) / (h * k);
    d_rays->row(0) << d1_da.transpose(), 0.0, 0.0, 0.0, d1_dc.transpose();
    d_rays->row(1) << d2_da.transpose(), d2_db.transpose(), d2_dc.transpose();
    d_rays->row(2) << d3_da.transpose(), d3_db.transpose(), d3_dc.transpose();
  }
  return out;
}

bool wellConditioned(const Eigen::Matrix3d& j) {
  const double col_product = j.col(0).norm() * j.col(1).norm() * j.col(2).norm();
  const double det = j.determinant();
  return std::isfinite(det) && col_product > 0 && std::abs(det) > kMinHadamardRatio * col_product;
}

bool allFinite(const LedPoints& leds) {
  return leds[0].allFinite() && leds[1].allFinite() && leds[2].allFinite();
}

// Horizontal unit normal of the vertical plane through A and C, pointing to the side of B: the
// tripod's "front" for any layout (+x for the default one). Zero for a degenerate layout.
Eigen::Vector3d frontDirection(const LedPoints& leds) {
  Eigen::Vector3d h = (leds[2] - leds[0]).cross(Eigen::Vector3d::UnitZ());
  const double norm = h.norm();
  if (!(norm > 1e-9)) return Eigen::Vector3d::Zero();
  h /= norm;
  const double side = (leds[1] - leds[0]).dot(h);
  if (!(std::abs(side) > 1e-9)) return Eigen::Vector3d::Zero();
  return side > 0 ? h : Eigen::Vector3d(-h);
}

}  // namespace

ResectionAngles anglesFromBearings(const Bearings& abc) {
  return anglesFromRays(abc[0], abc[1], abc[2]);
}

ResectionAngles anglesFromRaysWithJacobian(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                           const Eigen::Vector3d& c, AngleRayJacobian& d_rays) {
  return anglesFromRays(a, b, c, &d_rays);
}

ResectionAngles anglesAtPosition(const Eigen::Vector3d& n, const LedPoints& leds) {
  // The angles do not depend on the rays' lengths, so unnormalised directions suffice.
  return anglesFromRays(leds[0] - n, leds[1] - n, leds[2] - n);
}

ResectionAngles anglesAtPositionWithJacobian(const Eigen::Vector3d& n, const LedPoints& leds,
                                             Eigen::Matrix3d& d_n) {
  AngleRayJacobian d_rays;
  const ResectionAngles out = anglesFromRays(leds[0] - n, leds[1] - n, leds[2] - n, &d_rays);
  // Every ray is LED - n: d ray / d n = -I.
  d_n = -(d_rays.block<3, 3>(0, 0) + d_rays.block<3, 3>(0, 3) + d_rays.block<3, 3>(0, 6));
  return out;
}

NewtonResult resectNewton(const ResectionAngles& measured, const LedPoints& leds,
                          const Eigen::Vector3d& start_m, const NewtonParams& params) {
  NewtonResult result;
  result.position_m = start_m;
  result.angle_error_rad = kInf;
  const Eigen::Vector3d target = measured.vector();
  if (!target.allFinite() || !start_m.allFinite() || !allFinite(leds)) return result;

  Eigen::Vector3d n = start_m;
  Eigen::Matrix3d j;
  // One angle evaluation per step gives the residual and the Jacobian.
  Eigen::Vector3d f = anglesAtPositionWithJacobian(n, leds, j).vector() - target;
  bool small_step = false;
  while (f.allFinite() && j.allFinite()) {
    // Record the last finite state, so a later failure still reports a sane position.
    result.position_m = n;
    result.jacobian = j;
    result.angle_error_rad = f.norm();
    if (result.angle_error_rad < kAngleMatchedRad ||
        (small_step && result.angle_error_rad < kAngleAcceptRad)) {
      result.converged = true;
      break;
    }
    if (small_step || result.iterations >= params.max_iterations || !wellConditioned(j)) break;
    const Eigen::Vector3d delta = j.partialPivLu().solve(f);
    if (!delta.allFinite()) break;
    const double p = result.iterations < params.damped_iterations ? params.damping : 1.0;
    const Eigen::Vector3d step = p * delta;
    n -= step;
    ++result.iterations;
    small_step = step.norm() < params.tolerance_m;
    f = anglesAtPositionWithJacobian(n, leds, j).vector() - target;
  }
  return result;
}

std::vector<CameraPoseSolution> solveAp3p(const Bearings& abc, const LedPoints& leds) {
  std::vector<CameraPoseSolution> out;
  std::array<cv::Point2d, 3> image;
  std::array<cv::Point3d, 3> object;
  for (std::size_t i = 0; i < 3; ++i) {
    const Eigen::Vector3d& b = abc[i];
    if (!b.allFinite() || !(b.z() > 0) || !leds[i].allFinite()) return out;
    image[i] = {b.x() / b.z(), b.y() / b.z()};
    object[i] = {leds[i].x(), leds[i].y(), leds[i].z()};
  }
  // Headers over the stack arrays: no copies for the inputs.
  const cv::Mat image_mat(3, 1, CV_64FC2, image.data());
  const cv::Mat object_mat(3, 1, CV_64FC3, object.data());
  const cv::Matx33d identity = cv::Matx33d::eye();
  std::vector<cv::Vec3d> rvecs;
  std::vector<cv::Vec3d> tvecs;
  int count = 0;
  try {
    count = cv::solveP3P(object_mat, image_mat, identity, cv::noArray(), rvecs, tvecs,
                         cv::SOLVEPNP_AP3P);
  } catch (const cv::Exception&) {
    return out;  // OpenCV asserts on degenerate input; the caller only needs "no solution"
  }
  const std::size_t n =
      std::min({static_cast<std::size_t>(std::max(count, 0)), rvecs.size(), tvecs.size()});
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d r(rvecs[i][0], rvecs[i][1], rvecs[i][2]);
    const Eigen::Vector3d t(tvecs[i][0], tvecs[i][1], tvecs[i][2]);
    if (!r.allFinite() || !t.allFinite()) continue;
    const double angle = r.norm();
    const Eigen::Quaterniond camera_from_tripod =
        angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle))
                  : Eigen::Quaterniond::Identity();
    const Pose pose{camera_from_tripod, t};
    out.push_back({pose.inverse()});
  }
  return out;
}

bool isAdmissible(const Pose& tripod_from_camera, const LedPoints& leds) {
  const Eigen::Vector3d& centre = tripod_from_camera.translation;
  if (!centre.allFinite() || !tripod_from_camera.rotation.coeffs().allFinite() ||
      !allFinite(leds)) {
    return false;
  }
  // In front: on the side of the front LED B of the vertical plane through A and C.
  const Eigen::Vector3d front = frontDirection(leds);
  if (!((centre - leds[0]).dot(front) > 0)) return false;
  // Looking towards the LEDs: all three at positive depth.
  const Pose camera_from_tripod = tripod_from_camera.inverse();
  std::array<Eigen::Vector3d, 3> p;
  for (std::size_t i = 0; i < 3; ++i) {
    p[i] = camera_from_tripod * leds[i];
    if (!(p[i].z() > 0)) return false;
  }
  // Roll within +-90 deg: A (right LED) stays left of C in the image. Cross-multiplied, z > 0.
  return p[0].x() * p[2].z() < p[2].x() * p[0].z();
}

std::optional<CameraPoseSolution> chooseSolution(const std::vector<CameraPoseSolution>& solutions,
                                                 const std::optional<Eigen::Vector3d>& previous_m,
                                                 const LedPoints& leds) {
  // Rule: among the admissible solutions, with a previous fix the one nearest to it (the camera
  // moves little between frames); without one, the one seen most squarely from the front, i.e.
  // the largest cosine between (centre - midpoint of A and C) and the front direction (+x for the
  // default layout). Real P3P ambiguities sit at oblique positions, so this prefers the
  // configuration the flight area is laid out for.
  const bool use_previous = previous_m.has_value() && previous_m->allFinite();
  const Eigen::Vector3d front = frontDirection(leds);
  const Eigen::Vector3d mid = 0.5 * (leds[0] + leds[2]);
  std::optional<CameraPoseSolution> best;
  double best_score = kInf;  // lower is better
  for (const CameraPoseSolution& s : solutions) {
    if (!isAdmissible(s.tripod_from_camera, leds)) continue;
    const Eigen::Vector3d& c = s.tripod_from_camera.translation;
    double score = 0;
    if (use_previous) {
      score = (c - *previous_m).squaredNorm();
    } else {
      const Eigen::Vector3d r = c - mid;
      const double len = r.norm();
      score = len > 0 ? -r.dot(front) / len : 0.0;
    }
    if (score < best_score) {
      best_score = score;
      best = s;
    }
  }
  return best;
}

Eigen::Quaterniond orientationFromBearings(const Eigen::Vector3d& position_m, const Bearings& abc,
                                           const LedPoints& leds) {
  // Maximise sum d_i . (R b_i) = <R, M> with M = sum d_i b_i^T: R = U diag(1, 1, det(U V^T)) V^T.
  // Non-finite result for non-finite input or when the directions do not fix the rotation.
  const Eigen::Quaterniond invalid(kNaN, kNaN, kNaN, kNaN);
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < 3; ++i) {
    const Eigen::Vector3d d = leds[i] - position_m;
    const double dn = d.norm();
    const double bn = abc[i].norm();
    if (!(dn > 0) || !(bn > 0) || !std::isfinite(dn) || !std::isfinite(bn)) return invalid;
    m += (d / dn) * (abc[i] / bn).transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // Two independent directions are needed; with one the rotation about it is free.
  if (!(svd.singularValues()[1] > 1e-12 * svd.singularValues()[0])) return invalid;
  const Eigen::Matrix3d& u = svd.matrixU();
  const Eigen::Matrix3d& v = svd.matrixV();
  Eigen::Vector3d s(1.0, 1.0, (u * v.transpose()).determinant() > 0 ? 1.0 : -1.0);
  const Eigen::Matrix3d r = u * s.asDiagonal() * v.transpose();
  return Eigen::Quaterniond(r).normalized();
}

std::optional<Eigen::Matrix3d> positionCovariance(const std::array<Eigen::Vector2d, 3>& normalized,
                                                  const Eigen::Matrix<double, 6, 6>& cov_xy,
                                                  const Eigen::Vector3d& position_m,
                                                  const LedPoints& leds) {
  if (!cov_xy.allFinite() || !position_m.allFinite() || !allFinite(leds)) return std::nullopt;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!normalized[i].allFinite()) return std::nullopt;
  }
  // G = d phi / d(x_A, y_A, x_B, y_B, x_C, y_C). The angles do not depend on the rays' lengths,
  // so the rays (x, y, 1) stand for the bearings, and d ray / d(x, y) is the identity's first two
  // columns: G is the x and y columns of each ray's derivative.
  const auto ray = [&](std::size_t i) {
    return Eigen::Vector3d(normalized[i].x(), normalized[i].y(), 1.0);
  };
  AngleRayJacobian d_rays;
  anglesFromRays(ray(0), ray(1), ray(2), &d_rays);
  Eigen::Matrix<double, 3, 6> g;
  for (int i = 0; i < 3; ++i) g.block<3, 2>(0, 2 * i) = d_rays.block<3, 2>(0, 3 * i);
  Eigen::Matrix3d j;
  anglesAtPositionWithJacobian(position_m, leds, j);
  if (!g.allFinite() || !j.allFinite() || !wellConditioned(j)) return std::nullopt;
  const Eigen::Matrix<double, 3, 6> a = j.partialPivLu().solve(g);  // J^-1 G
  Eigen::Matrix3d cov = a * cov_xy * a.transpose();
  cov = 0.5 * (cov + cov.transpose()).eval();  // exact symmetry despite rounding
  if (!cov.allFinite()) return std::nullopt;
  return cov;
}

}  // namespace irpos::vision
