#include "camera_pose.hpp"

#include <algorithm>

namespace irpos::sim {

vision::Pose lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                    const Attitude& attitude) {
  const Eigen::Vector3d forward = (target - eye).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d r;
  r.col(0) = right;
  r.col(1) = down;
  r.col(2) = forward;
  // Perturbation in the camera frame: yaw about y (down), then pitch about x, then roll about z.
  const Eigen::Quaterniond perturb =
      Eigen::AngleAxisd(attitude.yaw_rad, Eigen::Vector3d::UnitY()) *
      Eigen::AngleAxisd(-attitude.pitch_rad, Eigen::Vector3d::UnitX()) *
      Eigen::AngleAxisd(attitude.roll_rad, Eigen::Vector3d::UnitZ());
  vision::Pose pose;
  pose.rotation = (Eigen::Quaterniond(r) * perturb).normalized();
  pose.translation = eye;
  return pose;
}

Eigen::Vector3d ledCentroidWorld(const SimConfig& config) {
  const auto leds = config.leds.imageOrder();
  return config.world_from_tripod * ((leds[0] + leds[1] + leds[2]) / 3.0);
}

double ledGapPx(const std::array<cv::Point2d, 3>& px) {
  const cv::Point2d ac = px[2] - px[0];
  const double len = cv::norm(ac);
  if (!(len > 0)) return -1.0;
  const double along = (px[1] - px[0]).dot(ac) / len;  // B's position along A -> C, pixels
  return std::min(along, len - along);
}

bool ledsInside(const Renderer& renderer, const vision::Pose& world_from_camera, double margin_px) {
  const auto& cam = renderer.config().camera;
  const vision::Pose camera_from_world = world_from_camera.inverse();
  const auto& cfg = renderer.config();
  for (const auto& led : cfg.leds.imageOrder()) {
    const auto p = renderer.projectWorld(camera_from_world, cfg.world_from_tripod * led);
    if (!p || p->x < margin_px || p->y < margin_px || p->x > cam.width_px - 1 - margin_px ||
        p->y > cam.height_px - 1 - margin_px) {
      return false;
    }
  }
  return true;
}

vision::Pose aimAtLeds(const Renderer& renderer, const Eigen::Vector3d& eye_tripod,
                       const Attitude& attitude, double margin_px) {
  const SimConfig& cfg = renderer.config();
  const Eigen::Vector3d eye = cfg.world_from_tripod * eye_tripod;
  const Eigen::Vector3d target = ledCentroidWorld(cfg);
  vision::Pose pose;
  for (const double s : {1.0, 0.75, 0.5, 0.25, 0.0}) {
    pose = lookAt(eye, target, {attitude.roll_rad, s * attitude.pitch_rad, s * attitude.yaw_rad});
    if (ledsInside(renderer, pose, margin_px)) break;
  }
  return pose;
}

}  // namespace irpos::sim
