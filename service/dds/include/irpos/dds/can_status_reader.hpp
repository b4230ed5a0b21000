// CanStatusReader: irpos-can-bridge's health (irpos/can_status, 1 Hz) read on the service's own
// participant, for the dashboard's CAN panel. The service works the same without a bridge.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "irpos/dds/topic.hpp"

namespace irpos::dds {

// What the service takes from one irpos_msgs/CanStatus sample (idl/irpos_msgs/msg/CanStatus.idl
// has the meaning of every field).
struct CanBridgeStatus {
  std::string interface_name;         // CAN interface, e.g. "can0"
  std::string link_state;             // "up", "down" or "no_af_can"
  std::uint8_t bridge_state = 2;      // CanStatus BRIDGE_OK 0, BRIDGE_INVALID 1, BRIDGE_STALE 2
  bool publisher_alive = false;       // the fix writer's liveliness, as the bridge sees it
  double fix_age_s = -1;              // time since the bridge's last fix, seconds (-1: none)
  std::uint64_t fixes_sent = 0;       // fixes written to the bus
  std::uint64_t fixes_dropped = 0;    // fixes dropped on a full TX queue
  std::uint64_t fixes_received = 0;   // fixes taken from DDS
  std::uint64_t fixes_skipped = 0;    // fixes replaced by a newer one before sending
  std::uint64_t errors = 0;           // write errors + CAN error frames
  std::uint64_t reconnects = 0;       // CAN socket reopenings
  std::string last_error;             // empty if none
  std::uint64_t fixes_refused = 0;    // samples of fix writers other than the trusted one
  std::uint32_t foreign_writers = 0;  // other fix writers matched now
  std::string fix_writer_state;       // "none", "trusted", "conflict" ("" from an older bridge)

  // "ok", "invalid", "stale" (the CAN status frames' state) while the link is up, else the link
  // state ("down", "no_af_can").
  std::string summary() const;
};

class CanStatusReader {
 public:
  // Each sample, or nullopt once no bridge's status writer is matched any more; called on a
  // Fast DDS thread, so it must not block.
  using Handler = std::function<void(std::optional<CanBridgeStatus>)>;

  // Subscribes to `topic` (TopicNames::can_status) on `participant`, which must outlive this.
  // Throws std::runtime_error naming what could not be made.
  CanStatusReader(eprosima::fastdds::dds::DomainParticipant& participant, const std::string& topic,
                  Handler handler);
  ~CanStatusReader();
  CanStatusReader(const CanStatusReader&) = delete;
  CanStatusReader& operator=(const CanStatusReader&) = delete;

 private:
  class Listener;
  std::unique_ptr<Listener> listener_;  // outlives subscription_'s reader (declared first)
  Subscription subscription_;
};

}  // namespace irpos::dds
