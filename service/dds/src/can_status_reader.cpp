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
#include "irpos/dds/topics.hpp"
#include "irpos_msgs/msg/CanStatusPubSubTypes.h"

namespace irpos::dds {

namespace fdds = eprosima::fastdds::dds;

std::string CanBridgeStatus::summary() const {
  if (link_state != "up") return link_state;
  switch (bridge_state) {
    case 0:
      return "ok";
    case 1:
      return "invalid";
    default:
      return "stale";
  }
}

class CanStatusReader::Listener final : public fdds::DataReaderListener {
 public:
  explicit Listener(Handler handler) : handler_(std::move(handler)) {}

  void on_data_available(fdds::DataReader* reader) override {
    irpos_msgs::msg::CanStatus m;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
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
      handler_(std::move(s));
    }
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
  fdds::TypeSupport type(new irpos_msgs::msg::CanStatusPubSubType());
  if (type.get_type_name() != kCanStatusTypeName) {
    throw std::runtime_error("DDS type registered as '" + type.get_type_name() + "', expected '" +
                             std::string(kCanStatusTypeName) + "'");
  }
  if (participant_.find_type(type.get_type_name()).empty() &&
      type.register_type(&participant_) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("cannot register DDS type " + type.get_type_name());
  }
  topic_ = participant_.create_topic(topic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic_ == nullptr) throw std::runtime_error("cannot create the DDS topic " + topic);
  subscriber_ = participant_.create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (subscriber_ == nullptr) {
    participant_.delete_topic(topic_);
    throw std::runtime_error("cannot create the DDS subscriber for " + topic);
  }
  // Matches the bridge's writer (reliable, volatile, keep-last 10); only the newest matters.
  if (subscriber_->create_datareader(topic_, rosDefaultReaderQos(*subscriber_, 1),
                                     listener_.get()) == nullptr) {
    participant_.delete_subscriber(subscriber_);
    participant_.delete_topic(topic_);
    throw std::runtime_error("cannot create the DDS reader on " + topic);
  }
}

CanStatusReader::~CanStatusReader() {
  // The reader first (no more listener calls), then what it used; the listener goes last.
  subscriber_->delete_contained_entities();
  participant_.delete_subscriber(subscriber_);
  participant_.delete_topic(topic_);
}

}  // namespace irpos::dds
