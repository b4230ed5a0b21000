// vehicle.*, odometry.* and px4.*: the body outputs' keys (issue #14).
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "irpos/app/config.hpp"

namespace irpos::app {
namespace {

bool mentions(const std::vector<std::string>& errors, const std::string& text) {
  return std::any_of(errors.begin(), errors.end(),
                     [&](const std::string& e) { return e.find(text) != std::string::npos; });
}

std::string join(const std::vector<std::string>& errors) {
  std::string s;
  for (const auto& e : errors) s += e + "\n";
  return s;
}

std::string loadError(const std::string& yaml) {
  try {
    parseConfig(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigBody, DefaultsAndTheExampleFileAgree) {
  const ServiceConfig d;
  const ServiceConfig c = loadConfig(IRPOS_APP_EXAMPLE_YAML);
  EXPECT_EQ(d.vehicle.body_frame_id, "base_link");
  EXPECT_EQ(c.vehicle.body_frame_id, d.vehicle.body_frame_id);
  EXPECT_FALSE(c.vehicle.rpy_deg);
  EXPECT_FALSE(c.vehicle.quaternion_xyzw);
  EXPECT_EQ(c.vehicle.offset_m, d.vehicle.offset_m);
  EXPECT_EQ(c.odometry.enable, d.odometry.enable);
  EXPECT_EQ(c.odometry.tf, d.odometry.tf);
  EXPECT_EQ(c.odometry.jerk_psd_m2ps5, d.odometry.jerk_psd_m2ps5);
  EXPECT_EQ(c.odometry.velocity_valid_sigma_mps, d.odometry.velocity_valid_sigma_mps);
  EXPECT_EQ(c.px4.enable, d.px4.enable);
  EXPECT_EQ(c.px4.ns, d.px4.ns);
  EXPECT_EQ(c.px4.pose_frame, d.px4.pose_frame);
  EXPECT_FALSE(d.px4.enable) << "PX4's topic only when asked for";
  EXPECT_FALSE(d.odometry.tf) << "/tf only when asked for: another node may own world -> body";
}

TEST(ConfigBody, KeysAreRead) {
  const ServiceConfig c = parseConfig(R"(
vehicle:
  body_frame_id: uav1/base_link
  body_from_camera: {rpy_deg: [0, 30, -90], offset_m: [0.1, 0, -0.05]}
odometry: {enable: false, tf: true, jerk_psd_m2ps5: 3, velocity_valid_sigma_mps: 0.25}
px4: {enable: true, namespace: px4_1, pose_frame: ned}
vision: {loss_timeout_s: 0.2}
)");
  EXPECT_TRUE(validate(c).empty()) << join(validate(c));
  EXPECT_EQ(c.vehicle.body_frame_id, "uav1/base_link");
  EXPECT_EQ(*c.vehicle.rpy_deg, Eigen::Vector3d(0, 30, -90));
  EXPECT_EQ(c.vehicle.offset_m, Eigen::Vector3d(0.1, 0, -0.05));
  EXPECT_FALSE(c.odometry.enable);
  EXPECT_TRUE(c.odometry.tf);
  EXPECT_TRUE(c.px4.enable);
  EXPECT_EQ(c.px4.ns, "px4_1");
  EXPECT_EQ(c.px4.pose_frame, "ned");
  const body::EstimatorParams p = bodyEstimatorParams(c);
  EXPECT_LT(
      p.mounting.body_from_camera.rotation.angularDistance(body::bodyFromCameraRpy({0, 30, -90})),
      1e-12);
  EXPECT_EQ(p.mounting.body_from_camera.translation, Eigen::Vector3d(0.1, 0, -0.05));
  EXPECT_EQ(p.filter.jerk_psd_m2ps5, 3.0);
  EXPECT_EQ(p.filter.valid_sigma_mps, 0.25);
  EXPECT_EQ(p.filter.stale_timeout_s, 0.2) << "the vision core's loss timeout";
}

TEST(ConfigBody, AQuaternionIsBodyFromCameraInRosOrder) {
  const ServiceConfig c =
      parseConfig("vehicle: {body_from_camera: {quaternion: [-0.5, 0.5, -0.5, 0.5]}}\n");
  EXPECT_TRUE(validate(c).empty()) << join(validate(c));
  const body::EstimatorParams p = bodyEstimatorParams(c);
  EXPECT_LT(p.mounting.body_from_camera.rotation.angularDistance(body::forwardLookingCamera()),
            1e-12);
  EXPECT_LT(bodyEstimatorParams(ServiceConfig{})
                .mounting.body_from_camera.rotation.angularDistance(body::forwardLookingCamera()),
            1e-12);
}

TEST(ConfigBody, WrongTypesAndUnknownKeysAreNamed) {
  EXPECT_NE(loadError("vehicle: {body_from_camera: {rpy_deg: [0, 30]}}\n")
                .find("vehicle.body_from_camera.rpy_deg: expected [roll, pitch, yaw] in degrees"),
            std::string::npos);
  EXPECT_NE(loadError("vehicle: {body_from_camera: {quaternion: [0, 0, 1]}}\n")
                .find("vehicle.body_from_camera.quaternion: expected a quaternion [x, y, z, w]"),
            std::string::npos);
  EXPECT_NE(loadError("vehicle: {body_from_camera: {offset: [0, 0, 0]}}\n")
                .find("vehicle.body_from_camera.offset: unknown key"),
            std::string::npos);
  EXPECT_NE(loadError("odometry: {tf: maybe}\n").find("odometry.tf: expected"), std::string::npos);
  EXPECT_NE(loadError("px4: {enabled: true}\n").find("px4.enabled: unknown key"),
            std::string::npos);
}

TEST(ConfigBody, EachBadValueIsNamed) {
  ServiceConfig c;
  c.vehicle.body_frame_id = "base link";
  c.vehicle.rpy_deg = Eigen::Vector3d(0, 200, 0);
  c.vehicle.quaternion_xyzw = Eigen::Vector4d(0, 0, 0, 2);
  c.vehicle.offset_m = {0, std::numeric_limits<double>::quiet_NaN(), 0};
  c.odometry.jerk_psd_m2ps5 = 0;
  c.odometry.velocity_valid_sigma_mps = -1;
  c.px4.ns = "/px4_1";
  c.px4.pose_frame = "enu";
  const auto e = validate(c);
  EXPECT_TRUE(mentions(e, "vehicle.body_frame_id: 'base link' is not a ROS name")) << join(e);
  EXPECT_TRUE(mentions(e, "vehicle.body_from_camera: both rpy_deg and quaternion are set"))
      << join(e);
  EXPECT_TRUE(mentions(e, "vehicle.body_from_camera.rpy_deg: [0, 200, 0] must be")) << join(e);
  EXPECT_TRUE(mentions(e, "vehicle.body_from_camera.quaternion: [0, 0, 0, 2] must be a unit"))
      << join(e);
  EXPECT_TRUE(mentions(e, "vehicle.body_from_camera.offset_m: [0, nan, 0] must be")) << join(e);
  EXPECT_TRUE(mentions(e, "odometry.jerk_psd_m2ps5: 0 must be in (0, 10000]")) << join(e);
  EXPECT_TRUE(mentions(e, "odometry.velocity_valid_sigma_mps: -1 must be in (0, 100]")) << join(e);
  EXPECT_TRUE(mentions(e, "px4.namespace: '/px4_1' is not a ROS name")) << join(e);
  EXPECT_TRUE(mentions(e, "px4.pose_frame: 'enu' must be frd or ned")) << join(e);
  EXPECT_EQ(e.size(), 9u) << join(e);
}

TEST(ConfigBody, TheBodyFrameMustNotBeTheWorldFrame) {
  ServiceConfig c;
  c.vehicle.body_frame_id = c.dds.frame_id;
  EXPECT_TRUE(mentions(validate(c), "vehicle.body_frame_id: 'irpos_tripod' is the world frame"))
      << join(validate(c));
}

// attitude.camera_from_body_rpy_deg and vehicle.body_from_camera name the same mounting: the
// same rotation twice is fine, two different ones are refused, and either alone is used by both
// the attitude prior and the body outputs.
TEST(ConfigBody, TheAttitudeAndTheBodyShareOneMounting) {
  EXPECT_TRUE(validate(parseConfig(R"(
vehicle: {body_from_camera: {rpy_deg: [0, 30, 0]}}
attitude: {camera_from_body_rpy_deg: [0, 30, 0]}
)"))
                  .empty());
  const auto errors = validate(parseConfig(R"(
vehicle: {body_from_camera: {rpy_deg: [0, 30, 0]}}
attitude: {camera_from_body_rpy_deg: [0, 20, 0]}
)"));
  EXPECT_TRUE(mentions(errors,
                       "attitude.camera_from_body_rpy_deg [0, 20, 0] and "
                       "vehicle.body_from_camera are the same camera's mounting but differ"))
      << join(errors);
}

}  // namespace
}  // namespace irpos::app
