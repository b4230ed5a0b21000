#include "dds_body.hpp"

#include <spdlog/spdlog.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <stdexcept>

#include "irpos/common/clock.hpp"
#include "irpos/dds/qos.hpp"
#include "irpos/dds/sample_listener.hpp"
#include "irpos/dds/topic.hpp"
#include "irpos_msgs/msg/BodyStatePubSubTypes.h"
#include "irpos_msgs/msg/Fix.h"

namespace irpos::mavlink {

namespace fdds = eprosima::fastdds::dds;

BodySample toBodySample(const irpos_msgs::msg::BodyState& m, std::int64_t received_ns) {
  BodySample s;
  s.stamp_ns = static_cast<std::int64_t>(m.header().stamp().sec()) * 1'000'000'000 +
               static_cast<std::int64_t>(m.header().stamp().nanosec());
  s.received_ns = received_ns;
  s.valid = m.status() == irpos_msgs::msg::Fix_Constants::STATUS_OK;
  s.reset_counter = m.reset_counter();
  s.quality = m.quality();
  const auto& p = m.pose().pose();
  s.position_enu = {p.position().x(), p.position().y(), p.position().z()};
  s.world_from_body = Eigen::Quaterniond(p.orientation().w(), p.orientation().x(),
                                         p.orientation().y(), p.orientation().z());
  if (!(s.world_from_body.norm() > 0.5)) s.valid = false;  // not a rotation: not usable
  s.pose_covariance = m.pose().covariance();
  s.velocity_enu = {m.velocity().x(), m.velocity().y(), m.velocity().z()};
  s.velocity_covariance = m.velocity_covariance();
  s.velocity_valid = m.velocity_valid();
  return s;
}

// Runs on Fast DDS's threads: converts and hands over, nothing else.
class DdsBodyReader::Listener : public dds::SampleListener<irpos_msgs::msg::BodyStatePubSubType> {
 public:
  explicit Listener(BodySlot& slot) : slot_(slot) {}

  void onSample(const irpos_msgs::msg::BodyState& msg, const fdds::SampleInfo&) override {
    slot_.put(toBodySample(msg, common::steadyNowNs()));
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    if (s.current_count_change < 0) slot_.publisherLost();
    spdlog::info("body estimate publishers matched: {}", s.current_count);
  }

 private:
  BodySlot& slot_;
};

DdsBodyReader::DdsBodyReader(const dds::ParticipantConfig& participant, const std::string& topic,
                             BodySlot& slot)
    : listener_(std::make_unique<Listener>(slot)), participant_(dds::makeParticipant(participant)) {
  fdds::Subscriber* sub = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!sub) throw std::runtime_error("cannot create the DDS subscriber");
  // Best effort, newest sample only: a late estimate is worth less than the next one.
  fdds::DataReaderQos rq = dds::rosDefaultReaderQos(*sub, 1);
  rq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  dds::makeReader<irpos_msgs::msg::BodyStatePubSubType>(*participant_, *sub, topic, rq,
                                                        listener_.get());
}

DdsBodyReader::~DdsBodyReader() {
  participant_.reset();  // entities first, then the listener they call
}

}  // namespace irpos::mavlink
