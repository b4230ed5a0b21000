#include "irpos/can/dds_link.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <sstream>
#include <stdexcept>

#include "irpos/common/clock.hpp"
#include "irpos/dds/convert.hpp"
#include "irpos/dds/qos.hpp"
#include "irpos/dds/sample_listener.hpp"

namespace irpos::can {

namespace fdds = eprosima::fastdds::dds;

namespace {

// A writer's GUID as Fast DDS prints it, from a publication handle.
std::string writerName(const fdds::InstanceHandle_t& handle) {
  eprosima::fastrtps::rtps::GUID_t guid;
  eprosima::fastrtps::rtps::iHandle2GUID(guid, handle);
  std::ostringstream s;
  s << guid;
  return s.str();
}

}  // namespace

// Runs on Fast DDS's threads: decodes and hands over, nothing else (never waits for CAN).
// Only the trusted writer's samples reach the slot (trusted_writer.hpp).
class DdsLink::Listener : public dds::SampleListener<irpos_msgs::msg::FixPubSubType> {
 public:
  Listener(FixSlot& slot, std::string topic, double lease_s)
      : slot_(slot),
        topic_(std::move(topic)),
        trust_(std::chrono::duration_cast<std::chrono::nanoseconds>(
            std::chrono::duration<double>(lease_s))) {}

  void onSample(const irpos_msgs::msg::Fix& msg, const fdds::SampleInfo& info) override {
    const std::string writer = writerName(info.publication_handle);
    TrustedWriter::Event event = TrustedWriter::Event::None;
    const bool accepted = trust_.accept(writer, common::steadyNowNs(), event);
    report(writer, event);
    if (event != TrustedWriter::Event::None) updateForeign();
    if (!accepted) return;
    slot_.put(dds::fromFixMsg(msg), common::steadyNowNs());
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    // Only the trusted writer's liveliness counts: a live intruder must not hide a dead service.
    const std::string writer = writerName(s.last_publication_handle);
    // Every event is logged: they are rare, and the handle is not always the writer that changed
    // (trusted_writer.hpp), which only these lines show.
    spdlog::info("fix writer liveliness: {} alive {} ({:+}), not alive {} ({:+})", writer,
                 s.alive_count, s.alive_count_change, s.not_alive_count, s.not_alive_count_change);
    if (s.alive_count_change > 0) {
      report(writer, trust_.matched(writer, common::steadyNowNs()));  // before its match
      updateForeign();
      return;  // alive again counts only at the writer's own next sample
    }
    if (writer != trust_.snapshot().trusted) return;
    trust_.livelinessLost(writer, common::steadyNowNs());
    slot_.setPublisherAlive(false);
    if (s.not_alive_count_change > 0) {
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
    const std::string writer = writerName(s.last_publication_handle);
    if (s.current_count_change > 0) {
      report(writer, trust_.matched(writer, common::steadyNowNs()));
    } else if (s.current_count_change < 0 && trust_.unmatched(writer, common::steadyNowNs())) {
      spdlog::warn("trusted {} writer {} is gone; the next writer that matches is trusted", topic_,
                   writer);
      slot_.setPublisherAlive(false);
      slot_.publisherLost();
    }
    updateForeign();
    spdlog::info("fix publishers matched: {}", s.current_count);
  }

  WriterTrust trust() const { return trust_.snapshot(); }

 private:
  // The CAN status frame's WriterConflict follows the writers matched now.
  void updateForeign() { slot_.setForeignWriters(trust_.snapshot().foreign_writers); }

  // One log line per writer: when it is trusted, and when another one is first seen.
  void report(const std::string& writer, TrustedWriter::Event event) {
    if (event == TrustedWriter::Event::Locked) {
      spdlog::info("trusting {} writer {} (the first one matched)", topic_, writer);
    } else if (event == TrustedWriter::Event::Foreign) {
      spdlog::error(
          "REFUSING {} from writer {}: the bridge forwards only writer {} to CAN. Another "
          "program (or a second irpos-service on this domain) publishes the fix; counted in "
          "can_status fixes_refused. DDS Security prevents this (docs/security.md)",
          topic_, writer, trust_.snapshot().trusted);
    }
  }

  FixSlot& slot_;
  std::string topic_;
  TrustedWriter trust_;
};

DdsLink::DdsLink(const DdsLinkConfig& config, FixSlot& slot)
    : topics_(dds::topicNames(config.ns, config.vehicle)),
      listener_(std::make_unique<Listener>(slot, topics_.fix, config.fix_lease_s)),
      participant_(dds::makeParticipant(config.participant)) {
  fdds::Subscriber* sub = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::Publisher* pub = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (!sub || !pub) throw std::runtime_error("cannot create the DDS subscriber and publisher");

  // Best effort, newest sample only: a late fix is worth less than the next one, and a lost
  // one must not hold the next back for a repair. Deadline and liveliness tell when the
  // service stops delivering or dies.
  fdds::DataReaderQos rq = dds::rosDefaultReaderQos(*sub, 1);
  rq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  rq.deadline().period = irpos::dds::qosDuration(config.fix_deadline_s);
  rq.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  rq.liveliness().lease_duration = irpos::dds::qosDuration(config.fix_lease_s);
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
  const WriterTrust t = listener_->trust();
  m.fixes_refused(t.refused_samples);
  m.foreign_writers(t.foreign_writers);
  m.fix_writer_state(t.state());
  m.trusted_writer(t.trusted);
  return status_writer_->write(m);
}

WriterTrust DdsLink::trust() const {
  return listener_->trust();
}

}  // namespace irpos::can
