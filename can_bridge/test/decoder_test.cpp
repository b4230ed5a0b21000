// Round trip of every signal, encoder -> fc/irpos_can.h: min, max, out of range, NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "irpos/can/frames.hpp"
#include "irpos_can.h"

namespace irpos::can {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

vision::Fix okFix() {
  vision::Fix f;
  f.status = vision::FixStatus::Ok;
  f.position_m = {1.0, 2.0, 3.0};
  f.residual_px = 0.5;
  f.position_cov_m2 = Eigen::Matrix3d::Identity() * (0.003 * 0.003);  // sigma 3*sqrt(3) mm
  return f;
}

Eigen::Quaterniond ypr(double yaw, double pitch, double roll) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw * kDegToRad, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch * kDegToRad, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll * kDegToRad, Eigen::Vector3d::UnitX()));
}

// Encodes with a fresh state and decodes with a fresh receiver; fails if no group completes.
irpos_can_fix roundTrip(const vision::Fix& fix) {
  EncoderState st;
  const EncoderConfig cfg;
  irpos_can_rx rx;
  irpos_can_init(&rx, cfg.base_id);
  std::vector<int> results;
  for (const auto& f : encodeFix(fix, st, cfg))
    results.push_back(irpos_can_rx_frame(&rx, f.id, f.data.data(), f.len, 0));
  // The group completes on the quality frame; the LED-set frame follows it.
  EXPECT_EQ(results, (std::vector<int>{IRPOS_CAN_PARTIAL, IRPOS_CAN_PARTIAL, IRPOS_CAN_FIX,
                                       IRPOS_CAN_LED_SET}));
  return rx.fix;
}

TEST(RoundTrip, LedSet) {
  for (const int set : {0, 1, 254, 255}) {
    auto f = okFix();
    f.led_set = static_cast<std::uint8_t>(set);
    EXPECT_EQ(roundTrip(f).led_set, set);
  }
  static_assert(IRPOS_CAN_NO_LED_SET == vision::kNoLedSet);
}

TEST(RoundTrip, PositionLimits) {
  auto f = okFix();
  f.position_m = {32.767, -32.767, 0.0004};
  auto d = roundTrip(f);
  EXPECT_EQ(d.pos_mm[0], 32767);
  EXPECT_EQ(d.pos_mm[1], -32767);
  EXPECT_EQ(d.pos_mm[2], 0);
  EXPECT_EQ(d.flags, 0);
  EXPECT_TRUE(d.valid);
  for (int axis = 0; axis < 3; ++axis) {
    for (const double v : {40.0, -1e9}) {
      f = okFix();
      f.position_m[axis] = v;
      d = roundTrip(f);
      EXPECT_EQ(d.pos_mm[axis], v > 0 ? 32767 : -32767) << axis;  // clamped, not wrapped
      EXPECT_EQ(d.flags, IRPOS_CAN_FLAG_POS_CLAMPED) << axis;
      EXPECT_TRUE(d.valid);  // clamped is flagged, the FC decides
    }
    f = okFix();
    f.position_m[axis] = kNaN;
    d = roundTrip(f);
    EXPECT_EQ(d.pos_mm[axis], IRPOS_CAN_NA_S16);
    EXPECT_EQ(d.flags, IRPOS_CAN_FLAG_INVALID_INPUT);
    EXPECT_FALSE(d.valid);
  }
  f = okFix();
  f.position_m = {1.2344, -1.2346, 10.0};
  d = roundTrip(f);
  EXPECT_EQ(d.pos_mm[0], 1234);
  EXPECT_EQ(d.pos_mm[1], -1235);
  EXPECT_EQ(d.pos_mm[2], 10000);
}

