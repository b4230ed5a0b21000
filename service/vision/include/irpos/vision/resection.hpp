// 3-point spatial resection: the paper's damped-Newton method on the angles phi1..phi3, a
// closed-form P3P (OpenCV AP3P) as cross-check and fallback initialiser, the orientation from the
// bearings once the position is known, and the position covariance.
//
// All positions are in the tripod frame (metres); bearings are unit vectors in the camera optical
// frame, in image order A, B, C (see LedLayout). No image processing happens here.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

#include "irpos/vision/geometry.hpp"

namespace irpos::vision {

using Bearings = std::array<Eigen::Vector3d, 3>;   // unit rays to A, B, C, camera frame
using LedPoints = std::array<Eigen::Vector3d, 3>;  // A, B, C, tripod frame, metres

// The paper's three angles, with one change. With rays a, b, c, the base ray x is the projection
// of b onto the plane spanned by a and c (the ray through X', where the image line A'C' meets the
// perpendicular dropped from ray b onto plane N-A'-C'). phi1 = angle(a, c); phi2 = angle(a, x),
// signed about m = a x c (positive towards c, as when B lies between A and C); phi3 =
// angle(x, b), signed: positive when b lies on the side of m.
// The paper's phi1 = angle(a, b) is not used: a, x, b form a right spherical triangle, so
// cos(angle(a, b)) = cos phi2 cos phi3 and that set has rank 2 (d phi / d n is singular
// everywhere; c would only enter through the plane). With angle(a, c) the three angles fix the
// rays up to a rotation, so every root is a true P3P solution.
// Unlike a 2-D foot in the image plane this does not depend on the camera's rotation, so the same
// function evaluates the model angles at an assumed position n exactly.
struct ResectionAngles {
  double phi1_rad = 0;  // angle A-N-C (the paper: A-N-B, see above)
  double phi2_rad = 0;  // signed angle A-N-X
  double phi3_rad = 0;  // signed angle X-N-B

  Eigen::Vector3d vector() const { return {phi1_rad, phi2_rad, phi3_rad}; }
};

ResectionAngles anglesFromBearings(const Bearings& abc);
// The angles the LEDs would subtend seen from camera position n (tripod frame).
ResectionAngles anglesAtPosition(const Eigen::Vector3d& n, const LedPoints& leds);

// d (phi1, phi2, phi3) / d (a, b, c) for three rays a, b, c: columns 0-2 by a, 3-5 by b, 6-8 by
// c (rad per unit of ray length).
using AngleRayJacobian = Eigen::Matrix<double, 3, 9>;

// The angles of three rays of any non-zero length (as anglesFromBearings, bit for bit) and their
// analytic derivatives by the rays; NaN derivatives where the angles are undefined.
ResectionAngles anglesFromRaysWithJacobian(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                           const Eigen::Vector3d& c, AngleRayJacobian& d_rays);
// anglesAtPosition and d phi / d n (rad/m), analytic: what Newton and the covariance use.
ResectionAngles anglesAtPositionWithJacobian(const Eigen::Vector3d& n, const LedPoints& leds,
                                             Eigen::Matrix3d& d_n);

struct NewtonParams {
  int max_iterations = 10;     // the paper stops after 10
  int damped_iterations = 4;   // the first iterations are scaled by `damping` (the paper's p)
  double damping = 0.5;        // p, 0 < p <= 1
  double tolerance_m = 1e-10;  // stop when the step is shorter than this
  // The paper starts "some metres in front of the LEDs": tripod-frame start without a prior fix.
  Eigen::Vector3d default_start_m{3.0, 0.0, 0.0};
};

struct NewtonResult {
  bool converged = false;                                // step below tolerance and angles matched
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // camera centre, tripod frame
  int iterations = 0;                                    // Newton steps taken
  double angle_error_rad = 0;                            // |phi(n) - phi_measured| at the result
  Eigen::Matrix3d jacobian = Eigen::Matrix3d::Zero();    // d phi / d n at the result (rad/m)
};

// X_{n+1} = X_n - p J(X_n)^-1 f(X_n), p = damping for the first damped_iterations, then 1.
// A singular Jacobian or a non-finite step ends the iteration unconverged.
NewtonResult resectNewton(const ResectionAngles& measured, const LedPoints& leds,
                          const Eigen::Vector3d& start_m, const NewtonParams& params);

// Camera pose in the tripod frame: tripod_from_camera (rotation maps camera rays to tripod frame,
// translation is the camera centre).
struct CameraPoseSolution {
  Pose tripod_from_camera;
};

// All real solutions of the closed-form P3P (cv::solveP3P, SOLVEPNP_AP3P) for the bearings; 0 to 4.
std::vector<CameraPoseSolution> solveAp3p(const Bearings& abc, const LedPoints& leds);

// The paper's constraints on a solution: the camera is in front of the tripod (on the +x side of
// the line through the left and right LED, i.e. the side of the front LED) and looks towards the
// LEDs, and its roll about the optical axis is within +-90 deg so that A, B, C keep their image
// order (A left of C). With `previous`, the admissible solution closest to it wins; otherwise the
// one closest to the optical axis facing the tripod. nullopt when none is admissible.
// `leds` (image order) define "front" and the image order; pass the configured layout.
std::optional<CameraPoseSolution> chooseSolution(const std::vector<CameraPoseSolution>& solutions,
                                                 const std::optional<Eigen::Vector3d>& previous_m,
                                                 const LedPoints& leds);
bool isAdmissible(const Pose& tripod_from_camera, const LedPoints& leds);

// Rotation tripod_from_camera that best aligns the camera rays with the directions from the known
// camera position to the LEDs (Kabsch/SVD, determinant +1).
Eigen::Quaterniond orientationFromBearings(const Eigen::Vector3d& position_m, const Bearings& abc,
                                           const LedPoints& leds);

// Position covariance (tripod frame, m^2) from the covariance of the three undistorted normalised
// image points (x_A, y_A, x_B, y_B, x_C, y_C; 6x6, unitless) by first-order propagation:
// cov_n = J^-1 G cov_xy G^T J^-T, J = d phi / d n, G = d phi / d(xy). nullopt if J is singular.
std::optional<Eigen::Matrix3d> positionCovariance(const std::array<Eigen::Vector2d, 3>& normalized,
                                                  const Eigen::Matrix<double, 6, 6>& cov_xy,
                                                  const Eigen::Vector3d& position_m,
                                                  const LedPoints& leds);

// Unit ray in the camera frame through an undistorted normalised image point (x, y, 1).
inline Eigen::Vector3d bearingFromNormalized(const Eigen::Vector2d& xy) {
  return Eigen::Vector3d(xy.x(), xy.y(), 1.0).normalized();
}

}  // namespace irpos::vision
