// Issue #14: the vehicle body, not the camera. With a non-trivial mounting the body pose from the
// pipeline's fixes meets the simulator's true body pose within the camera's own accuracy, and
// the body velocity follows the true one. The true body pose is built here from the mounting's
// definition (explicit axes), not with irpos_body's functions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "irpos/body/estimator.hpp"
#include "irpos/sim/scenario.hpp"
#include "irpos/vision/pipeline.hpp"

namespace irpos::integration {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The camera pitched 25 deg down, yawed 15 deg right and rolled 3 deg, 15 cm ahead of the body
// origin, 3 cm right and 6 cm below: body_from_camera written out from its definition (README
// "Vehicle body"): columns of the level forward camera (optical x = -y, y = -z, z = +x in FLU),
// then turned by Rz(yaw) Ry(pitch) Rx(roll) about the body axes.
constexpr double kRollDeg = 3, kPitchDeg = 25, kYawDeg = -15;
const Eigen::Vector3d kOffsetM(0.15, -0.03, -0.06);

Eigen::Matrix3d bodyFromCameraByHand() {
  Eigen::Matrix3d forward;
  forward.col(0) = Eigen::Vector3d(0, -1, 0);
  forward.col(1) = Eigen::Vector3d(0, 0, -1);
  forward.col(2) = Eigen::Vector3d(1, 0, 0);
  const double r = kRollDeg * kDeg, p = kPitchDeg * kDeg, y = kYawDeg * kDeg;
  Eigen::Matrix3d rx, ry, rz;
  rx << 1, 0, 0, 0, std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r);
  ry << std::cos(p), 0, std::sin(p), 0, 1, 0, -std::sin(p), 0, std::cos(p);
  rz << std::cos(y), -std::sin(y), 0, std::sin(y), std::cos(y), 0, 0, 0, 1;
  return rz * ry * rx * forward;
}

TEST(Body, FigureEightBodyPoseIsAsAccurateAsTheCameras) {
  vision::VisionConfig config;
  vision::Pipeline pipeline(config);
  sim::SimConfig sc;
  sc.camera = config.camera;
  const auto scenario = sim::makeScenario("figure_eight", sc);

  body::EstimatorParams params;
  params.mounting.body_from_camera = {body::bodyFromCameraRpy({kRollDeg, kPitchDeg, kYawDeg}),
                                      kOffsetM};
  body::BodyEstimator estimator(params);
  const Eigen::Matrix3d r_bc = bodyFromCameraByHand();

  constexpr std::size_t kFrames = 900;  // 15 s: well over one lap's worth of turns
  double sq_cam = 0, sq_body = 0, sq_vel = 0, worst_angle_diff = 0;
  std::size_t n = 0, n_vel = 0, restarts = 0;
  bool have_prev_velocity = false;  // the previous frame had a valid velocity
  Eigen::Vector3d prev_velocity = Eigen::Vector3d::Zero();  // its estimate
  for (std::size_t i = 0; i < kFrames; ++i) {
    const sim::SimFrame f = scenario->frame(i);
    const vision::Fix fix = pipeline.process(f.image, {f.sequence, f.stamp_ns});
    const body::BodyEstimate b = estimator.update(fix);
    // The truth: world_from_body = world_from_camera * (body_from_camera)^-1.
    const Eigen::Matrix3d r_wc = f.truth.world_from_camera.rotation.toRotationMatrix();
    const Eigen::Matrix3d r_wb = r_wc * r_bc.transpose();
    const Eigen::Vector3d truth_body = f.truth.world_from_camera.translation - r_wb * kOffsetM;
    // Velocity at the previous frame: central difference of the truth around it.
    if (have_prev_velocity && i >= 2) {
      const sim::GroundTruth before = scenario->truth(i - 2);
      const Eigen::Matrix3d r_wb0 =
          before.world_from_camera.rotation.toRotationMatrix() * r_bc.transpose();
      const Eigen::Vector3d p0 = before.world_from_camera.translation - r_wb0 * kOffsetM;
      const Eigen::Vector3d v_true = (truth_body - p0) * (sc.fps / 2.0);
      sq_vel += (prev_velocity - v_true).squaredNorm();
      ++n_vel;
    }
    have_prev_velocity = false;
    if (b.restart != body::Restart::None && b.restart != body::Restart::First) ++restarts;
    if (!fix.valid()) continue;
    ASSERT_TRUE(b.valid());
    sq_cam += (fix.position_m - f.truth.world_from_camera.translation).squaredNorm();
    sq_body += (b.pose.position_m - truth_body).squaredNorm();
    ++n;
    // The body's orientation error is the camera's (a rigid mount turns both alike).
    const double cam_err = fix.orientation.angularDistance(f.truth.world_from_camera.rotation);
    const double body_err = b.pose.orientation.angularDistance(Eigen::Quaterniond(r_wb));
    worst_angle_diff = std::max(worst_angle_diff, std::abs(cam_err - body_err));
    if (b.velocity_valid && i >= 60) {  // after the first second
      prev_velocity = b.velocity_mps;
      have_prev_velocity = true;
    }
  }
  ASSERT_GT(n, kFrames * 95 / 100);
  const double cam_rms = std::sqrt(sq_cam / static_cast<double>(n));
  const double body_rms = std::sqrt(sq_body / static_cast<double>(n));
  // The lever arm (0.16 m) adds the orientation error times 0.16 m: ~1 mm at 0.4 deg.
  EXPECT_LT(body_rms, cam_rms + 0.002) << "camera " << cam_rms << " m, body " << body_rms << " m";
  EXPECT_LT(worst_angle_diff, 1e-6);
  ASSERT_GT(n_vel, kFrames * 9 / 10);
  const double vel_rms = std::sqrt(sq_vel / static_cast<double>(n_vel));
  EXPECT_LT(vel_rms, 0.08) << "body velocity RMS " << vel_rms << " m/s";  // docs/accuracy.md
  EXPECT_EQ(restarts, 0u) << "no scene jump on a smooth flight";
  std::printf("body: camera rms %.4f m, body rms %.4f m, velocity rms %.4f m/s over %zu\n", cam_rms,
              body_rms, vel_rms, n_vel);
}

}  // namespace
}  // namespace irpos::integration
