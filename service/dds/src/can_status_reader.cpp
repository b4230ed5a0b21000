#include "irpos/dds/can_status_reader.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <stdexcept>

#include "irpos/dds/qos.hpp"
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
    : participant_(participant), listener_(std::make_unique<Listener>(std::move(handler))) {
  subscriber_ = participant_.create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (subscriber_ == nullptr) {
    throw std::runtime_error("cannot create the DDS subscriber for " + topic);
  }
  try {
    // Matches the bridge's writer (reliable, volatile, keep-last 10); only the newest matters.
    makeReader<irpos_msgs::msg::CanStatusPubSubType>(
        participant_, *subscriber_, topic, rosDefaultReaderQos(*subscriber_, 1), listener_.get());
    topic_ = dynamic_cast<fdds::Topic*>(participant_.lookup_topicdescription(topic));
  } catch (...) {
    participant_.delete_subscriber(subscriber_);
    throw;
  }
}

CanStatusReader::~CanStatusReader() {
  // The reader first (no more listener calls), then what it used; the listener goes last.
  subscriber_->delete_contained_entities();
  participant_.delete_subscriber(subscriber_);
  // Refused (and left to the participant) while another reader or writer of ours uses it.
  if (topic_ != nullptr) participant_.delete_topic(topic_);
}

}  // namespace irpos::dds
