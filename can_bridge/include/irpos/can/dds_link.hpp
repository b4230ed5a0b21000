// The DDS side of irpos-can-bridge: one participant reading irpos/fix (requesting the stale
// timeout as deadline and liveliness lease) into a FixSlot, from one trusted writer only, and
// writing irpos/can_status.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "irpos/can/bridge.hpp"
#include "irpos/can/fix_slot.hpp"
#include "irpos/can/trusted_writer.hpp"
#include "irpos/dds/participant.hpp"
#include "irpos/dds/topic.hpp"
#include "irpos/dds/topics.hpp"
#include "irpos_msgs/msg/CanStatusPubSubTypes.h"
#include "irpos_msgs/msg/FixPubSubTypes.h"

namespace irpos::can {

struct DdsLinkConfig {
  // Domain, XML profiles and transports of the bridge's participant (irpos/dds/participant.hpp).
  dds::ParticipantConfig participant = [] {
    dds::ParticipantConfig p;
    p.name = "irpos_can_bridge";  // shown by discovery tools
    return p;
  }();
  std::string ns = "irpos";     // topic namespace
  std::string vehicle;          // vehicle prefix, empty for none
  double fix_deadline_s = 0.1;  // requested deadline on irpos/fix (>= the offered 0.1 s)
  double fix_lease_s = 0.1;     // requested automatic liveliness lease (>= the offered 0.1 s)
};

// What the status topic says besides the counters.
struct CanStatusInfo {
  std::string interface_name;  // CAN interface
  double uptime_s = 0;         // since the bridge started, seconds
  std::int64_t now_ns = 0;     // steady now, for the fix age
};

class DdsLink {
 public:
  // Throws std::invalid_argument (names, domain) or std::runtime_error (DDS entities).
  DdsLink(const DdsLinkConfig& config, FixSlot& slot);
  ~DdsLink();
  DdsLink(const DdsLink&) = delete;
  DdsLink& operator=(const DdsLink&) = delete;

  bool publishStatus(const BridgeCounters& counters, const CanStatusInfo& info);
  // The fix writers: which one is trusted, what was refused (trusted_writer.hpp).
  WriterTrust trust() const;
  const dds::TopicNames& topics() const { return topics_; }

 private:
  class Listener;

  dds::TopicNames topics_;
  std::unique_ptr<Listener> listener_;  // outlives the reader (deleted after participant_)
  dds::ParticipantPtr participant_;     // owns the reader, the writer and their topics
  std::optional<dds::TopicWriter<irpos_msgs::msg::CanStatusPubSubType>> status_writer_;
};

}  // namespace irpos::can
