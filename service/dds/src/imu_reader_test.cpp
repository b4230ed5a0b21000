// toImuSample(): the fields of a sensor_msgs/Imu the attitude feed uses, unchanged.
#include "irpos/dds/imu_reader.hpp"

#include <gtest/gtest.h>

#include "sensor_msgs/msg/Imu.h"

namespace irpos::dds {
namespace {

TEST(ImuSample, TakesOrientationCovarianceAndStamp) {
  sensor_msgs::msg::Imu m;
  m.header().stamp().sec(1'700'000'000);
  m.header().stamp().nanosec(250'000'000);
  m.orientation().w(0.9);
  m.orientation().x(0.1);
  m.orientation().y(-0.2);
  m.orientation().z(0.3);
  m.orientation_covariance()[0] = 1e-4;
  m.orientation_covariance()[4] = 2e-4;
  m.orientation_covariance()[8] = 3e-4;
  const ImuSample s = toImuSample(m);
  EXPECT_EQ(s.stamp_ns, 1'700'000'000'250'000'000);
  EXPECT_EQ(s.world_from_body.w(), 0.9);  // as received: not normalised here
  EXPECT_EQ(s.world_from_body.x(), 0.1);
  EXPECT_EQ(s.world_from_body.y(), -0.2);
  EXPECT_EQ(s.world_from_body.z(), 0.3);
  EXPECT_EQ(s.orientation_covariance[0], 1e-4);
  EXPECT_EQ(s.orientation_covariance[4], 2e-4);
  EXPECT_EQ(s.orientation_covariance[8], 3e-4);
  EXPECT_EQ(s.orientation_covariance[1], 0.0);
}

}  // namespace
}  // namespace irpos::dds
