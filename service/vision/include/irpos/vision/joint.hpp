// The joint solve of several LED sets in view (issue #16): one camera pose from the LEDs of all
// of them, by Gauss-Newton on the reprojection error of every point, starting from the best
// single-set pose, and its covariance from all points.
//
// A set's three LEDs fix its six pose parameters exactly (P3P); six or more points over-determine
// the pose, and the sets' baseline (metres, against a set's 0.5-1 m arms) makes the position
// better conditioned. Which sets may be joined is the caller's rule (SitePipeline: only sets whose
// own pipeline gave a valid fix of the same camera pose); this unit only solves and says how well
// the points agree (JointPose::residual_px), so that an inconsistent join can be refused.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <span>

#include "irpos/vision/camera_model.hpp"
#include "irpos/vision/geometry.hpp"

namespace irpos::vision {

// One LED seen in the image.
struct JointPoint {
  Eigen::Vector3d world_m = Eigen::Vector3d::Zero();  // the LED, world frame, metres
  cv::Point2d image_px;                               // its blob's centroid, distorted pixels
};

struct JointParams {
  int max_iterations = 10;          // Gauss-Newton steps at most
  double tolerance = 1e-10;         // stop when the step (radians and metres) is shorter
  double centroid_sigma_px = 0.05;  // 1-sigma centroid noise of every point, pixels
};

struct JointPose {
  Pose world_from_camera;  // rotation: world_from_camera of the optical frame; translation: centre
  // Position covariance, world frame, m^2: the position block of (J^T W J)^-1 over all points
  // (W the inverse centroid covariance in the normalised image plane), the first-order
  // propagation the single-set covariance uses (resection.hpp), with six unknowns of all points.
  Eigen::Matrix3d position_cov_m2 = Eigen::Matrix3d::Zero();
  double residual_px = 0;  // RMS reprojection error of all points with this pose, pixels
  int iterations = 0;      // Gauss-Newton steps taken
};

// The pose that minimises the weighted reprojection error of `points` (at least 4), from `start`
// (the best single-set pose). nullopt when a point lies behind the camera, the normal equations
// are singular or the iteration does not converge: then no joint pose (the caller keeps the
// single-set fix).
std::optional<JointPose> solveJoint(const CameraModel& camera, std::span<const JointPoint> points,
                                    const Pose& start, const JointParams& params = {});

}  // namespace irpos::vision
