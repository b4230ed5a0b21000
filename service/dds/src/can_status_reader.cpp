#include "irpos/dds/can_status_reader.hpp"

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "irpos/dds/sample_listener.hpp"
#include "irpos/dds/topic.hpp"
#include "irpos/dds/topics.hpp"
#include "irpos_msgs/msg/CanStatusPubSubTypes.h"

namespace irpos::dds {

namespace fdds = eprosima::fastdds::dds;

std::string CanBridgeStatus::summary() const {
  if (link_state != "up") return link_state;
  namespace state = irpos_msgs::msg::CanStatus_Constants;
  switch (bridge_state) {
    case state::BRIDGE_OK:
      return "ok";
    case state::BRIDGE_INVALID:
      return "invalid";
    default:
      return "stale";
  }
}

class CanStatusReader::Listener final
    : public SampleListener<irpos_msgs::msg::CanStatusPubSubType> {
 public:
  explicit Listener(Handler handler) : handler_(std::move(handler)) {}

  void onSample(const irpos_msgs::msg::CanStatus& m, const fdds::SampleInfo&) override {
    CanBridgeStatus s;
    s.interface_name = m.interface_name();
    s.link_state = m.link_state();
    s.bridge_state = m.bridge_state();
    s.publisher_alive = m.publisher_alive();
    s.fix_age_s = m.fix_age_s();
    s.fixes_sent = m.fixes_sent();
    s.fixes_dropped = m.fixes_dropped();
    s.fixes_received = m.fixes_received();
    s.fixes_skipped = m.fixes_skipped();
    s.errors = m.write_errors() + m.error_frames();
    s.reconnects = m.reconnects();
    s.last_error = m.last_error();
    s.fixes_refused = m.fixes_refused();
    s.foreign_writers = m.foreign_writers();
    s.fix_writer_state = m.fix_writer_state();
    handler_(std::move(s));
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
    // The bridge stopped (or its participant's lease ran out): no stale panel.
    if (status.current_count == 0) handler_(std::nullopt);
  }

 private:
  Handler handler_;
};

CanStatusReader::CanStatusReader(fdds::DomainParticipant& participant, const std::string& topic,
                                 Handler handler)
    : listener_(std::make_unique<Listener>(std::move(handler))),
      // Matches the bridge's writer (reliable, volatile, keep-last 10); only the newest matters.
      subscription_(participant, new irpos_msgs::msg::CanStatusPubSubType(), topic, 1,
                    Delivery::kReliable, listener_.get()) {}

CanStatusReader::~CanStatusReader() = default;

}  // namespace irpos::dds
