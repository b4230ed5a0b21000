#include "irpos/mavlink/frame.hpp"

#include <gtest/gtest.h>

#include <string_view>

#include "irpos/mavlink/messages.hpp"

namespace irpos::mavlink {
namespace {

std::vector<std::uint8_t> heartbeatFrame(std::uint8_t seq, std::uint8_t status = kMavStateActive) {
  Heartbeat hb;
  hb.system_status = status;
  return encodeFrame(kHeartbeat, {seq, 1, kMavCompIdVio}, payloadOf(hb));
}

TEST(Crc, CheckValueOfMcrf4xx) {
  // The catalogued check value of CRC-16/MCRF4XX: the CRC of the ASCII bytes "123456789".
  constexpr std::string_view text = "123456789";
  const std::vector<std::uint8_t> bytes(text.begin(), text.end());
  EXPECT_EQ(crc16(bytes), 0x6F91);
}

TEST(Frame, HeaderFieldsAndChecksumLayout) {
  Timesync ts{0x0102030405060708, 0x1122334455667788, 0, 0};
  const std::vector<std::uint8_t> f = encodeFrame(kTimesync, {7, 3, 197}, payloadOf(ts));
  ASSERT_EQ(f.size(), kHeaderV2 + 16 + kChecksum);  // target fields 0: truncated to 16
  EXPECT_EQ(f[0], 0xFD);
  EXPECT_EQ(f[1], 16);
  EXPECT_EQ(f[2], 0);  // incompat
  EXPECT_EQ(f[3], 0);  // compat
  EXPECT_EQ(f[4], 7);
  EXPECT_EQ(f[5], 3);
  EXPECT_EQ(f[6], 197);
  EXPECT_EQ(f[7], 111);
  EXPECT_EQ(f[8], 0);
  EXPECT_EQ(f[9], 0);
  EXPECT_EQ(f[10], 0x08);  // tc1 little-endian
  EXPECT_EQ(f[17], 0x01);
  EXPECT_EQ(f[18], 0x88);  // ts1
  EXPECT_EQ(f[25], 0x11);
  std::uint16_t crc = crc16(std::span(f).subspan(1, kHeaderV2 - 1 + 16));
  crc = crcAccumulate(kTimesync.crc_extra, crc);
  EXPECT_EQ(f[26], crc & 0xFF);
  EXPECT_EQ(f[27], crc >> 8);
}

TEST(Frame, MessageIdIs24BitLittleEndian) {
  const std::vector<std::uint8_t> f = encodeFrame(kOdometry, {0, 1, 197}, payloadOf(Odometry{}));
  EXPECT_EQ(f[7], 331 & 0xFF);
  EXPECT_EQ(f[8], 331 >> 8);
  EXPECT_EQ(f[9], 0);
}

TEST(Frame, TrailingZerosAreTruncatedButTheFirstByteStays) {
  Odometry m;  // quality 0, estimator_type 2: the payload ends at estimator_type
  m.estimator_type = 0;
  m.reset_counter = 0;
  m.child_frame_id = 0;
  m.frame_id = 0;
  m.q = {0, 0, 0, 0};
  const std::vector<std::uint8_t> all_zero = encodeFrame(kOdometry, {}, payloadOf(m));
  EXPECT_EQ(all_zero[1], 1);  // one byte kept
  EXPECT_EQ(all_zero.size(), kHeaderV2 + 1 + kChecksum);

  Odometry q;
  q.quality = 55;
  EXPECT_EQ(encodeFrame(kOdometry, {}, payloadOf(q))[1], 233);
  q.quality = 0;
  EXPECT_EQ(encodeFrame(kOdometry, {}, payloadOf(q))[1], 232);  // ends at estimator_type
}

TEST(Parser, RoundTripsEveryByteSplit) {
  std::vector<std::uint8_t> stream;
  for (std::uint8_t seq = 0; seq < 3; ++seq) {
    const auto f = heartbeatFrame(seq);
    stream.insert(stream.end(), f.begin(), f.end());
  }
  Parser p;
  std::vector<Frame> got;
  for (const std::uint8_t b : stream) {
    for (const Frame& f : p.feed(std::span(&b, 1))) got.push_back(f);
  }
  ASSERT_EQ(got.size(), 3u);
  for (std::uint8_t i = 0; i < 3; ++i) {
    EXPECT_EQ(got[i].header.sequence, i);
    EXPECT_EQ(got[i].header.component_id, 197);
    ASSERT_TRUE(readHeartbeat(got[i]));
    EXPECT_EQ(readHeartbeat(got[i])->system_status, kMavStateActive);
    EXPECT_EQ(readHeartbeat(got[i])->mavlink_version, 3);
  }
  EXPECT_EQ(p.counters().garbage_bytes, 0u);
}

TEST(Parser, ResyncsAfterGarbageAndFalseStartBytes) {
  std::vector<std::uint8_t> stream = {0x00, 0x55, 0xFD, 0x09, 0xFE, 0x03, 0xFD};
  const auto f = heartbeatFrame(9);
  stream.insert(stream.end(), f.begin(), f.end());
  // Enough trailing bytes for the false starts' claimed lengths to be reached and refused.
  stream.insert(stream.end(), 300, 0x11);
  stream.insert(stream.end(), f.begin(), f.end());
  Parser p;
  const std::vector<Frame> got = p.feed(stream);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].header.sequence, 9);
  EXPECT_EQ(got[1].header.sequence, 9);
}

