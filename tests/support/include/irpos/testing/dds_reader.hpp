// The other side of irpos-service in the DDS and system tests: a plain Fast DDS participant, UDPv4
// on 127.0.0.1 only with unicast discovery to 127.0.0.1 (lo has no multicast here), collecting
// samples, QoS events and the type names of the writers it discovers; and writing what a CAN bridge
// would (advertise()).
#pragma once

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "irpos/dds/participant.hpp"
#include "irpos/dds/qos.hpp"
#include "irpos/dds/topic.hpp"

namespace irpos::testing {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

// A DDS domain of this process alone, so parallel ctest runs never cross-talk.
inline std::uint32_t testDomain() {
  return 1 + static_cast<std::uint32_t>(getpid()) % 200;
}

// Samples (with their arrival time) and QoS events of one reader, guarded for the listener.
template <class Msg>
class Collector : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    Msg msg;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard lock(mutex);
      samples.push_back(msg);
      arrivals.push_back(Clock::now());
      cv_.notify_all();
    }
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    std::lock_guard lock(mutex);
    matched = s.current_count;
    cv_.notify_all();
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    std::lock_guard lock(mutex);
    alive = s.alive_count;
    if (s.alive_count == 0 && s.not_alive_count > 0 && !liveliness_lost_at) {
      liveliness_lost_at = Clock::now();
    }
    cv_.notify_all();
  }
  void on_requested_deadline_missed(fdds::DataReader*,
                                    const fdds::RequestedDeadlineMissedStatus&) override {
    std::lock_guard lock(mutex);
    deadline_missed.push_back(Clock::now());
    cv_.notify_all();
  }
  // Waits at most `timeout` for pred() (called under the lock); true if it held.
  bool waitFor(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex);
    return cv_.wait_for(lock, timeout, pred);
  }
  std::size_t count() {
    std::lock_guard lock(mutex);
    return samples.size();
  }

  std::mutex mutex;
  std::vector<Msg> samples;
  std::vector<Clock::time_point> arrivals;
  int matched = 0;
  int alive = 0;
  std::optional<Clock::time_point> liveliness_lost_at;  // first alive_count -> 0
  std::vector<Clock::time_point> deadline_missed;

 private:
  std::condition_variable cv_;
};

// Records "topic -> type name" of every writer discovered (what a ROS 2 tool would see).
class DiscoveryLog : public fdds::DomainParticipantListener {
 public:
  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    std::lock_guard lock(mutex_);
    types_[info.info.topicName().to_string()] = info.info.typeName().to_string();
  }
  std::map<std::string, std::string> types() {
    std::lock_guard lock(mutex_);
    return types_;
  }

 private:
  std::mutex mutex_;
  std::map<std::string, std::string> types_;
};

class Reader {
 public:
  // Unicast discovery to 127.0.0.1 by default; with `unicast_peer` false no initial peers
  // (for a discovery-server client: ROS_DISCOVERY_SERVER in the environment makes it one).
  explicit Reader(std::uint32_t domain, bool unicast_peer = true) {
    dds::ParticipantConfig c;
    c.domain_id = domain;
    c.name = "irpos_system_test_reader";
    // UDPv4 on 127.0.0.1 only, as the service's loopback profile: a reader on every interface
    // announces only the LAN address, which a participant restricted to lo cannot send to.
    c.udp_only = true;
    c.interface_whitelist = {"127.0.0.1"};
    if (unicast_peer) c.initial_peers = {"127.0.0.1"};
    participant_ = dds::makeParticipant(c, &discovery);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (subscriber_ == nullptr) throw std::runtime_error("cannot create the reader's subscriber");
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // ROS 2 default QoS (reliable, volatile, keep-last 10) unless `qos` says otherwise. Throws if
  // an entity cannot be made. The type is registered once per name.
  void subscribe(fdds::TopicDataType* type, const std::string& topic,
                 fdds::DataReaderListener* listener, const fdds::DataReaderQos& qos = rosQos()) {
    subscribeAs(type, "", topic, listener, qos);
  }
  // The same with the type registered under `type_name` as it is (empty: the type's own ROS 2
  // name): the literal name a third-party ROS 2 program uses, or a wrong one.
  void subscribeAs(fdds::TopicDataType* type, const std::string& type_name,
                   const std::string& topic, fdds::DataReaderListener* listener,
                   const fdds::DataReaderQos& qos = rosQos()) {
    if (subscriber_->create_datareader(&dds::topicOf(*participant_, type, topic, type_name), qos,
                                       listener) == nullptr) {
      throw std::runtime_error("cannot subscribe to " + topic);
    }
  }
  // A writer on `topic` with the ROS 2 default QoS (reliable, volatile, keep-last 10), owned by
  // this participant until removeWriter(). Throws if it cannot be made.
  fdds::DataWriter* advertise(fdds::TopicDataType* type, const std::string& topic) {
    if (publisher_ == nullptr)
      publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    fdds::DataWriter* w = publisher_->create_datawriter(&dds::topicOf(*participant_, type, topic),
                                                        dds::rosDefaultWriterQos(*publisher_));
    if (w == nullptr) throw std::runtime_error("cannot advertise " + topic);
    return w;
  }
  // Deletes a writer of advertise() and its topic: its readers see it unmatched.
  void removeWriter(fdds::DataWriter* writer) {
    fdds::Topic* t = writer->get_topic();
    publisher_->delete_datawriter(writer);
    participant_->delete_topic(t);
  }
  static fdds::DataReaderQos rosQos() {
    fdds::DataReaderQos q;
    dds::applyRosDefaults(q);
    return q;
  }

  DiscoveryLog discovery;  // declared before participant_: outlives it

 private:
  dds::ParticipantPtr participant_;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;  // made by the first advertise()
};

// Nanoseconds of a builtin_interfaces Time (a header stamp).
template <class Time>
std::int64_t stampNs(const Time& t) {
  return static_cast<std::int64_t>(t.sec()) * 1'000'000'000 + t.nanosec();
}

}  // namespace irpos::testing
