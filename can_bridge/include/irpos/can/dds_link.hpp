// The DDS side of irpos-can-bridge: one participant reading irpos/fix (requesting the stale
// timeout as deadline and liveliness lease) into a FixSlot, and writing irpos/can_status.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "irpos/can/bridge.hpp"
#include "irpos/can/fix_slot.hpp"
#include "irpos/dds/topics.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DataWriter;
}  // namespace eprosima::fastdds::dds

namespace irpos::can {

struct DdsLinkConfig {
  std::uint32_t domain_id = 0;  // DDS domain, 0..232
  std::string ns = "irpos";     // topic namespace
  std::string vehicle;          // vehicle prefix, empty for none
  bool udp_only = false;        // UDPv4 only, no shared memory
  std::string xml_profiles;     // Fast DDS XML profiles file, empty for none
  double fix_deadline_s = 0.1;  // requested deadline on irpos/fix (>= the offered 0.1 s)
  double fix_lease_s = 0.1;     // requested automatic liveliness lease (>= the offered 0.1 s)
  std::string participant_name = "irpos_can_bridge";  // shown by discovery tools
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
  const dds::TopicNames& topics() const { return topics_; }

 private:
  class Listener;
  struct ParticipantDeleter {
    void operator()(eprosima::fastdds::dds::DomainParticipant* p) const;
  };

  dds::TopicNames topics_;
  std::unique_ptr<Listener> listener_;  // outlives the reader (deleted after participant_)
  std::unique_ptr<eprosima::fastdds::dds::DomainParticipant, ParticipantDeleter> participant_;
  eprosima::fastdds::dds::DataWriter* status_writer_ = nullptr;  // owned by participant_
};

// Steady clock now, nanoseconds (the bridge's clock).
std::int64_t steadyNowNs();

}  // namespace irpos::can