TEST(RoundTrip, OrientationLimits) {
  auto f = okFix();
  f.orientation = ypr(179.99, 89.0, -179.99);
  auto d = roundTrip(f);
  EXPECT_EQ(d.ypr_cdeg[0], 17999);
  EXPECT_EQ(d.ypr_cdeg[1], 8900);
  EXPECT_EQ(d.ypr_cdeg[2], -17999);
  EXPECT_EQ(d.flags, 0);
  f.orientation = ypr(-12.34, -45.67, 0.01);
  d = roundTrip(f);
  EXPECT_EQ(d.ypr_cdeg[0], -1234);
  EXPECT_EQ(d.ypr_cdeg[1], -4567);
  EXPECT_EQ(d.ypr_cdeg[2], 1);
  f.orientation = ypr(180.0, 0, 0);  // +-180 both in range
  d = roundTrip(f);
  EXPECT_EQ(std::abs(d.ypr_cdeg[0]), 18000);
  EXPECT_EQ(d.flags, 0);
  // Euler angles cannot leave their range; a non-finite quaternion is the invalid case.
  f.orientation.coeffs() << kNaN, 0, 0, 1;
  d = roundTrip(f);
  EXPECT_EQ(d.ypr_cdeg[0], IRPOS_CAN_NA_S16);
  EXPECT_EQ(d.ypr_cdeg[1], IRPOS_CAN_NA_S16);
  EXPECT_EQ(d.ypr_cdeg[2], IRPOS_CAN_NA_S16);
  EXPECT_EQ(d.flags, IRPOS_CAN_FLAG_INVALID_INPUT);
  EXPECT_FALSE(d.valid);
}

TEST(RoundTrip, QualityLimits) {
  auto f = okFix();
  f.residual_px = 655.34;
  f.position_cov_m2 = Eigen::Matrix3d::Zero();
  f.position_cov_m2(0, 0) = 65.534 * 65.534;
  auto d = roundTrip(f);
  EXPECT_EQ(d.residual_cpx, 65534);
  EXPECT_EQ(d.sigma_mm, 65534);
  EXPECT_EQ(d.flags, 0);
  f.residual_px = 0;
  f.position_cov_m2 = Eigen::Matrix3d::Zero();
  d = roundTrip(f);
  EXPECT_EQ(d.residual_cpx, 0);
  EXPECT_EQ(d.sigma_mm, 0);
  f.residual_px = 1000;
  f.position_cov_m2(2, 2) = 1e6;
  d = roundTrip(f);
  EXPECT_EQ(d.residual_cpx, 65534);
  EXPECT_EQ(d.sigma_mm, 65534);
  EXPECT_EQ(d.flags, IRPOS_CAN_FLAG_RESIDUAL_CLAMPED | IRPOS_CAN_FLAG_SIGMA_CLAMPED);
  f = okFix();
  f.residual_px = -1;
  EXPECT_EQ(roundTrip(f).flags, IRPOS_CAN_FLAG_RESIDUAL_CLAMPED);
  f.residual_px = kNaN;
  f.position_cov_m2(1, 1) = kNaN;
  d = roundTrip(f);
  EXPECT_EQ(d.residual_cpx, IRPOS_CAN_NA_U16);
  EXPECT_EQ(d.sigma_mm, IRPOS_CAN_NA_U16);
  EXPECT_EQ(d.flags, IRPOS_CAN_FLAG_INVALID_INPUT);
  f = okFix();
  f.position_cov_m2(0, 0) = -1;  // not a covariance
  EXPECT_EQ(roundTrip(f).sigma_mm, IRPOS_CAN_NA_U16);
}

TEST(RoundTrip, StatusAndTracking) {
  for (int s = 0; s <= 8; ++s) {
    auto f = okFix();
    f.status = static_cast<vision::FixStatus>(s);
    f.tracking = true;
    const auto d = roundTrip(f);
    EXPECT_EQ(d.fix_status, s);
    EXPECT_EQ(d.flags, IRPOS_CAN_FLAG_TRACKING);
    EXPECT_EQ(d.valid, s == 0 ? 1 : 0);
  }
}

}  // namespace
}  // namespace irpos::can
