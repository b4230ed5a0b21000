#include "irpos/vision/joint.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

namespace irpos::vision {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// One point's measurement in the normalised image plane and its information matrix.
struct Measured {
  Eigen::Vector3d world_m;
  Eigen::Vector2d xy;           // undistorted normalised point
  Eigen::Matrix2d information;  // inverse covariance of xy
};

}  // namespace

std::optional<JointPose> solveJoint(const CameraModel& camera, std::span<const JointPoint> points,
                                    const Pose& start, const JointParams& params) {
  if (points.size() < 4) return std::nullopt;
  // The residuals live in the normalised image plane (undistorted once, as the single-set
  // resection does), weighted by the centroid noise carried through the undistortion, so the
  // covariance is the same first-order propagation as positionCovariance's.
  std::vector<Measured> m;
  m.reserve(points.size());
  const double var = params.centroid_sigma_px * params.centroid_sigma_px;
  for (const JointPoint& p : points) {
    const UndistortedPoint u = undistortPoint(camera, p.image_px);
    const Eigen::Matrix2d cov = var * u.d_normalized_d_px * u.d_normalized_d_px.transpose();
    if (!(cov.determinant() > 0)) return std::nullopt;
    m.push_back({p.world_m, u.normalized, cov.inverse()});
  }
  // Unknowns: a rotation increment in the camera frame (world_from_camera = R exp([d]x)) and the
  // camera centre c in the world. A camera point p = R^T (X - c); dp/dd = [p]x, dp/dc = -R^T.
  Eigen::Matrix3d rotation = start.rotation.normalized().toRotationMatrix();
  Eigen::Vector3d centre = start.translation;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  Matrix6 normal = Matrix6::Zero();
  const auto build = [&](Matrix6& h, Vector6& g) {
    h.setZero();
    g.setZero();
    for (const Measured& q : m) {
      const Eigen::Vector3d p = rotation.transpose() * (q.world_m - centre);
      if (!(p.z() > 1e-6)) return false;
      const Eigen::Vector2d r = p.head<2>() / p.z() - q.xy;
      Eigen::Matrix<double, 2, 3> d_pi;
      d_pi << 1 / p.z(), 0, -p.x() / (p.z() * p.z()), 0, 1 / p.z(), -p.y() / (p.z() * p.z());
      Eigen::Matrix<double, 2, 6> j;
      j.leftCols<3>() = d_pi * skew(p);
      j.rightCols<3>() = -d_pi * rotation.transpose();
      h += j.transpose() * q.information * j;
      g += j.transpose() * q.information * r;
    }
    return true;
  };
  JointPose out;
  bool converged = false;
  for (int it = 0; it < params.max_iterations; ++it) {
    Vector6 g;
    if (!build(normal, g)) return std::nullopt;
    const Eigen::LDLT<Matrix6> ldlt(normal);
    if (ldlt.info() != Eigen::Success) return std::nullopt;
    const Vector6 step = -ldlt.solve(g);
    if (!step.allFinite()) return std::nullopt;
    rotation = rotation * Eigen::AngleAxisd(step.head<3>().norm(),
                                            step.head<3>().norm() > 0
                                                ? Eigen::Vector3d(step.head<3>().normalized())
                                                : Eigen::Vector3d::UnitX())
                              .toRotationMatrix();
    centre += step.tail<3>();
    out.iterations = it + 1;
    if (step.norm() < params.tolerance) {
      converged = true;
      break;
    }
  }
  if (!converged) return std::nullopt;
  // The covariance at the solution (the last step was below the tolerance: the same point).
  Vector6 g;
  if (!build(normal, g)) return std::nullopt;
  const Eigen::FullPivLU<Matrix6> lu(normal);
  if (!lu.isInvertible()) return std::nullopt;
  const Matrix6 cov = lu.inverse();
  out.position_cov_m2 =
      0.5 * (cov.bottomRightCorner<3, 3>() + cov.bottomRightCorner<3, 3>().transpose());
  out.world_from_camera.rotation = Eigen::Quaterniond(rotation).normalized();
  out.world_from_camera.translation = centre;
  // The residual where the detector measured: in distorted pixels, as Fix::residual_px.
  const Pose camera_from_world = out.world_from_camera.inverse();
  double sq = 0;
  for (const JointPoint& p : points) {
    const auto px = project(camera, camera_from_world * p.world_m);
    if (!px) return std::nullopt;
    const cv::Point2d e = *px - p.image_px;
    sq += e.dot(e);
  }
  out.residual_px = std::sqrt(sq / static_cast<double>(points.size()));
  return out;
}

}  // namespace irpos::vision
