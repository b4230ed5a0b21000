#include "irpos/mavlink/dronecan.hpp"

#include <algorithm>

namespace irpos::mavlink::dronecan {
namespace {

constexpr std::uint8_t kStartOfTransfer = 0x80;
constexpr std::uint8_t kEndOfTransfer = 0x40;
constexpr std::uint8_t kToggle = 0x20;

// Appends `bits` (<= 8) of `value` MSB first at `bit_offset` (DroneCAN's bit order: fields
// follow each other, each filling bytes from their most significant bit).
void putBits(std::vector<std::uint8_t>& out, std::size_t& bit_offset, std::uint32_t value,
             int bits) {
  for (int i = bits - 1; i >= 0; --i) {
    if (bit_offset / 8 >= out.size()) out.push_back(0);
    if ((value >> i) & 1u)
      out[bit_offset / 8] |= static_cast<std::uint8_t>(0x80u >> (bit_offset % 8));
    ++bit_offset;
  }
}

std::uint32_t getBits(std::span<const std::uint8_t> in, std::size_t& bit_offset, int bits) {
  std::uint32_t v = 0;
  for (int i = 0; i < bits; ++i) {
    const bool bit = (in[bit_offset / 8] >> (7 - bit_offset % 8)) & 1u;
    v = (v << 1) | (bit ? 1u : 0u);
    ++bit_offset;
  }
  return v;
}

}  // namespace

std::uint16_t crc16Ccitt(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  for (const std::uint8_t b : bytes) {
    crc = static_cast<std::uint16_t>(crc ^ (b << 8));
    for (int i = 0; i < 8; ++i) {
      crc = static_cast<std::uint16_t>((crc & 0x8000) ? (crc << 1) ^ 0x1021 : crc << 1);
    }
  }
  return crc;
}

std::uint16_t transferCrc(std::uint64_t signature, std::span<const std::uint8_t> payload) {
  std::array<std::uint8_t, 8> s{};
  for (std::size_t i = 0; i < 8; ++i) s[i] = static_cast<std::uint8_t>(signature >> (8 * i));
  return crc16Ccitt(payload, crc16Ccitt(s));
}

std::uint32_t messageId(std::uint8_t priority, std::uint16_t type_id, std::uint8_t source_node) {
  return (static_cast<std::uint32_t>(priority & 0x1F) << 24) |
         (static_cast<std::uint32_t>(type_id) << 8) | (source_node & 0x7Fu);
}

std::vector<CanFrame> encodeBroadcast(std::uint64_t signature, std::uint16_t type_id,
                                      std::uint8_t priority, std::uint8_t source_node,
                                      std::uint8_t transfer_id,
                                      std::span<const std::uint8_t> payload) {
  const std::uint32_t id = messageId(priority, type_id, source_node);
  const auto tid = static_cast<std::uint8_t>(transfer_id & 0x1F);
  std::vector<CanFrame> frames;
  if (payload.size() <= 7) {
    CanFrame f{id, static_cast<std::uint8_t>(payload.size() + 1), {}};
    std::copy(payload.begin(), payload.end(), f.data.begin());
    f.data[payload.size()] = kStartOfTransfer | kEndOfTransfer | tid;
    frames.push_back(f);
    return frames;
  }
  const std::uint16_t crc = transferCrc(signature, payload);
  std::vector<std::uint8_t> bytes{static_cast<std::uint8_t>(crc & 0xFF),
                                  static_cast<std::uint8_t>(crc >> 8)};
  bytes.insert(bytes.end(), payload.begin(), payload.end());
  bool toggle = false;
  for (std::size_t at = 0; at < bytes.size(); at += 7) {
    const std::size_t n = std::min<std::size_t>(7, bytes.size() - at);
    CanFrame f{id, static_cast<std::uint8_t>(n + 1), {}};
    std::copy_n(bytes.begin() + static_cast<std::ptrdiff_t>(at), n, f.data.begin());
    std::uint8_t tail = tid;
    if (at == 0) tail |= kStartOfTransfer;
    if (at + n == bytes.size()) tail |= kEndOfTransfer;
    if (toggle) tail |= kToggle;
    f.data[n] = tail;
    frames.push_back(f);
    toggle = !toggle;
  }
  return frames;
}

std::vector<std::uint8_t> nodeStatusPayload(std::uint32_t uptime_s, std::uint8_t health,
                                            std::uint8_t mode) {
  std::vector<std::uint8_t> out;
  std::size_t bit = 0;
  for (int i = 0; i < 4; ++i) putBits(out, bit, (uptime_s >> (8 * i)) & 0xFF, 8);  // little-endian
  putBits(out, bit, health, 2);
  putBits(out, bit, mode, 3);
  putBits(out, bit, 0, 3);  // sub_mode
  putBits(out, bit, 0, 8);  // vendor_specific_status_code, little-endian
  putBits(out, bit, 0, 8);
  return out;
}

std::vector<std::uint8_t> targettedPayload(const Targetted& m) {
  std::vector<std::uint8_t> out;
  std::size_t bit = 0;
  putBits(out, bit, m.protocol, 8);
  putBits(out, bit, m.target_node & 0x7Fu, 7);
  putBits(out, bit, static_cast<std::uint32_t>(m.serial_id) & 0x1Fu, 5);
  putBits(out, bit, m.options & 0x0Fu, 4);
  for (int i = 0; i < 3; ++i) putBits(out, bit, (m.baudrate >> (8 * i)) & 0xFF, 8);
  const std::size_t n = std::min(m.buffer.size(), kTargettedMaxBuffer);
  for (std::size_t i = 0; i < n; ++i) putBits(out, bit, m.buffer[i], 8);  // tail array
  return out;
}

std::optional<Targetted> readTargetted(std::span<const std::uint8_t> payload) {
  if (payload.size() < 6 || payload.size() > 6 + kTargettedMaxBuffer) return std::nullopt;
  Targetted m;
  std::size_t bit = 0;
  m.protocol = static_cast<std::uint8_t>(getBits(payload, bit, 8));
  m.target_node = static_cast<std::uint8_t>(getBits(payload, bit, 7));
  const std::uint32_t serial = getBits(payload, bit, 5);
  m.serial_id = static_cast<std::int8_t>((serial & 0x10) ? static_cast<int>(serial) - 32
                                                         : static_cast<int>(serial));
  m.options = static_cast<std::uint8_t>(getBits(payload, bit, 4));
  m.baudrate = 0;
  for (int i = 0; i < 3; ++i) m.baudrate |= getBits(payload, bit, 8) << (8 * i);
  m.buffer.assign(payload.begin() + 6, payload.end());
  return m;
}

std::vector<CanFrame> tunnelFrames(const TunnelEnds& ends, std::uint8_t& transfer_id,
                                   std::span<const std::uint8_t> bytes) {
  std::vector<CanFrame> out;
  for (std::size_t at = 0; at < bytes.size(); at += kTargettedMaxBuffer) {
    Targetted m;
    m.target_node = ends.target_node;
    m.serial_id = ends.serial_id;
    m.baudrate = ends.baudrate;
    const std::size_t n = std::min(kTargettedMaxBuffer, bytes.size() - at);
    m.buffer.assign(bytes.begin() + static_cast<std::ptrdiff_t>(at),
                    bytes.begin() + static_cast<std::ptrdiff_t>(at + n));
    const std::vector<CanFrame> frames =
        encodeBroadcast(kTargettedSignature, kTargettedId, ends.priority, ends.node_id,
                        transfer_id++, targettedPayload(m));
    out.insert(out.end(), frames.begin(), frames.end());
  }
  return out;
}

std::optional<Transfer> Reassembler::feed(const CanFrame& frame) {
  if (frame.length < 1 || frame.length > 8) return std::nullopt;
  if ((frame.id >> 7) & 1u) return std::nullopt;  // a service frame, not a broadcast
  if (((frame.id >> 8) & 0xFFFF) != type_id_) return std::nullopt;
  const std::uint8_t source = frame.id & 0x7F;
  const std::uint8_t tail = frame.data[frame.length - 1];
  const std::uint8_t tid = tail & 0x1F;
  const bool start = tail & kStartOfTransfer, end = tail & kEndOfTransfer, toggle = tail & kToggle;
  const std::span<const std::uint8_t> data(frame.data.data(), frame.length - 1u);
  State& s = sources_[source];
  if (start && end) {
    s.active = false;
    if (toggle) {
      ++dropped_;
      return std::nullopt;
    }
    return Transfer{type_id_, source, tid, {data.begin(), data.end()}};
  }
  if (start) {
    if (s.active) ++dropped_;  // the previous one never ended
    s = State{true, tid, true, {data.begin(), data.end()}};
    if (toggle) {
      s.active = false;
      ++dropped_;
    }
    return std::nullopt;
  }
  if (!s.active || tid != s.transfer_id || toggle != s.toggle) {
    if (s.active) s.active = false;
    ++dropped_;
    return std::nullopt;
  }
  s.bytes.insert(s.bytes.end(), data.begin(), data.end());
  s.toggle = !s.toggle;
  if (s.bytes.size() > 2 + 1024) {  // longer than anything we accept
    s.active = false;
    ++dropped_;
    return std::nullopt;
  }
  if (!end) return std::nullopt;
  s.active = false;
  if (s.bytes.size() < 2) {
    ++dropped_;
    return std::nullopt;
  }
  const auto crc = static_cast<std::uint16_t>(s.bytes[0] | (s.bytes[1] << 8));
  const std::span<const std::uint8_t> payload(s.bytes.data() + 2, s.bytes.size() - 2);
  if (transferCrc(signature_, payload) != crc) {
    ++dropped_;
    return std::nullopt;
  }
  return Transfer{type_id_, source, tid, {payload.begin(), payload.end()}};
}

}  // namespace irpos::mavlink::dronecan
