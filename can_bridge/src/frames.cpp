#include "irpos/can/frames.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace irpos::can {
namespace {

constexpr double kRadToDeg = 57.295779513082320876;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Rounds value/resolution to an integer in [lo, hi]; sets `clamped` (never cleared) when the
// value was outside, returns `na` and sets `invalid` for NaN/inf. Never wraps.
std::int32_t quantise(double value, double resolution, std::int32_t lo, std::int32_t hi,
                      std::int32_t na, bool& clamped, bool& invalid) {
  if (!std::isfinite(value)) {
    invalid = true;
    return na;
  }
  const double raw = std::round(value / resolution);
  if (raw < lo) {
    clamped = true;
    return lo;
  }
  if (raw > hi) {
    clamped = true;
    return hi;
  }
  return static_cast<std::int32_t>(raw);
}

void putU16(std::array<std::uint8_t, 8>& d, std::size_t at, std::uint32_t v) {
  d[at] = static_cast<std::uint8_t>(v & 0xFFu);  // little-endian (Intel), as in the DBC
  d[at + 1] = static_cast<std::uint8_t>((v >> 8) & 0xFFu);
}

void putS16(std::array<std::uint8_t, 8>& d, std::size_t at, std::int32_t v) {
  putU16(d, at,
         static_cast<std::uint32_t>(static_cast<std::uint16_t>(static_cast<std::int16_t>(v))));
}

// Fills byte 1 (alive counter low nibble, group counter high nibble) and the CRC of byte 0.
CanFrame seal(FrameOffset type, std::array<std::uint8_t, 8> data, std::uint8_t group,
              EncoderState& state, const EncoderConfig& config) {
  auto& alive = state.alive[static_cast<std::size_t>(type)];
  data[1] = static_cast<std::uint8_t>((alive & 0x0Fu) | ((group & 0x0Fu) << 4));
  alive = static_cast<std::uint8_t>((alive + 1u) & 0x0Fu);  // 15 -> 0
  data[0] = e2eCrc(dataId(type), data);
  CanFrame f;
  f.id = config.base_id + static_cast<std::uint32_t>(type);
  f.len = 8;
  f.data = data;
  f.extended = config.extended;
  return f;
}

}  // namespace

void validate(const EncoderConfig& config) {
  const std::uint32_t max_id = config.extended ? 0x1FFFFFFFu : 0x7FFu;
  constexpr std::uint32_t kLastOffset = kFrameTypes - 1;
  if (config.base_id > max_id - kLastOffset) {
    throw std::invalid_argument(config.extended ? "CAN base_id + 4 must fit 29 bits"
                                                : "CAN base_id + 4 must fit 11 bits");
  }
}

std::uint8_t crc8J1850(std::span<const std::uint8_t> bytes) {
  std::uint8_t crc = 0xFF;
  for (const std::uint8_t b : bytes) {
    crc ^= b;
    for (int i = 0; i < 8; ++i) {
      crc = static_cast<std::uint8_t>((crc & 0x80u) ? ((crc << 1) ^ 0x1Du) : (crc << 1));
    }
  }
  return static_cast<std::uint8_t>(crc ^ 0xFFu);
}

std::uint8_t e2eCrc(std::uint16_t data_id, const std::array<std::uint8_t, 8>& data) {
  std::array<std::uint8_t, 9> buf{};
  buf[0] = static_cast<std::uint8_t>(data_id & 0xFFu);
  buf[1] = static_cast<std::uint8_t>(data_id >> 8);
  for (std::size_t i = 1; i < 8; ++i) buf[i + 1] = data[i];
  return crc8J1850(buf);
}

YawPitchRoll toYawPitchRoll(const Eigen::Quaterniond& q) {
  // (1e300, 1e300, 0, 0): its squared norm overflows to inf and normalized() makes it 0/0/0/0,
  // i.e. yaw/pitch/roll 0/0/0 with no flag. stableNormalized scales by the largest component
  // first and cannot overflow; ordinary quaternions keep the plain (bit-identical) path.
  const double n2 = q.squaredNorm();
  const Eigen::Quaterniond unit = std::isfinite(n2) && n2 > 0
                                      ? q.normalized()
                                      : Eigen::Quaterniond(q.coeffs().stableNormalized());
  const Eigen::Matrix3d r = unit.toRotationMatrix();
  YawPitchRoll e;
  e.yaw_deg = std::atan2(r(1, 0), r(0, 0)) * kRadToDeg;
  e.pitch_deg = std::asin(std::clamp(-r(2, 0), -1.0, 1.0)) * kRadToDeg;
  e.roll_deg = std::atan2(r(2, 1), r(2, 2)) * kRadToDeg;
  return e;
}

