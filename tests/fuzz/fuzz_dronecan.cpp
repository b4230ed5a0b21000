// libFuzzer target: DroneCAN frames from the bus, as irpos-mavlink's DroneCAN transport reads
// them (mavlink/src/dronecan_transport.cpp, read()): each frame's identifier read as a service
// frame (a GetNodeInfo request), else fed to the uavcan.tunnel.Targetted reassembler, and every
// completed transfer read as a Targetted message. The transport itself needs a SocketCAN
// socket; its read() is this loop around these functions.
// Input: records of 13 bytes: identifier (4 bytes, little-endian, the low 29 bits), length
// (1 + byte % 8) and 8 data bytes (the first `length` used); a shorter rest is ignored.
// Oracles: a service identifier read back encodes to the same identifier; a reassembled
// transfer is at most 1024 bytes and, sent again with encodeBroadcast, reassembles to the same
// transfer; a Targetted read is at most 120 bytes of tunnel data and writes back to itself.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <vector>

#include "irpos/mavlink/dronecan.hpp"

namespace {

namespace dc = irpos::mavlink::dronecan;

constexpr std::size_t kRecord = 13;

void checkServiceId(std::uint32_t id, const dc::ServiceFrameId& s) {
  if (dc::serviceId(s.priority, s.type_id, s.request, s.destination, s.source) != id) {
    std::abort();
  }
}

void checkTransfer(const dc::Transfer& t, std::uint8_t priority) {
  if (t.payload.size() > 1024 || t.type_id != dc::kTargettedId || t.source_node > 127 ||
      t.transfer_id > 31) {
    std::abort();
  }
  dc::Reassembler again(dc::kTargettedId, dc::kTargettedSignature);
  std::optional<dc::Transfer> out;
  for (const dc::CanFrame& f :
       dc::encodeBroadcast(dc::kTargettedSignature, dc::kTargettedId, priority, t.source_node,
                           t.transfer_id, t.payload)) {
    if (out) std::abort();  // a transfer ends with its last frame, not before
    out = again.feed(f);
  }
  if (!out || out->payload != t.payload || out->source_node != t.source_node ||
      out->transfer_id != t.transfer_id) {
    std::abort();
  }
}

void checkTargetted(const dc::Targetted& m) {
  if (m.buffer.size() > dc::kTargettedMaxBuffer || m.target_node > 127 || m.serial_id < -16 ||
      m.serial_id > 15 || m.options > 15 || m.baudrate > 0xFFFFFFu) {
    std::abort();
  }
  const std::optional<dc::Targetted> again = dc::readTargetted(dc::targettedPayload(m));
  if (!again || again->protocol != m.protocol || again->target_node != m.target_node ||
      again->serial_id != m.serial_id || again->options != m.options ||
      again->baudrate != m.baudrate || again->buffer != m.buffer) {
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dc::Reassembler reassembler(dc::kTargettedId, dc::kTargettedSignature);
  for (std::size_t at = 0; at + kRecord <= size; at += kRecord) {
    const std::uint8_t* r = data + at;
    dc::CanFrame f;
    f.id = (static_cast<std::uint32_t>(r[0]) | static_cast<std::uint32_t>(r[1]) << 8 |
            static_cast<std::uint32_t>(r[2]) << 16 | static_cast<std::uint32_t>(r[3]) << 24) &
           0x1FFFFFFFu;
    f.length = static_cast<std::uint8_t>(1 + r[4] % 8);
    for (std::size_t i = 0; i < 8; ++i) f.data[i] = r[5 + i];
    if (const std::optional<dc::ServiceFrameId> sid = dc::readServiceId(f.id)) {
      checkServiceId(f.id, *sid);
      continue;
    }
    if (const std::optional<dc::Transfer> t = reassembler.feed(f)) {
      checkTransfer(*t, static_cast<std::uint8_t>(f.id >> 24));
      if (const std::optional<dc::Targetted> m = dc::readTargetted(t->payload)) checkTargetted(*m);
    }
  }
  return 0;
}
