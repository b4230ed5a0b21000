// Another writer of the service's own topics (issue #12): a second irpos-service on the domain
// without --vehicle, or any program publishing rt/irpos/fix, makes readers and the CAN bridge
// see two interleaved sources. The service's participant listener watches discovery for
// writers of its topics in other participants, logs each once (warning) and counts them for
// the status topic.
#pragma once

#include <cstdint>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <map>
#include <mutex>
#include <set>
#include <string>

namespace irpos::dds {

struct ForeignWriters {
  std::uint32_t count = 0;  // writers of our topics in other participants, now
  std::string last;         // the last one seen: "<topic> <writer GUID>", empty if none ever
};

class ForeignWriterWatch : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  explicit ForeignWriterWatch(std::set<std::string> own_topics);

  // Fast DDS's discovery thread: a writer appeared, changed or went away.
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

  ForeignWriters snapshot() const;

 private:
  const std::set<std::string> own_topics_;
  mutable std::mutex mutex_;
  std::map<std::string, std::string> writers_;  // GUID -> topic, matched now
  std::string last_;
};

}  // namespace irpos::dds