std::array<CanFrame, kFixFrames> encodeFix(const vision::Fix& fix, EncoderState& state,
                                           const EncoderConfig& config) {
  validate(config);
  bool pos_clamped = false, ori_clamped = false, res_clamped = false, sig_clamped = false;
  bool invalid = false;

  std::array<std::uint8_t, 8> pos{};
  for (std::size_t i = 0; i < 3; ++i) {
    putS16(pos, 2 + 2 * i,
           quantise(fix.position_m[static_cast<Eigen::Index>(i)], 0.001, -32767, 32767, kSignedNa,
                    pos_clamped, invalid));
  }

  std::array<std::uint8_t, 8> ori{};
  const auto& c = fix.orientation.coeffs();
  YawPitchRoll e{kNaN, kNaN, kNaN};
  if (c.allFinite() && c.stableNorm() > 1e-9) e = toYawPitchRoll(fix.orientation);
  putS16(ori, 2, quantise(e.yaw_deg, 0.01, -18000, 18000, kSignedNa, ori_clamped, invalid));
  putS16(ori, 4, quantise(e.pitch_deg, 0.01, -9000, 9000, kSignedNa, ori_clamped, invalid));
  putS16(ori, 6, quantise(e.roll_deg, 0.01, -18000, 18000, kSignedNa, ori_clamped, invalid));

  // Position sigma: sqrt(trace(covariance)), the 3-D RMS error, mm.
  const double trace = fix.position_cov_m2.trace();
  const double sigma_m = trace >= 0 ? std::sqrt(trace) : kNaN;
  std::array<std::uint8_t, 8> qual{};
  qual[2] = static_cast<std::uint8_t>(fix.status);
  putU16(qual, 4,
         static_cast<std::uint32_t>(
             quantise(fix.residual_px, 0.01, 0, 65534, kUnsignedNa, res_clamped, invalid)));
  putU16(qual, 6,
         static_cast<std::uint32_t>(
             quantise(sigma_m, 0.001, 0, 65534, kUnsignedNa, sig_clamped, invalid)));
  std::uint8_t flags = 0;
  if (pos_clamped) flags |= kPositionClamped;
  if (ori_clamped) flags |= kOrientationClamped;
  if (res_clamped) flags |= kResidualClamped;
  if (sig_clamped) flags |= kSigmaClamped;
  if (invalid) flags |= kInvalidInput;
  if (fix.tracking) flags |= kTracking;
  qual[3] = flags;

  // Bytes 3..7 stay 0: reserved for later signals, which then read 0 from this bridge.
  std::array<std::uint8_t, 8> set{};
  set[2] = fix.led_set;

  const std::uint8_t group = state.group;
  state.group = static_cast<std::uint8_t>((group + 1u) & 0x0Fu);
  state.last_group = group;
  state.last_flags = flags;
  ++state.fixes_sent;
  if (!fix.valid() || invalid) ++state.invalid_fixes;
  return {seal(FrameOffset::Position, pos, group, state, config),
          seal(FrameOffset::Orientation, ori, group, state, config),
          seal(FrameOffset::Quality, qual, group, state, config),
          seal(FrameOffset::LedSet, set, group, state, config)};
}

BridgeState bridgeState(const StatusInput& input, const EncoderState& state,
                        const EncoderConfig& config) {
  if (!input.have_fix || input.source_lost || input.age_ms > config.stale_after_ms) {
    return BridgeState::Stale;
  }
  if (input.last_status != vision::FixStatus::Ok || (state.last_flags & kInvalidInput)) {
    return BridgeState::Invalid;
  }
  return BridgeState::Ok;
}

CanFrame encodeStatus(const StatusInput& input, EncoderState& state, const EncoderConfig& config) {
  validate(config);
  const BridgeState s = bridgeState(input, state, config);
  std::array<std::uint8_t, 8> d{};
  std::uint32_t age = kUnsignedNa;  // 65535: no fix yet
  bool age_clamped = false;
  if (input.have_fix) {
    const std::int64_t a = input.age_ms < 0 ? 0 : input.age_ms;
    age_clamped = a > 65534;
    age = age_clamped ? 65534u : static_cast<std::uint32_t>(a);
  }
  d[2] = static_cast<std::uint8_t>(static_cast<std::uint8_t>(s) |
                                   (age_clamped ? kStatusAgeClamped : 0u) |
                                   (input.writer_conflict ? kStatusWriterConflict : 0u));
  d[3] = input.have_fix ? static_cast<std::uint8_t>(input.last_status) : kNoLastFixStatus;
  putU16(d, 4, age);
  d[6] = static_cast<std::uint8_t>(state.fixes_sent & 0xFFu);
  d[7] = static_cast<std::uint8_t>(state.invalid_fixes & 0xFFu);
  return seal(FrameOffset::Status, d, state.last_group, state, config);
}

}  // namespace irpos::can
