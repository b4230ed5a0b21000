#include "irpos/can/dds_link.hpp"

#include <spdlog/spdlog.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <stdexcept>

#include "irpos/common/clock.hpp"
#include "irpos/dds/convert.hpp"
#include "irpos/dds/qos.hpp"
#include "irpos/dds/sample_listener.hpp"

namespace irpos::can {

namespace fdds = eprosima::fastdds::dds;

// Runs on Fast DDS's threads: decodes and hands over, nothing else (never waits for CAN).
class DdsLink::Listener : public dds::SampleListener<irpos_msgs::msg::FixPubSubType> {
 public:
  explicit Listener(FixSlot& slot) : slot_(slot) {}

  void onSample(const irpos_msgs::msg::Fix& msg, const fdds::SampleInfo&) override {
    slot_.put(dds::fromFixMsg(msg), common::steadyNowNs());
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

DdsLink::DdsLink(const DdsLinkConfig& config, FixSlot& slot)
    : topics_(dds::topicNames(config.ns, config.vehicle)),
      listener_(std::make_unique<Listener>(slot)),
      participant_(dds::makeParticipant(config.participant)) {
  fdds::Subscriber* sub = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::Publisher* pub = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (!sub || !pub) throw std::runtime_error("cannot create the DDS subscriber and publisher");

  // Best effort, newest sample only: a late fix is worth less than the next one, and a lost
  // one must not hold the next back for a repair. Deadline and liveliness tell when the
  // service stops delivering or dies.
  fdds::DataReaderQos rq = dds::rosDefaultReaderQos(*sub, 1);
  rq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  rq.deadline().period = eprosima::fastrtps::Duration_t(config.fix_deadline_s);
  rq.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  rq.liveliness().lease_duration = eprosima::fastrtps::Duration_t(config.fix_lease_s);
  dds::makeReader<irpos_msgs::msg::FixPubSubType>(*participant_, *sub, topics_.fix, rq,
                                                  listener_.get());
  status_writer_.emplace(*participant_, *pub, topics_.can_status, dds::rosDefaultWriterQos(*pub));
}

DdsLink::~DdsLink() {
  participant_.reset();  // entities first, then the listener they call
}

bool DdsLink::publishStatus(const BridgeCounters& c, const CanStatusInfo& info) {
  irpos_msgs::msg::CanStatus m;
  m.header().stamp(dds::toTime(common::systemNowNs()));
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
  return status_writer_->write(m);
}

}  // namespace irpos::can
