#include "irpos/dds/publisher.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <stdexcept>

#include "irpos/common/clock.hpp"
#include "irpos/dds/qos.hpp"

namespace irpos::dds {

namespace fdds = eprosima::fastdds::dds;

ServicePublisher::ServicePublisher(const PublisherConfig& config)
    : config_(config),
      topics_(topicNames(config.ns, config.vehicle)),
      foreign_writers_({topics_.fix, topics_.pose, topics_.pose_cov, topics_.status, topics_.body,
                        topics_.odom, topics_.site}),
      body_frames_{config.frame_id, config.body.body_frame_id},
      px4_topic_(px4VisualOdometryTopic(config.body.px4_ns)) {
  checkDomainId(config.participant.domain_id);
  if (config.fix_deadline_s < 0 || !(config.fix_liveliness_lease_s > 0)) {
    throw std::invalid_argument("fix deadline must be >= 0 s and liveliness lease > 0 s");
  }
  participant_ = makeParticipant(config.participant, &foreign_writers_);
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (publisher_ == nullptr) throw std::runtime_error("cannot create DDS publisher");

  const fdds::DataWriterQos ros = rosDefaultWriterQos(*publisher_);
  fdds::DataWriterQos fix_qos = ros;
  if (config.fix_deadline_s > 0) fix_qos.deadline().period = qosDuration(config.fix_deadline_s);
  fix_qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  fix_qos.liveliness().lease_duration = qosDuration(config.fix_liveliness_lease_s);
  // Asserted at half the lease so one late announcement does not lose liveliness.
  fix_qos.liveliness().announcement_period = qosDuration(config.fix_liveliness_lease_s / 2);

  fix_writer_.emplace(*participant_, *publisher_, topics_.fix, fix_qos);
  pose_writer_.emplace(*participant_, *publisher_, topics_.pose, ros);
  pose_cov_writer_.emplace(*participant_, *publisher_, topics_.pose_cov, ros);
  status_writer_.emplace(*participant_, *publisher_, topics_.status, ros);
  site_writer_.emplace(*participant_, *publisher_, topics_.site, latchedWriterQos(*publisher_));
  body_writer_.emplace(*participant_, *publisher_, topics_.body, ros);
  if (config.body.odom) odom_writer_.emplace(*participant_, *publisher_, topics_.odom, ros);
  if (config.body.tf) tf_writer_.emplace(*participant_, *publisher_, std::string(kTfTopic), ros);
  // Reliable matches PX4's reader whether it asks for reliable or best effort.
  if (config.body.px4) px4_writer_.emplace(*participant_, *publisher_, px4_topic_, ros);
}

ServicePublisher::~ServicePublisher() = default;

bool ServicePublisher::publish(const vision::Fix& fix, std::int64_t stamp_ns) {
  const builtin_interfaces::msg::Time stamp = toTime(stamp_ns);
  bool ok = fix_writer_->write(toFixMsg(fix, config_.frame_id, stamp));
  if (fix.valid()) {
    ok = pose_writer_->write(toPoseStamped(fix, config_.frame_id, stamp)) && ok;
    ok = pose_cov_writer_->write(toPoseWithCovarianceStamped(fix, config_.frame_id, stamp)) && ok;
  }
  return ok;
}

bool ServicePublisher::publish(const vision::Fix& fix) {
  return publish(fix, common::systemNowNs());
}

bool ServicePublisher::publishBody(const body::BodyEstimate& e, std::int64_t stamp_ns) {
  const builtin_interfaces::msg::Time stamp = toTime(stamp_ns);
  bool ok = body_writer_->write(toBodyStateMsg(e, body_frames_, stamp));
  if (!e.valid()) return ok;
  if (odom_writer_) ok = odom_writer_->write(toOdometryMsg(e, body_frames_, stamp)) && ok;
  if (tf_writer_) ok = tf_writer_->write(toTfMessage(e, body_frames_, stamp)) && ok;
  if (px4_writer_) {
    const auto us = [](std::int64_t ns) {
      return ns > 0 ? static_cast<std::uint64_t>(ns / 1000) : 0u;
    };
    ok = px4_writer_->write(toVehicleOdometryMsg(e, config_.body.px4_frame,
                                                 us(common::systemNowNs()), us(stamp_ns))) &&
         ok;
  }
  return ok;
}

bool ServicePublisher::publishStatus(const ServiceStatus& status) {
  irpos_msgs::msg::Status m = toStatusMsg(status, "", toTime(common::systemNowNs()));
  const ForeignWriters foreign = foreign_writers_.snapshot();
  m.foreign_writers(foreign.count);
  m.foreign_writer(foreign.last);
  return status_writer_->write(m);
}

bool ServicePublisher::publishSite(const vision::SiteMap& site) {
  return site_writer_->write(toSiteMapMsg(site, config_.frame_id, toTime(common::systemNowNs())));
}

ServicePublisher::Subscriptions ServicePublisher::subscriptions() const {
  const auto matched = [](const auto& w) { return w ? w->matched() : 0; };
  return {fix_writer_->matched(),    pose_writer_->matched(), pose_cov_writer_->matched(),
          status_writer_->matched(), body_writer_->matched(), matched(odom_writer_),
          matched(tf_writer_),       matched(px4_writer_),    site_writer_->matched()};
}

}  // namespace irpos::dds
