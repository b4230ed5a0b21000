#include "irpos/dds/foreign_writers.hpp"

#include <spdlog/spdlog.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <sstream>

namespace irpos::dds {

namespace rtps = eprosima::fastrtps::rtps;

ForeignWriterWatch::ForeignWriterWatch(std::set<std::string> own_topics)
    : own_topics_(std::move(own_topics)) {}

void ForeignWriterWatch::on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* p,
                                                rtps::WriterDiscoveryInfo&& info) {
  const std::string topic = info.info.topicName().to_string();
  if (own_topics_.count(topic) == 0) return;
  if (p != nullptr && info.info.guid().guidPrefix == p->guid().guidPrefix) return;  // ours
  std::ostringstream guid;
  guid << info.info.guid();
  std::lock_guard lock(mutex_);
  if (info.status == rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) {
    if (!writers_.emplace(guid.str(), topic).second) return;
    last_ = topic + " " + guid.str();
    spdlog::warn(
        "ANOTHER WRITER of {}: writer {} in another participant. Readers and the CAN bridge see "
        "two sources (a second irpos-service on this domain without --vehicle, or another "
        "program); counted in the status topic (foreign_writers). DDS Security prevents this "
        "(docs/security.md)",
        topic, guid.str());
  } else if (info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
    if (writers_.erase(guid.str()) > 0) {
      spdlog::info("the other writer {} of {} is gone", guid.str(), topic);
    }
  }
}

ForeignWriters ForeignWriterWatch::snapshot() const {
  std::lock_guard lock(mutex_);
  return {static_cast<std::uint32_t>(writers_.size()), last_};
}

}  // namespace irpos::dds
