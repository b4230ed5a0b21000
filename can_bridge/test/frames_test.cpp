// Encoder-only properties: CRC, counters, identifiers, status frame.
#include "irpos/can/frames.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string_view>

#include "irpos_can.h"

namespace irpos::can {
namespace {

// (1e300, 1e300, 0, 0) is a 90 degree roll: its plain norm overflows to inf, and normalising by
// it gave 0/0/0/0, sent as yaw/pitch/roll 0/0/0, no flag, BridgeState OK.
TEST(Encoder, HugeQuaternionIsNormalisedNotZeroed) {
  vision::Fix fix;
  fix.status = vision::FixStatus::Ok;
  fix.orientation = Eigen::Quaterniond(1e300, 1e300, 0, 0);
  const YawPitchRoll e = toYawPitchRoll(fix.orientation);
  EXPECT_NEAR(e.roll_deg, 90, 1e-9);
  EXPECT_NEAR(e.pitch_deg, 0, 1e-9);
  EXPECT_NEAR(e.yaw_deg, 0, 1e-9);
  EncoderState state;
  const EncoderConfig config;
  const auto frames = encodeFix(fix, state, config);
  const auto& ori = frames[1].data;
  EXPECT_EQ(static_cast<std::int16_t>(ori[6] | ori[7] << 8), 9000);  // roll, 0.01 deg
  EXPECT_EQ(state.last_flags & kInvalidInput, 0);
  // Not a rotation at all: flagged, whatever its size.
  fix.orientation = Eigen::Quaterniond(0, 0, 0, 0);
  (void)encodeFix(fix, state, config);
  EXPECT_NE(state.last_flags & kInvalidInput, 0);
}

TEST(Crc8, J1850CheckValue) {
  constexpr std::string_view kCheck = "123456789";
  std::array<std::uint8_t, 9> bytes{};
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(kCheck[i]);
  EXPECT_EQ(crc8J1850(bytes), 0x4B);
  // The C decoder's CRC is the same function.
  EXPECT_EQ(irpos_can_crc8_final(irpos_can_crc8_update(0xFF, bytes.data(), 9)), 0x4B);
}

TEST(Crc8, E2eCoversDataIdAndBytes1To7) {
  std::array<std::uint8_t, 8> d{0x00, 0x12, 1, 2, 3, 4, 5, 6};
  const std::uint8_t crc = e2eCrc(0x1E00, d);
  d[0] = 0xAA;  // byte 0 is not covered
  EXPECT_EQ(e2eCrc(0x1E00, d), crc);
  EXPECT_NE(e2eCrc(0x1E01, d), crc);
  const std::array<std::uint8_t, 9> manual{0x00, 0x1E, 0x12, 1, 2, 3, 4, 5, 6};
  EXPECT_EQ(crc8J1850(manual), crc);
  EXPECT_EQ(irpos_can_e2e_crc(0, d.data()), crc);
}

TEST(Encoder, AliveCounterWrapsFifteenToZero) {
  EncoderState st;
  const EncoderConfig cfg;
  vision::Fix fix;
  for (int n = 0; n < 17; ++n) {
    const auto frames = encodeFix(fix, st, cfg);
    for (const auto& f : frames) {
      EXPECT_EQ(f.data[1] & 0x0F, n % 16) << "fix " << n;  // 14, 15, 0, 1 ...
      EXPECT_EQ(f.data[1] >> 4, n % 16) << "fix " << n;    // one group counter per fix
    }
  }
  EXPECT_EQ(st.alive[0], 1);
  // The status frame has its own alive counter.
  EXPECT_EQ(encodeStatus({}, st, cfg).data[1] & 0x0F, 0);
  EXPECT_EQ(encodeStatus({}, st, cfg).data[1] & 0x0F, 1);
}

TEST(Encoder, IdentifiersFromBase) {
  EncoderState st;
  EncoderConfig cfg;
  cfg.base_id = 0x120;
  const auto f = encodeFix(vision::Fix{}, st, cfg);
  EXPECT_EQ(f[0].id, 0x120u);
  EXPECT_EQ(f[1].id, 0x121u);
  EXPECT_EQ(f[2].id, 0x122u);
  EXPECT_EQ(f[3].id, 0x124u);  // the LED set, after the status frame's offset
  EXPECT_EQ(encodeStatus({}, st, cfg).id, 0x123u);
  for (const auto& fr : f) {
    EXPECT_EQ(fr.len, 8);
    EXPECT_FALSE(fr.extended);
  }
  cfg.base_id = 0x7FB;  // LED-set frame on 0x7FF, the last 11-bit identifier
  EXPECT_NO_THROW(validate(cfg));
  cfg.base_id = 0x7FC;
  EXPECT_THROW(encodeFix(vision::Fix{}, st, cfg), std::invalid_argument);
  cfg.extended = true;
  cfg.base_id = 0x18FF0000;
  const auto x = encodeFix(vision::Fix{}, st, cfg);
  EXPECT_TRUE(x[0].extended);
  EXPECT_EQ(x[2].id, 0x18FF0002u);
  EXPECT_TRUE(x[3].extended);
  EXPECT_EQ(x[3].id, 0x18FF0004u);
  cfg.base_id = 0x1FFFFFFB;
  EXPECT_NO_THROW(validate(cfg));
  cfg.base_id = 0x1FFFFFFC;
  EXPECT_THROW(validate(cfg), std::invalid_argument);
}

// Issue #16: the set id rides in its own frame (base+4, Data ID 0x1E04), last of the group, byte 2
// as is (255 = not known), bytes 3..7 reserved 0, E2E like the other three.
TEST(Encoder, LedSetFrameCarriesTheSetOfTheFix) {
  EncoderState st;
  const EncoderConfig cfg;
  for (const std::uint8_t set :
       {std::uint8_t{0}, std::uint8_t{7}, std::uint8_t{254}, vision::kNoLedSet}) {
    vision::Fix fix;
    fix.status = vision::FixStatus::Ok;
    fix.led_set = set;
    const auto f = encodeFix(fix, st, cfg);
    ASSERT_EQ(f.size(), 4u);
    EXPECT_EQ(f[3].id, cfg.base_id + 4);
    EXPECT_EQ(f[3].data[2], set);
    for (std::size_t b = 3; b < 8; ++b) EXPECT_EQ(f[3].data[b], 0) << "byte " << b;
    EXPECT_EQ(f[3].data[1] >> 4, f[0].data[1] >> 4);  // the group of the fix
    EXPECT_EQ(dataId(FrameOffset::LedSet), 0x1E04);
    EXPECT_EQ(f[3].data[0], e2eCrc(0x1E04, f[3].data));
    EXPECT_EQ(irpos_can_e2e_crc(IRPOS_CAN_OFF_LED_SET, f[3].data.data()), f[3].data[0]);
  }
  EXPECT_EQ(st.alive[static_cast<std::size_t>(FrameOffset::LedSet)], 4);  // its own counter
}

std::uint16_t u16(const CanFrame& f, std::size_t at) {
  return static_cast<std::uint16_t>(f.data[at] | (f.data[at + 1] << 8));
}

TEST(Encoder, StatusStates) {
  EncoderState st;
  EncoderConfig cfg;
  cfg.stale_after_ms = 200;
  auto f = encodeStatus({}, st, cfg);  // no fix yet
  EXPECT_EQ(f.data[2], static_cast<int>(BridgeState::Stale));
  EXPECT_EQ(f.data[3], kNoLastFixStatus);
  EXPECT_EQ(u16(f, 4), kUnsignedNa);

  vision::Fix ok;
  ok.status = vision::FixStatus::Ok;
  encodeFix(ok, st, cfg);
  f = encodeStatus({true, vision::FixStatus::Ok, 200}, st, cfg);
  EXPECT_EQ(f.data[2], static_cast<int>(BridgeState::Ok));
  EXPECT_EQ(u16(f, 4), 200);
  EXPECT_EQ(f.data[6], 1);
  EXPECT_EQ(f.data[7], 0);
  f = encodeStatus({true, vision::FixStatus::Ok, 201}, st, cfg);
  EXPECT_EQ(f.data[2], static_cast<int>(BridgeState::Stale));
  f = encodeStatus({true, vision::FixStatus::Ok, 100000}, st, cfg);  // clamped, flagged
  EXPECT_EQ(f.data[2], static_cast<int>(BridgeState::Stale) | kStatusAgeClamped);
  EXPECT_EQ(u16(f, 4), 65534);
  // Another writer of the fix matched: WriterConflict (bit 5), the state bits unchanged.
  f = encodeStatus({true, vision::FixStatus::Ok, 200, false, true}, st, cfg);
  EXPECT_EQ(f.data[2], static_cast<int>(BridgeState::Ok) | kStatusWriterConflict);
  EXPECT_EQ(kStatusWriterConflict, 1u << 5);

  vision::Fix bad;
  bad.status = vision::FixStatus::NoTriplet;
  encodeFix(bad, st, cfg);
  f = encodeStatus({true, vision::FixStatus::NoTriplet, 10}, st, cfg);
  EXPECT_EQ(f.data[2], static_cast<int>(BridgeState::Invalid));
  EXPECT_EQ(f.data[3], 3);
  EXPECT_EQ(f.data[6], 2);
  EXPECT_EQ(f.data[7], 1);
  EXPECT_EQ(f.data[1] >> 4, 1);  // echoes the last group
  EXPECT_EQ(f.data[0], e2eCrc(dataId(FrameOffset::Status), f.data));
}

}  // namespace
}  // namespace irpos::can
