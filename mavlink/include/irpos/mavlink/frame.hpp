// MAVLink 2 framing, written from the MAVLink serialization spec (no MAVLink library is packaged
// for us): header, payload with trailing zero bytes truncated, CRC-16/MCRF4XX over header and
// payload plus the message's CRC_EXTRA. Also a stream parser for what the flight controller sends
// (HEARTBEAT, TIMESYNC), MAVLink 1 and 2, that resyncs on garbage and drops bad frames.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace irpos::mavlink {

inline constexpr std::uint8_t kStxV2 = 0xFD;   // MAVLink 2 start byte
inline constexpr std::uint8_t kStxV1 = 0xFE;   // MAVLink 1 start byte
inline constexpr std::size_t kHeaderV2 = 10;   // STX .. msgid, bytes
inline constexpr std::size_t kHeaderV1 = 6;    // STX .. msgid, bytes
inline constexpr std::size_t kChecksum = 2;    // CRC, bytes
inline constexpr std::size_t kSignature = 13;  // signature block when incompat flag 0x01 is set
inline constexpr std::uint8_t kIncompatSigned = 0x01;
inline constexpr std::size_t kMaxPayload = 255;

// What framing needs to know of one message (its definition in common.xml).
struct MessageSpec {
  std::uint32_t id = 0;         // message id (24 bits in MAVLink 2)
  std::uint8_t crc_extra = 0;   // CRC_EXTRA: checksum seed of the message's base fields
  std::uint8_t min_length = 0;  // payload bytes without extension fields (the MAVLink 1 length)
  std::uint8_t max_length = 0;  // payload bytes with every extension field
};

// The spec of a message id we know, nullopt for any other.
std::optional<MessageSpec> findSpec(std::uint32_t id);

// CRC-16/MCRF4XX (the MAVLink "X.25" checksum: poly 0x1021 reflected, init 0xFFFF, no final xor).
std::uint16_t crcAccumulate(std::uint8_t byte, std::uint16_t crc);
std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc = 0xFFFF);

// Who sends a frame and its place in the sender's sequence.
struct FrameHeader {
  std::uint8_t sequence = 0;      // per-link sequence number, wraps at 256
  std::uint8_t system_id = 1;     // sender's system (the vehicle's, for a companion computer)
  std::uint8_t component_id = 0;  // sender's component (197: visual-inertial odometry)
};

// A MAVLink 2 frame of `payload` (the full, untruncated payload of `spec.max_length` bytes or
// shorter): trailing zero bytes are cut (the first byte always stays), unsigned, no flags.
std::vector<std::uint8_t> encodeFrame(const MessageSpec& spec, const FrameHeader& header,
                                      std::span<const std::uint8_t> payload);

// One frame as received: payload zero-extended to 255 bytes, so truncated fields read as 0.
struct Frame {
  int version = 2;                                  // 1 or 2
  FrameHeader header;                               // sequence, sender
  std::uint32_t message_id = 0;                     // message id
  std::uint8_t payload_length = 0;                  // bytes on the wire
  std::array<std::uint8_t, kMaxPayload> payload{};  // zero beyond payload_length
};

// What the parser threw away, for the link's counters.
struct ParserCounters {
  std::uint64_t frames = 0;           // good frames of known messages
  std::uint64_t bad_crc = 0;          // known message, checksum wrong
  std::uint64_t unknown_message = 0;  // checksum cannot be checked (no CRC_EXTRA): dropped
  std::uint64_t bad_flags = 0;        // MAVLink 2 incompatibility flags we do not know
  std::uint64_t garbage_bytes = 0;    // bytes skipped looking for a start byte
};

// Byte-stream parser. Bytes come in any pieces; every good frame of a known message comes out.
// On a bad frame it skips the start byte and looks for the next one, so a frame hidden behind
// garbage (or a false start byte) is still found. Never reads beyond what it was given.
class Parser {
 public:
  // Appends `bytes` and returns the frames now complete, in order.
  std::vector<Frame> feed(std::span<const std::uint8_t> bytes);
  const ParserCounters& counters() const { return counters_; }
  void reset() { buffer_.clear(); }

 private:
  // Tries to take one frame at buffer_[0] (a start byte). 0: need more bytes; -1: not a frame
  // (drop the start byte); else the frame's length in bytes.
  long tryFrame(std::vector<Frame>& out);

  std::vector<std::uint8_t> buffer_;
  ParserCounters counters_;
};

}  // namespace irpos::mavlink
