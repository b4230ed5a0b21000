#include "irpos/can/dds_link.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <stdexcept>

#include "irpos/dds/convert.hpp"
#include "irpos/dds/publisher.hpp"
#include "irpos/dds/qos.hpp"
#include "irpos_msgs/msg/CanStatusPubSubTypes.h"
#include "irpos_msgs/msg/FixPubSubTypes.h"

namespace irpos::can {

namespace fdds = eprosima::fastdds::dds;

std::int64_t steadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Runs on Fast DDS's threads: decodes and hands over, nothing else (never waits for CAN).
class DdsLink::Listener : public fdds::DataReaderListener {
 public:
  explicit Listener(FixSlot& slot) : slot_(slot) {}

  void on_data_available(fdds::DataReader* reader) override {
    irpos_msgs::msg::Fix msg;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) slot_.put(dds::fromFixMsg(msg), steadyNowNs());
    }
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    slot_.setPublisherAlive(s.alive_count > 0);
    if (s.alive_count == 0 && s.not_alive_count_change > 0) {
      spdlog::warn("fix publisher lost its DDS liveliness");
      slot_.publisherLost();
    }
  }
  void on_requested_deadline_missed(fdds::DataReader*,
                                    const fdds::RequestedDeadlineMissedStatus&) override {
    slot_.publisherLost();
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    spdlog::info("fix publishers matched: {}", s.current_count);
  }

 private:
  FixSlot& slot_;
};

void DdsLink::ParticipantDeleter::operator()(fdds::DomainParticipant* p) const {
  p->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
}

DdsLink::DdsLink(const DdsLinkConfig& config, FixSlot& slot)
    : topics_(dds::topicNames(config.ns, config.vehicle)),
      listener_(std::make_unique<Listener>(slot)) {
  auto& factory = *fdds::DomainParticipantFactory::get_instance();
  if (config.domain_id > 232) {
    throw std::invalid_argument("DDS domain id " + std::to_string(config.domain_id) +
                                " out of range 0..232");
  }
  if (!config.xml_profiles.empty() &&
      factory.load_XML_profiles_file(config.xml_profiles) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("cannot load Fast DDS XML profiles '" + config.xml_profiles + "'");
  }
  fdds::DomainParticipantQos pqos = factory.get_default_participant_qos();
  pqos.name(config.participant_name);
  if (config.udp_only) {
    pqos.transport().use_builtin_transports = false;
    pqos.transport().user_transports.clear();
    pqos.transport().user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  }
  participant_.reset(factory.create_participant(config.domain_id, pqos));
  if (!participant_) {
    throw std::runtime_error("cannot create DDS participant in domain " +
                             std::to_string(config.domain_id));
  }
  fdds::TypeSupport fix_type(new irpos_msgs::msg::FixPubSubType());
  fdds::TypeSupport status_type(new irpos_msgs::msg::CanStatusPubSubType());
  if (fix_type.register_type(participant_.get()) != ReturnCode_t::RETCODE_OK ||
      status_type.register_type(participant_.get()) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("cannot register the DDS types");
  }
  fdds::Topic* fix_topic =
      participant_->create_topic(topics_.fix, fix_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Topic* status_topic = participant_->create_topic(
      topics_.can_status, status_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Subscriber* sub = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::Publisher* pub = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (!fix_topic || !status_topic || !sub || !pub) {
    throw std::runtime_error("cannot create the DDS topics");
  }

  // Best effort, newest sample only: a late fix is worth less than the next one, and a lost
  // one must not hold the next back for a repair. Deadline and liveliness tell when the
  // service stops delivering or dies.
  fdds::DataReaderQos rq = dds::rosDefaultReaderQos(*sub, 1);
  rq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  rq.deadline().period = eprosima::fastrtps::Duration_t(config.fix_deadline_s);
  rq.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  rq.liveliness().lease_duration = eprosima::fastrtps::Duration_t(config.fix_lease_s);
  if (sub->create_datareader(fix_topic, rq, listener_.get()) == nullptr) {
    throw std::runtime_error("cannot create the DDS reader on " + topics_.fix);
  }

  status_writer_ = pub->create_datawriter(status_topic, dds::rosDefaultWriterQos(*pub));
  if (status_writer_ == nullptr) {
    throw std::runtime_error("cannot create the DDS writer on " + topics_.can_status);
  }
}

DdsLink::~DdsLink() {
  participant_.reset();  // entities first, then the listener they call
}

bool DdsLink::publishStatus(const BridgeCounters& c, const CanStatusInfo& info) {
  irpos_msgs::msg::CanStatus m;
  m.header().stamp(dds::toTime(dds::systemNowNs()));
  m.interface_name(info.interface_name);
  m.link_state(c.fatal ? "no_af_can" : c.link_up ? "up" : "down");
  m.bridge_state(static_cast<std::uint8_t>(c.state));
  m.publisher_alive(c.publisher_alive);
  m.fix_age_s(c.have_fix ? static_cast<double>(info.now_ns - c.last_fix_ns) * 1e-9 : -1.0);
  m.fixes_received(c.fixes_received);
  m.fixes_sent(c.fixes_sent);
  m.fixes_skipped(c.fixes_skipped);
  m.fixes_dropped(c.fixes_dropped);
  m.frames_sent(c.frames_sent);
  m.status_frames_sent(c.status_frames_sent);
  m.tx_queue_full(c.tx_queue_full);
  m.write_errors(c.write_errors);
  m.error_frames(c.error_frames);
  m.bus_off(c.bus_off);
  m.controller_errors(c.controller_errors);
  m.reconnects(c.reconnects);
  m.last_error(c.last_error);
  m.uptime_s(info.uptime_s);
  return status_writer_->write(&m);
}

}  // namespace irpos::can
