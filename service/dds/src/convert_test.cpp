#include "irpos/dds/convert.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace irpos::dds {
namespace {

using vision::Fix;
using vision::FixStatus;

Fix sampleFix() {
  Fix f;
  f.status = FixStatus::Ok;
  f.sequence = 4242;
  f.stamp_ns = 1'234'567'890'123;
  f.position_m = {1.5, -2.25, 0.75};
  f.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) f.position_cov_m2(r, c) = 10.0 * r + c + 1;  // 1 2 3 / 11 12 ..
  }
  f.residual_px = 0.125;
  f.range_m = 2.875;
  f.image_points_px = {cv::Point2d(100.5, 200.25), cv::Point2d(300, 201), cv::Point2d(500.75, 199)};
  f.blob_count = 7;
  f.tracking = true;
  f.led_set = 3;
  f.joint_led_set = 4;
  f.leds_in_pose = 6;
  f.timings = {1, 2, 3, 4, 5, 6, 7, 28.5};
  return f;
}

// A reader normalising (1e300, 1e300, 0, 0) itself overflows to inf and gets 0/0/0/0: the
// wire carries the unit quaternion.
TEST(Convert, HugeQuaternionGoesOutNormalised) {
  vision::Fix f;
  f.orientation = Eigen::Quaterniond(1e300, 1e300, 0, 0);
  const auto m = toFixMsg(f, "w", toTime(0));
  EXPECT_NEAR(m.orientation().w(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(m.orientation().x(), std::sqrt(0.5), 1e-15);
  EXPECT_EQ(m.orientation().y(), 0.0);
  const auto p = toPoseStamped(f, "w", toTime(0));
  EXPECT_NEAR(p.pose().orientation().w(), std::sqrt(0.5), 1e-15);
}

TEST(Convert, TimeFromNanoseconds) {
  builtin_interfaces::msg::Time t = toTime(1'700'000'000'123'456'789);
  EXPECT_EQ(t.sec(), 1'700'000'000);
  EXPECT_EQ(t.nanosec(), 123'456'789u);
  t = toTime(0);
  EXPECT_EQ(t.sec(), 0);
  EXPECT_EQ(t.nanosec(), 0u);
  // Negative: nanosec stays in [0, 1e9), as ROS requires.
  t = toTime(-1);
  EXPECT_EQ(t.sec(), -1);
  EXPECT_EQ(t.nanosec(), 999'999'999u);
  EXPECT_EQ(toNanoseconds(t), -1);
  EXPECT_EQ(toNanoseconds(toTime(1'700'000'000'123'456'789)), 1'700'000'000'123'456'789);
  // Beyond 2038: saturates instead of wrapping.
  t = toTime(std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(t.sec(), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(t.nanosec(), 999'999'999u);
  t = toTime(std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(t.sec(), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(t.nanosec(), 0u);
}

TEST(Convert, StatusCodesAreTheWireCodes) {
  namespace fc = irpos_msgs::msg::Fix_Constants;
  EXPECT_EQ(toStatusCode(FixStatus::Ok), fc::STATUS_OK);
  EXPECT_EQ(toStatusCode(FixStatus::NoLeds), 1);
  EXPECT_EQ(toStatusCode(FixStatus::Saturated), 2);
  EXPECT_EQ(toStatusCode(FixStatus::NoTriplet), 3);
  EXPECT_EQ(toStatusCode(FixStatus::Ambiguous), 4);
  EXPECT_EQ(toStatusCode(FixStatus::NoSolution), 5);
  EXPECT_EQ(toStatusCode(FixStatus::Implausible), 6);
  EXPECT_EQ(toStatusCode(FixStatus::BadInput), 7);
  EXPECT_EQ(toStatusCode(FixStatus::TooManyBlobs), fc::STATUS_TOO_MANY_BLOBS);
  EXPECT_EQ(fc::STATUS_TOO_MANY_BLOBS, 8);
}

TEST(Convert, FixMessageFieldByField) {
  const Fix f = sampleFix();
  const irpos_msgs::msg::Fix m = toFixMsg(f, "world", toTime(5'000'000'001));
  EXPECT_EQ(m.header().stamp().sec(), 5);
  EXPECT_EQ(m.header().stamp().nanosec(), 1u);
  EXPECT_EQ(m.header().frame_id(), "world");
  EXPECT_EQ(m.frame_sequence(), 4242u);
  EXPECT_EQ(m.status(), irpos_msgs::msg::Fix_Constants::STATUS_OK);
  EXPECT_EQ(m.detail(), "");
  EXPECT_EQ(m.position().x(), 1.5);
  EXPECT_EQ(m.position().y(), -2.25);
  EXPECT_EQ(m.position().z(), 0.75);
  EXPECT_EQ(m.orientation().x(), f.orientation.x());
  EXPECT_EQ(m.orientation().y(), f.orientation.y());
  EXPECT_EQ(m.orientation().z(), f.orientation.z());
  EXPECT_EQ(m.orientation().w(), f.orientation.w());
  EXPECT_NE(m.orientation().w(), m.orientation().x());  // catches an x/w swap
  // Row-major: element (r, c) at 3r + c.
  EXPECT_EQ(m.position_covariance()[0], 1);
  EXPECT_EQ(m.position_covariance()[1], 2);
  EXPECT_EQ(m.position_covariance()[3], 11);
  EXPECT_EQ(m.position_covariance()[5], 13);
  EXPECT_EQ(m.position_covariance()[7], 22);
  EXPECT_EQ(m.position_covariance()[8], 23);
  EXPECT_EQ(m.residual_px(), 0.125);
  EXPECT_EQ(m.range_m(), 2.875);
  EXPECT_EQ(m.led_set(), 3);
  EXPECT_EQ(m.joint_led_set(), 4);
  EXPECT_EQ(m.leds_in_pose(), 6);
  const std::array<double, 6> pts{100.5, 200.25, 300, 201, 500.75, 199};
  EXPECT_EQ(m.image_points_px(), pts);
  EXPECT_EQ(m.blob_count(), 7u);
  EXPECT_TRUE(m.tracking());
  EXPECT_EQ(m.threshold_us(), 1.0f);
  EXPECT_EQ(m.blobs_us(), 2.0f);
  EXPECT_EQ(m.triplet_us(), 3.0f);
  EXPECT_EQ(m.undistort_us(), 4.0f);
  EXPECT_EQ(m.resection_us(), 5.0f);
  EXPECT_EQ(m.pose_us(), 6.0f);
  EXPECT_EQ(m.plausibility_us(), 7.0f);
  EXPECT_EQ(m.total_us(), 28.5f);
  EXPECT_EQ(m.source_stamp_ns(), 1'234'567'890'123);
}

TEST(Convert, FixMessageCarriesFailureStatusAndDetail) {
  Fix f;
  f.status = FixStatus::Ambiguous;
  f.detail = "two triples fit";
  f.blob_count = -1;  // never negative in practice; must not wrap to 4e9
  const irpos_msgs::msg::Fix m = toFixMsg(f, "map", toTime(0));
  EXPECT_EQ(m.status(), irpos_msgs::msg::Fix_Constants::STATUS_AMBIGUOUS);
  EXPECT_EQ(m.detail(), "two triples fit");
  EXPECT_EQ(m.header().frame_id(), "map");
  EXPECT_EQ(m.blob_count(), 0u);
  EXPECT_EQ(m.orientation().w(), 1.0);  // identity by default
}

// What the CAN bridge reads back is what the service wrote.
TEST(Convert, FixMessageRoundTrip) {
  const Fix f = sampleFix();
  const Fix back = fromFixMsg(toFixMsg(f, "w", toTime(0)));
  EXPECT_EQ(back.status, f.status);
  EXPECT_EQ(back.sequence, f.sequence);
  EXPECT_EQ(back.stamp_ns, f.stamp_ns);
  EXPECT_EQ(back.position_m, f.position_m);
  EXPECT_EQ(back.orientation.coeffs(), f.orientation.coeffs());
  EXPECT_EQ(back.position_cov_m2, f.position_cov_m2);
  EXPECT_EQ(back.residual_px, f.residual_px);
  EXPECT_EQ(back.range_m, f.range_m);
  EXPECT_EQ(back.led_set, f.led_set);
  EXPECT_EQ(back.joint_led_set, f.joint_led_set);
  EXPECT_EQ(back.leds_in_pose, f.leds_in_pose);
  EXPECT_EQ(back.image_points_px, f.image_points_px);
  EXPECT_EQ(back.blob_count, f.blob_count);
  EXPECT_EQ(back.tracking, f.tracking);
  irpos_msgs::msg::Fix unknown = toFixMsg(f, "w", toTime(0));
  unknown.status(200);  // from a newer publisher: not a valid fix here
  EXPECT_EQ(fromFixMsg(unknown).status, FixStatus::BadInput);
}

TEST(Convert, PoseStamped) {
  const Fix f = sampleFix();
  const geometry_msgs::msg::PoseStamped m = toPoseStamped(f, "world", toTime(7'000'000'000));
  EXPECT_EQ(m.header().stamp().sec(), 7);
  EXPECT_EQ(m.header().frame_id(), "world");
  EXPECT_EQ(m.pose().position().x(), 1.5);
  EXPECT_EQ(m.pose().position().y(), -2.25);
  EXPECT_EQ(m.pose().position().z(), 0.75);
  EXPECT_EQ(m.pose().orientation().x(), f.orientation.x());
  EXPECT_EQ(m.pose().orientation().y(), f.orientation.y());
  EXPECT_EQ(m.pose().orientation().z(), f.orientation.z());
  EXPECT_EQ(m.pose().orientation().w(), f.orientation.w());
}

TEST(Convert, PoseCovarianceLayout) {
  const Fix f = sampleFix();
  const auto m = toPoseWithCovarianceStamped(f, "world", toTime(1));
  EXPECT_EQ(m.header().stamp().nanosec(), 1u);
  EXPECT_EQ(m.pose().pose().position().y(), -2.25);
  EXPECT_EQ(m.pose().pose().orientation().w(), f.orientation.w());
  const std::array<double, 36>& c = m.pose().covariance();
  for (int r = 0; r < 6; ++r) {
    for (int col = 0; col < 6; ++col) {
      const double v = c[6 * r + col];
      if (r < 3 && col < 3) {
        EXPECT_EQ(v, f.position_cov_m2(r, col)) << r << "," << col;  // position block, row-major
      } else if (r == col) {
        EXPECT_EQ(v, kUnknownOrientationVariance) << r;  // orientation: unknown
      } else {
        EXPECT_EQ(v, 0.0) << r << "," << col;  // no cross terms
      }
    }
  }
  const auto custom = toPoseWithCovarianceStamped(f, "world", toTime(1), 0.01);
  EXPECT_EQ(custom.pose().covariance()[21], 0.01);
  EXPECT_EQ(custom.pose().covariance()[35], 0.01);
}

// Two sets, the second turned 90 degrees about z and with its own LEDs: the message has each set's
// id, pose and LEDs in both frames, in map order.
TEST(Convert, SiteMapMessageHasEverySetInBothFrames) {
  vision::SiteMap site;
  vision::LedSet a;
  a.id = 4;
  a.world_from_set.translation = {1, 2, 0.5};
  vision::LedSet b;
  b.id = 9;
  b.world_from_set.rotation = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  b.world_from_set.translation = {10, 0, 2};
  b.leds.front_m = {0.4, 0, 0.3};
  site.sets = {a, b};
  const irpos_msgs::msg::SiteMap m = toSiteMapMsg(site, "hall", toTime(1'500'000'000));
  EXPECT_EQ(m.header().frame_id(), "hall");
  EXPECT_EQ(m.header().stamp().sec(), 1);
  ASSERT_EQ(m.sets().size(), 2u);
  EXPECT_EQ(m.sets()[0].id(), 4);
  EXPECT_EQ(m.sets()[1].id(), 9);
  EXPECT_EQ(m.sets()[0].pose().position().y(), 2.0);
  EXPECT_EQ(m.sets()[0].pose().orientation().w(), 1.0);
  EXPECT_NEAR(m.sets()[1].pose().orientation().z(), std::sqrt(0.5), 1e-12);
  // Set 0's right LED (0, -0.5, 0) at (1, 1.5, 0.5) in the world.
  EXPECT_EQ(m.sets()[0].leds()[0].y(), -0.5);
  EXPECT_EQ(m.sets()[0].leds_world()[0].y(), 1.5);
  EXPECT_EQ(m.sets()[0].leds_world()[0].z(), 0.5);
  // Set 1's front LED (0.4, 0, 0.3) turned to (0, 0.4, 0.3), then moved to (10, 0.4, 2.3).
  EXPECT_EQ(m.sets()[1].leds()[1].x(), 0.4);
  EXPECT_NEAR(m.sets()[1].leds_world()[1].x(), 10.0, 1e-12);
  EXPECT_NEAR(m.sets()[1].leds_world()[1].y(), 0.4, 1e-12);
  EXPECT_NEAR(m.sets()[1].leds_world()[1].z(), 2.3, 1e-12);
}

TEST(Convert, SiteMapIdOffTheWireIsNamed) {
  vision::SiteMap site;
  site.sets.resize(2);
  site.sets[1].id = 300;
  try {
    toSiteMapMsg(site, "w", toTime(0));
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sets[1].id: 300"), std::string::npos) << e.what();
  }
}

TEST(Convert, StatusMessage) {
  ServiceStatus s;
  s.frames_in_hz = 60;
  s.frames_out_hz = 59.5f;
  s.frames_dropped = 3;
  s.camera_state = "streaming";
  s.last_error = "timeout";
  s.processing_p50_us = 50;
  s.processing_p90_us = 90;
  s.processing_p99_us = 99;
  s.uptime_s = 12.5;
  s.version = "0.1.0";
  s.recorder_frames_written = 1200;
  s.recorder_frames_dropped = 7;
  s.attitude_samples = 900;
  s.attitude_rejected = 3;
  s.attitude_frames = 550;
  const irpos_msgs::msg::Status m = toStatusMsg(s, "", toTime(3'000'000'000));
  EXPECT_EQ(m.header().stamp().sec(), 3);
  EXPECT_EQ(m.frames_in_hz(), 60.0f);
  EXPECT_EQ(m.frames_out_hz(), 59.5f);
  EXPECT_EQ(m.frames_dropped(), 3u);
  EXPECT_EQ(m.camera_state(), "streaming");
  EXPECT_EQ(m.last_error(), "timeout");
  EXPECT_EQ(m.processing_p50_us(), 50.0f);
  EXPECT_EQ(m.processing_p90_us(), 90.0f);
  EXPECT_EQ(m.processing_p99_us(), 99.0f);
  EXPECT_EQ(m.uptime_s(), 12.5);
  EXPECT_EQ(m.version(), "0.1.0");
  EXPECT_EQ(m.recorder_frames_written(), 1200u);
  EXPECT_EQ(m.recorder_frames_dropped(), 7u);
  EXPECT_EQ(m.attitude_samples(), 900u);
  EXPECT_EQ(m.attitude_rejected(), 3u);
  EXPECT_EQ(m.attitude_frames(), 550u);
}

}  // namespace
}  // namespace irpos::dds
