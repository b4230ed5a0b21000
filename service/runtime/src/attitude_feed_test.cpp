// The IMU attitude into the pipeline's terms: gravity in the camera optical frame for known
// vehicle attitudes and mountings (cross-checked with the vision core's own convention), the
// stamp moved onto the frames' clock, the sigma, and every kind of bad message dropped.
#include "irpos/runtime/attitude_feed.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "irpos/common/clock.hpp"
#include "irpos/testing/sanitizers.hpp"

namespace irpos::runtime {
namespace {

constexpr double kRad = 3.14159265358979323846 / 180.0;
constexpr std::int64_t kStamp = 1'700'000'000'000'000'000;  // a ROS time, ns

Eigen::Quaterniond about(const Eigen::Vector3d& axis, double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kRad, axis));
}

dds::ImuSample sample(const Eigen::Quaterniond& world_from_body) {
  dds::ImuSample s;
  s.world_from_body = world_from_body;
  s.stamp_ns = kStamp;
  return s;
}

Eigen::Vector3d gravity(const Eigen::Quaterniond& world_from_body,
                        const Eigen::Vector3d& rpy_deg = Eigen::Vector3d::Zero()) {
  ImuMounting m;
  m.body_from_camera = body::bodyFromCameraRpy(rpy_deg);
  EXPECT_TRUE(rpy_deg != Eigen::Vector3d::Zero() ||
              m.body_from_camera.isApprox(ImuMounting{}.body_from_camera))
      << "the default mounting is [0, 0, 0]";
  const AttitudeConversion c = toAttitude(sample(world_from_body), m, 0);
  EXPECT_TRUE(c.attitude.has_value()) << c.problem;
  return c.attitude ? c.attitude->gravity_camera : Eigen::Vector3d::Zero();
}

void expectNear(const Eigen::Vector3d& got, const Eigen::Vector3d& want) {
  EXPECT_LT((got - want).norm(), 1e-12)
      << "got " << got.transpose() << ", want " << want.transpose();
}

TEST(AttitudeFeed, LevelForwardCameraSeesGravityAlongImageY) {
  expectNear(gravity(Eigen::Quaterniond::Identity()), {0, 1, 0});
}

TEST(AttitudeFeed, RollTiltsGravityTowardsImageX) {
  // REP 103: +10 deg roll about body x lowers the right side; gravity leans to the image's right.
  const double s = std::sin(10 * kRad), c = std::cos(10 * kRad);
  expectNear(gravity(about(Eigen::Vector3d::UnitX(), 10)), {s, c, 0});
  expectNear(gravity(about(Eigen::Vector3d::UnitX(), -10)), {-s, c, 0});
}

TEST(AttitudeFeed, PitchNoseDownTiltsGravityForward) {
  const double s = std::sin(10 * kRad), c = std::cos(10 * kRad);
  expectNear(gravity(about(Eigen::Vector3d::UnitY(), 10)), {0, c, s});
}

TEST(AttitudeFeed, YawDoesNotChangeGravity) {
  const Eigen::Quaterniond roll = about(Eigen::Vector3d::UnitX(), 10);
  expectNear(gravity(about(Eigen::Vector3d::UnitZ(), 70) * roll), gravity(roll));
}

TEST(AttitudeFeed, MountingRotatesTheCamera) {
  const double s30 = std::sin(30 * kRad), c30 = std::cos(30 * kRad);
  // Camera pitched 30 deg down on a level vehicle: gravity leans towards the optical axis.
  expectNear(gravity(Eigen::Quaterniond::Identity(), {0, 30, 0}), {0, c30, s30});
  // Camera looking left (yaw 90): the vehicle's roll is the camera's pitch; rolling right
  // raises the left side, the camera looks up, gravity leans backwards.
  const double s = std::sin(10 * kRad), c = std::cos(10 * kRad);
  expectNear(gravity(about(Eigen::Vector3d::UnitX(), 10), {0, 0, 90}), {0, c, -s});
  // Camera rolled +90 deg about body x (right side down): image x points down.
  expectNear(gravity(Eigen::Quaterniond::Identity(), {90, 0, 0}), {1, 0, 0});
}

TEST(AttitudeFeed, AgreesWithTheVisionCoresGravity) {
  // The pose world_from_camera = world_from_body * body_from_camera must imply the very gravity
  // the feed hands over (vision::attitudeErrorDeg ~ 0) for any attitude and mounting.
  for (const Eigen::Vector3d& rpy :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(5, 25, -40), Eigen::Vector3d(-90, 10, 180)}) {
    const Eigen::Quaterniond world_from_body = about(Eigen::Vector3d::UnitZ(), 33) *
                                               about(Eigen::Vector3d::UnitY(), -12) *
                                               about(Eigen::Vector3d::UnitX(), 7);
    ImuMounting m;
    m.body_from_camera = body::bodyFromCameraRpy(rpy);
    const auto c = toAttitude(sample(world_from_body), m, 0);
    ASSERT_TRUE(c.attitude) << c.problem;
    EXPECT_LT(vision::attitudeErrorDeg(world_from_body * m.body_from_camera, *c.attitude), 1e-5)
        << rpy.transpose();
  }
}

TEST(AttitudeFeed, StampMovesOntoTheFramesClock) {
  const auto c = toAttitude(sample(Eigen::Quaterniond::Identity()), {}, -1'600'000'000'000'000'000);
  ASSERT_TRUE(c.attitude);
  EXPECT_EQ(c.attitude->stamp_ns, 100'000'000'000'000'000);

  // Through offer(): a sample stamped "now" on the system clock is "now" on the steady clock.
  AttitudeFeed feed({}, "rt/test/imu");
  dds::ImuSample s = sample(Eigen::Quaterniond::Identity());
  s.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                   std::chrono::system_clock::now().time_since_epoch())
                   .count();
  feed.offer(s);
  const auto latest = feed.latest();
  ASSERT_TRUE(latest);
  // 20 ms between the two clock reads, offer() in between; more under a sanitizer (TSan gave
  // 29 ms at load average 16).
  EXPECT_LT(static_cast<double>(std::abs(latest->stamp_ns - common::steadyNowNs())),
            20e6 * irpos::testing::kSlowdown);
}