TEST(Parser, DropsBadChecksumsAndFindsTheNextFrame) {
  auto bad = heartbeatFrame(1);
  bad[12] ^= 0x40;  // a payload bit flipped
  const auto good = heartbeatFrame(2);
  std::vector<std::uint8_t> stream = bad;
  stream.insert(stream.end(), good.begin(), good.end());
  Parser p;
  const std::vector<Frame> got = p.feed(stream);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].header.sequence, 2);
  EXPECT_EQ(p.counters().bad_crc, 1u);
}

TEST(Parser, WrongLengthFailsTheChecksum) {
  auto f = heartbeatFrame(1);
  f[1] = 8;  // claims one byte less than it carries
  Parser p;
  EXPECT_TRUE(p.feed(f).empty());
  EXPECT_EQ(p.counters().bad_crc, 1u);
}

TEST(Parser, RefusesUnknownIncompatFlagsAndUnknownMessages) {
  auto flags = heartbeatFrame(1);
  flags[2] = 0x02;
  auto unknown = heartbeatFrame(1);
  unknown[7] = 0x7F;  // message id 127: no CRC_EXTRA known here
  Parser p;
  EXPECT_TRUE(p.feed(flags).empty());
  EXPECT_TRUE(p.feed(unknown).empty());
  EXPECT_EQ(p.counters().bad_flags, 1u);
  EXPECT_EQ(p.counters().unknown_message, 1u);
}

TEST(Parser, SkipsTheSignatureOfSignedFrames) {
  auto f = heartbeatFrame(4);
  f[2] = kIncompatSigned;
  // The CRC covers the flags: recompute it, then append a 13-byte signature.
  f.resize(f.size() - 2);
  std::uint16_t crc = crcAccumulate(kHeartbeat.crc_extra, crc16(std::span(f).subspan(1)));
  f.push_back(crc & 0xFF);
  f.push_back(crc >> 8);
  f.insert(f.end(), 13, 0xAB);
  const auto next = heartbeatFrame(5);
  f.insert(f.end(), next.begin(), next.end());
  Parser p;
  const std::vector<Frame> got = p.feed(f);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].header.sequence, 4);
  EXPECT_EQ(got[1].header.sequence, 5);
}

TEST(Parser, ReadsMavlink1Frames) {
  // MAVLink 1: FE len seq sys comp msgid payload crc (same CRC rule).
  Heartbeat hb;
  hb.autopilot = 12;  // MAV_AUTOPILOT_PX4
  std::vector<std::uint8_t> f = {0xFE, 9, 33, 1, 1, 0};
  const auto payload = payloadOf(hb);
  f.insert(f.end(), payload.begin(), payload.end());
  const std::uint16_t crc = crcAccumulate(kHeartbeat.crc_extra, crc16(std::span(f).subspan(1)));
  f.push_back(crc & 0xFF);
  f.push_back(crc >> 8);
  Parser p;
  const std::vector<Frame> got = p.feed(f);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].version, 1);
  EXPECT_EQ(got[0].header.sequence, 33);
  EXPECT_EQ(readHeartbeat(got[0])->autopilot, 12);
}

TEST(Parser, TruncatedPayloadReadsAsZeros) {
  Timesync request{0, 123456789, 0, 0};
  Parser p;
  const auto got = p.feed(encodeFrame(kTimesync, {}, payloadOf(request)));
  ASSERT_EQ(got.size(), 1u);
  const auto ts = readTimesync(got[0]);
  ASSERT_TRUE(ts);
  EXPECT_EQ(ts->tc1, 0);
  EXPECT_EQ(ts->ts1, 123456789);
  EXPECT_EQ(ts->target_system, 0);
}

}  // namespace
}  // namespace irpos::mavlink
