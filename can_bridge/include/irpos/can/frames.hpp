// CAN frame layer of the bridge: encodes a vision::Fix into classic CAN frames laid out as in
// can_bridge/irpos.dbc (the single source of truth; keep both in step). No I/O here.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "irpos/vision/fix.hpp"

namespace irpos::can {

// One classic CAN frame (as SocketCAN's can_frame, minus the flags we do not use).
struct CanFrame {
  std::uint32_t id = 0;                // 11-bit (or 29-bit when extended) identifier
  std::uint8_t len = 8;                // data length code, bytes (always 8 here)
  std::array<std::uint8_t, 8> data{};  // payload, byte 0 first on the wire
  bool extended = false;               // true: 29-bit identifier
};

// Identifier offsets from the configured base (irpos.dbc, README).
// LedSet (issue #16) came after Status, so it is the last offset although it is sent with a fix.
enum class FrameOffset : std::uint8_t {
  Position = 0,
  Orientation = 1,
  Quality = 2,
  Status = 3,
  LedSet = 4,
};
inline constexpr std::size_t kFrameTypes = 5;
// Frames per fix: position, orientation, quality, LED set (one group counter).
inline constexpr std::size_t kFixFrames = 4;

// E2E Data ID per frame type: 0x1E00 + offset. Independent of the base identifier, so moving the
// base does not change the CRCs, but a frame decoded as another type fails its CRC.
inline constexpr std::uint16_t kDataIdBase = 0x1E00;
constexpr std::uint16_t dataId(FrameOffset o) {
  return static_cast<std::uint16_t>(kDataIdBase + static_cast<std::uint16_t>(o));
}

// Raw value that means "not available" (NaN or infinite input) in the signed 16-bit signals.
inline constexpr std::int16_t kSignedNa = INT16_MIN;
// Same for the unsigned 16-bit signals (residual, sigma, age).
inline constexpr std::uint16_t kUnsignedNa = 0xFFFF;

// Quality frame flag bits (byte 3). Clamped: the true value was out of range; the signal holds
// the nearest limit. InvalidInput: some input was NaN/inf; that signal holds the NA raw value.
enum QualityFlag : std::uint8_t {
  kPositionClamped = 1u << 0,
  kOrientationClamped = 1u << 1,
  kResidualClamped = 1u << 2,
  kSigmaClamped = 1u << 3,
  kInvalidInput = 1u << 4,
  kTracking = 1u << 5,  // informative: found by the tracking search near the last fix
};

// Status frame: the bridge's view of the position it forwards.
enum class BridgeState : std::uint8_t {
  Ok = 0,       // the last fix is valid and younger than stale_after_ms
  Invalid = 1,  // the last fix is recent but not valid (status != Ok or invalid input)
  Stale = 2,    // no fix yet, the last one is older than stale_after_ms, or the source is lost
};
inline constexpr std::uint8_t kStatusAgeClamped = 1u << 4;  // byte 2 bit 4: age >= 65535 ms
// Byte 2 bit 5 (issue #12): other writers of the fix are matched now; the bridge refuses them and
// forwards only the trusted one. Was always 0 before, so old decoders read it as "no conflict".
inline constexpr std::uint8_t kStatusWriterConflict = 1u << 5;
inline constexpr std::uint8_t kNoLastFixStatus = 0xFF;  // LastFixStatus when there is none

struct EncoderConfig {
  std::uint32_t base_id = 0x300;      // identifier of the position frame; +1..+4 follow
  bool extended = false;              // 29-bit identifiers (base_id + 4 must fit 29 bits)
  std::int64_t stale_after_ms = 200;  // fix age above which the status frame says Stale
};

// Per-bridge transmit state; one instance per CAN channel, zero-initialised at start.
struct EncoderState {
  std::array<std::uint8_t, kFrameTypes> alive{};  // next alive counter per frame type, 0..15
  std::uint8_t group = 0;                         // group counter of the next fix, 0..15
  std::uint8_t last_group = 0;      // group counter of the last fix sent (status frame echoes it)
  std::uint8_t last_flags = 0;      // quality flags of the last fix sent
  std::uint32_t fixes_sent = 0;     // fixes encoded (status frame carries it mod 256)
  std::uint32_t invalid_fixes = 0;  // of those, not valid (status frame carries it mod 256)
};

// What the status frame reports besides the encoder's counters.
struct StatusInput {
  bool have_fix = false;                                      // a fix has been encoded since start
  vision::FixStatus last_status = vision::FixStatus::NoLeds;  // status of that fix
  std::int64_t age_ms = 0;  // now minus the time the last fix was encoded, milliseconds
  // The fix publisher is known to be gone (DDS liveliness lost or deadline missed) since the
  // last fix: Stale whatever the age, until the next fix.
  bool source_lost = false;
  // Other writers of the fix are matched now (refused; TrustedWriter): WriterConflict set.
  bool writer_conflict = false;
};

// Throws std::invalid_argument when the identifiers (base_id .. base_id + 4) do not fit 11 (or
// 29) bits.
void validate(const EncoderConfig& config);

// Position, orientation, quality and LED-set frames of one fix, in this order, sharing one group
// counter. Values out of range are clamped and flagged, NaN/inf are sent as NA and flagged;
// nothing wraps. The LED-set frame carries Fix::led_set as is (255 = not known).
std::array<CanFrame, kFixFrames> encodeFix(const vision::Fix& fix, EncoderState& state,
                                           const EncoderConfig& config);

// What the status frame says for this input: Stale without a fix, with one older than
// stale_after_ms or with source_lost; else Invalid if that fix was not valid; else Ok.
BridgeState bridgeState(const StatusInput& input, const EncoderState& state,
                        const EncoderConfig& config);

// Status/heartbeat frame, sent periodically whether or not there is a fix.
CanFrame encodeStatus(const StatusInput& input, EncoderState& state, const EncoderConfig& config);

// CRC-8/SAE-J1850: poly 0x1D, init 0xFF, xorout 0xFF, no reflection (check 0x4B on "123456789").
std::uint8_t crc8J1850(std::span<const std::uint8_t> bytes);
// The E2E CRC of byte 0: CRC-8/SAE-J1850 over Data ID low byte, high byte, then bytes 1..7.
std::uint8_t e2eCrc(std::uint16_t data_id, const std::array<std::uint8_t, 8>& data);

// The orientation signals: intrinsic Z-Y-X Euler angles (yaw, pitch, roll), degrees.
struct YawPitchRoll {
  double yaw_deg = 0;    // about world z, -180..180
  double pitch_deg = 0;  // about the once-rotated y, -90..90
  double roll_deg = 0;   // about the twice-rotated x, -180..180
};
YawPitchRoll toYawPitchRoll(const Eigen::Quaterniond& q);

}  // namespace irpos::can