TEST(AttitudeFeed, SigmaFromTheCovarianceOrTheDefault) {
  ImuMounting m;
  m.default_sigma_rad = 0.05;
  dds::ImuSample s = sample(Eigen::Quaterniond::Identity());
  EXPECT_EQ(toAttitude(s, m, 0).attitude->sigma_rad, 0.05) << "all zero: unknown";
  s.orientation_covariance = {1e-4, 0, 0, 0, 4e-4, 0, 0, 0, 9.0};  // yaw's variance is ignored
  EXPECT_DOUBLE_EQ(toAttitude(s, m, 0).attitude->sigma_rad, 0.02);
}

TEST(AttitudeFeed, SlightlyNonUnitQuaternionIsNormalised) {
  Eigen::Quaterniond q = about(Eigen::Vector3d::UnitX(), 10);
  q.coeffs() *= 1.005;
  expectNear(gravity(q), gravity(about(Eigen::Vector3d::UnitX(), 10)));
}

TEST(AttitudeFeed, BadMessagesAreDroppedWithTheReason) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto problem = [](const dds::ImuSample& s) {
    const auto c = toAttitude(s, {}, 0);
    EXPECT_FALSE(c.attitude);
    return std::string(c.problem);
  };
  dds::ImuSample s = sample(Eigen::Quaterniond(nan, 0, 0, 0));
  EXPECT_EQ(problem(s), "the orientation quaternion is not finite");
  s.world_from_body = Eigen::Quaterniond(0, 0, 0, 0);
  EXPECT_EQ(problem(s), "the orientation quaternion is zero");
  s.world_from_body = Eigen::Quaterniond(0.5, 0, 0, 0);
  EXPECT_EQ(problem(s), "the orientation quaternion is far from unit norm");
  s = sample(Eigen::Quaterniond::Identity());
  s.orientation_covariance[8] = nan;
  EXPECT_EQ(problem(s), "orientation_covariance is not finite");
  s.orientation_covariance = {-1, 0, 0, 0, 0, 0, 0, 0, 0};  // e.g. MAVROS imu/data_raw
  EXPECT_EQ(problem(s), "orientation_covariance[0] = -1: the IMU has no orientation estimate");
  s.orientation_covariance = {1e-4, 0, 0, 0, -1e-4, 0, 0, 0, 0};
  EXPECT_EQ(problem(s), "orientation_covariance has a negative roll or pitch variance");
  s = sample(Eigen::Quaterniond::Identity());
  s.stamp_ns = 0;
  EXPECT_EQ(problem(s), "header.stamp is not set");
}

TEST(AttitudeFeed, CountsAndKeepsTheLatestGoodSample) {
  AttitudeFeed feed({}, "rt/test/imu");
  EXPECT_FALSE(feed.latest());
  feed.offer(sample(about(Eigen::Vector3d::UnitX(), 10)));
  feed.offer(sample(Eigen::Quaterniond::Identity()));  // latest wins
  feed.offer(sample(Eigen::Quaterniond(0, 0, 0, 0)));  // dropped: the good one stays
  dds::ImuSample nan_cov = sample(about(Eigen::Vector3d::UnitX(), 40));
  nan_cov.orientation_covariance[0] = std::numeric_limits<double>::quiet_NaN();
  feed.offer(nan_cov);
  const AttitudeCounters c = feed.counters();
  EXPECT_EQ(c.samples, 2u);
  EXPECT_EQ(c.rejected, 2u);
  ASSERT_TRUE(feed.latest());
  expectNear(feed.latest()->gravity_camera, {0, 1, 0});
}

TEST(AttitudeFeed, TopicFromTheConfig) {
  app::ServiceConfig c;
  EXPECT_EQ(attitudeDdsTopic(c), "rt/irpos/imu");
  c.dds.vehicle = "v1";
  EXPECT_EQ(attitudeDdsTopic(c), "rt/v1/irpos/imu");
  c.attitude.topic = "/mavros/imu/data";
  EXPECT_EQ(attitudeDdsTopic(c), "rt/mavros/imu/data");
}

}  // namespace
}  // namespace irpos::runtime

namespace irpos::runtime {
namespace {

// One mounting for the attitude prior and the body outputs: vehicle.body_from_camera alone sets
// both; attitude.camera_from_body_rpy_deg, when given, is the attitude's.
TEST(AttitudeFeed, TheVehicleMountingIsTheAttitudesWhenItHasNoneOfItsOwn) {
  app::ServiceConfig c;
  EXPECT_TRUE(imuMounting(c).body_from_camera.isApprox(body::forwardLookingCamera()));
  c.vehicle.rpy_deg = Eigen::Vector3d(0, 30, 0);
  EXPECT_TRUE(
      imuMounting(c).body_from_camera.isApprox(body::bodyFromCameraRpy(Eigen::Vector3d(0, 30, 0))));
  c.attitude.camera_from_body_rpy_deg = Eigen::Vector3d(5, 0, 0);
  EXPECT_TRUE(
      imuMounting(c).body_from_camera.isApprox(body::bodyFromCameraRpy(Eigen::Vector3d(5, 0, 0))));
}

}  // namespace
}  // namespace irpos::runtime
