// The DDS side of irpos-mavlink: one participant reading irpos_msgs/BodyState from
// rt/[vehicle/]<ns>/body into a BodySlot (best effort, newest only). Staleness is the link's own
// timeout, so no deadline or liveliness is requested (a writer offering none still matches); a
// writer that goes away (unmatched) is reported to the slot at once.
#pragma once

#include <memory>
#include <string>

#include "irpos/dds/participant.hpp"
#include "irpos/mavlink/body_slot.hpp"
#include "irpos_msgs/msg/BodyState.h"

namespace irpos::mavlink {

// A BodyState as the link takes it; `received_ns` is the steady time of the take.
BodySample toBodySample(const irpos_msgs::msg::BodyState& msg, std::int64_t received_ns);

class DdsBodyReader {
 public:
  // Throws std::invalid_argument (domain) or std::runtime_error (DDS entities).
  DdsBodyReader(const dds::ParticipantConfig& participant, const std::string& topic,
                BodySlot& slot);
  ~DdsBodyReader();
  DdsBodyReader(const DdsBodyReader&) = delete;
  DdsBodyReader& operator=(const DdsBodyReader&) = delete;

 private:
  class Listener;
  std::unique_ptr<Listener> listener_;  // outlives the reader (deleted after participant_)
  dds::ParticipantPtr participant_;
};

}  // namespace irpos::mavlink
