#include "irpos/mavlink/frame.hpp"

#include <algorithm>

#include "irpos/mavlink/messages.hpp"

namespace irpos::mavlink {

std::optional<MessageSpec> findSpec(std::uint32_t id) {
  for (const MessageSpec& s : kKnownMessages) {
    if (s.id == id) return s;
  }
  return std::nullopt;
}

std::uint16_t crcAccumulate(std::uint8_t byte, std::uint16_t crc) {
  // The MAVLink spec's formulation of CRC-16/MCRF4XX, one byte at a time.
  std::uint8_t tmp = byte ^ static_cast<std::uint8_t>(crc & 0xFF);
  tmp = static_cast<std::uint8_t>(tmp ^ (tmp << 4));
  return static_cast<std::uint16_t>((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4));
}

std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  for (const std::uint8_t b : bytes) crc = crcAccumulate(b, crc);
  return crc;
}

std::vector<std::uint8_t> encodeFrame(const MessageSpec& spec, const FrameHeader& header,
                                      std::span<const std::uint8_t> payload) {
  std::size_t length = std::min<std::size_t>(payload.size(), spec.max_length);
  while (length > 1 && payload[length - 1] == 0) --length;  // MAVLink 2 zero-byte truncation
  std::vector<std::uint8_t> out;
  out.reserve(kHeaderV2 + length + kChecksum);
  out.push_back(kStxV2);
  out.push_back(static_cast<std::uint8_t>(length));
  out.push_back(0);  // incompatibility flags: unsigned
  out.push_back(0);  // compatibility flags
  out.push_back(header.sequence);
  out.push_back(header.system_id);
  out.push_back(header.component_id);
  out.push_back(static_cast<std::uint8_t>(spec.id & 0xFF));
  out.push_back(static_cast<std::uint8_t>((spec.id >> 8) & 0xFF));
  out.push_back(static_cast<std::uint8_t>((spec.id >> 16) & 0xFF));
  out.insert(out.end(), payload.begin(), payload.begin() + static_cast<std::ptrdiff_t>(length));
  std::uint16_t crc = crc16(std::span(out).subspan(1));  // everything after STX
  crc = crcAccumulate(spec.crc_extra, crc);
  out.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  out.push_back(static_cast<std::uint8_t>(crc >> 8));
  return out;
}

std::vector<Frame> Parser::feed(std::span<const std::uint8_t> bytes) {
  std::vector<Frame> out;
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  std::size_t start = 0;  // first byte of buffer_ not yet consumed
  for (;;) {
    const auto stx =
        std::find_if(buffer_.begin() + static_cast<std::ptrdiff_t>(start), buffer_.end(),
                     [](std::uint8_t b) { return b == kStxV2 || b == kStxV1; });
    const auto at = static_cast<std::size_t>(stx - buffer_.begin());
    counters_.garbage_bytes += at - start;
    start = at;
    if (start == buffer_.size()) break;
    // Work on a view from `start`: shift once per feed, not once per frame.
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start));
    start = 0;
    const long taken = tryFrame(out);
    if (taken == 0) break;  // incomplete: wait for more bytes
    start = taken < 0 ? 1 : static_cast<std::size_t>(taken);
  }
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start));
  return out;
}

long Parser::tryFrame(std::vector<Frame>& out) {
  const bool v2 = buffer_[0] == kStxV2;
  const std::size_t header = v2 ? kHeaderV2 : kHeaderV1;
  if (buffer_.size() < 2) return 0;
  const std::size_t length = buffer_[1];
  std::size_t total = header + length + kChecksum;
  if (v2) {
    if (buffer_.size() < 3) return 0;
    const std::uint8_t incompat = buffer_[2];
    if ((incompat & ~kIncompatSigned) != 0) {
      ++counters_.bad_flags;  // the spec: drop a frame with incompatibility flags we lack
      return -1;
    }
    if (incompat & kIncompatSigned) total += kSignature;
  }
  if (buffer_.size() < total) return 0;

  Frame f;
  f.version = v2 ? 2 : 1;
  f.payload_length = static_cast<std::uint8_t>(length);
  if (v2) {
    f.header = {buffer_[4], buffer_[5], buffer_[6]};
    f.message_id = static_cast<std::uint32_t>(buffer_[7]) |
                   (static_cast<std::uint32_t>(buffer_[8]) << 8) |
                   (static_cast<std::uint32_t>(buffer_[9]) << 16);
  } else {
    f.header = {buffer_[2], buffer_[3], buffer_[4]};
    f.message_id = buffer_[5];
  }
  const std::optional<MessageSpec> spec = findSpec(f.message_id);
  if (!spec) {
    ++counters_.unknown_message;
    return -1;
  }
  std::uint16_t crc = crc16(std::span(buffer_).subspan(1, header - 1 + length));
  crc = crcAccumulate(spec->crc_extra, crc);
  const std::size_t at = header + length;
  const auto wire = static_cast<std::uint16_t>(buffer_[at] | (buffer_[at + 1] << 8));
  if (crc != wire) {
    ++counters_.bad_crc;
    return -1;
  }
  std::copy_n(buffer_.begin() + static_cast<std::ptrdiff_t>(header), length, f.payload.begin());
  ++counters_.frames;
  out.push_back(f);
  return static_cast<long>(total);
}

}  // namespace irpos::mavlink
