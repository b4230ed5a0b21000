// irpos-dds-echo: prints the fixes irpos-service publishes (rt/[vehicle/]irpos/fix), one JSON
// object per line, as a plain Fast DDS participant somewhere else would receive them. For
// checking a deployment from outside (docker/test-container.sh reads a container's fixes on the
// host with it) and for looking at a live service without ROS 2.
// Exit codes: 0 after --count fixes, 1 if they did not all arrive within --timeout, 2 bad
// arguments or a DDS participant that cannot be made.
#include <CLI/CLI.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "irpos/common/dds_domain.hpp"
#include "irpos/dds/participant.hpp"
#include "irpos/dds/topic.hpp"
#include "irpos/dds/topics.hpp"
#include "irpos_msgs/msg/FixPubSubTypes.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
using FixMsg = irpos_msgs::msg::Fix;

constexpr int kExitTimeout = 1;
constexpr int kExitBadArgs = 2;

// What the command line asks for.
struct EchoOptions {
  std::uint32_t domain_id = 0;     // DDS domain, 0..232
  std::string ns = "irpos";        // first topic name component
  std::string vehicle;             // second topic name component; empty: none
  std::size_t count = 0;           // fixes to print before exiting 0; 0: until the timeout
  double timeout_s = 0;            // give up after this many seconds (exit 1); 0: never
  std::string xml_profiles;        // Fast DDS XML profiles file (its default participant profile)
  bool udp_only = false;           // UDPv4 transport only (no shared memory)
  std::vector<std::string> peers;  // unicast discovery peers (IPv4), e.g. 127.0.0.1
};

// One fix as a JSON line: what a reader needs to see that the service works.
nlohmann::json toJson(const FixMsg& m) {
  return {{"sequence", m.frame_sequence()},
          {"stamp_ns", static_cast<std::int64_t>(m.header().stamp().sec()) * 1'000'000'000 +
                           m.header().stamp().nanosec()},
          {"frame_id", m.header().frame_id()},
          {"status", m.status()},
          {"detail", m.detail()},
          {"position_m", {m.position().x(), m.position().y(), m.position().z()}},
          {"orientation_xyzw",
           {m.orientation().x(), m.orientation().y(), m.orientation().z(), m.orientation().w()}},
          {"range_m", m.range_m()},
          {"led_set", m.led_set()},
          {"joint_led_set", m.joint_led_set()},
          {"leds_in_pose", m.leds_in_pose()},
          {"residual_px", m.residual_px()},
          {"total_us", m.total_us()}};
}

// Prints every fix as it arrives and counts them; the main thread waits on the count. Once
// `count` fixes are printed the rest are taken and dropped: `--count 5` prints exactly 5 lines
// even while fixes keep arriving until the participant is gone.
class FixPrinter : public fdds::DataReaderListener {
 public:
  explicit FixPrinter(std::size_t count) : count_(count) {}
  void on_data_available(fdds::DataReader* reader) override {
    FixMsg msg;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard lock(mutex_);
      if (count_ > 0 && received_ >= count_) continue;
      // Any participant on the domain may send any bytes: invalid UTF-8 (in `detail`, or the
      // frame_id) is printed as U+FFFD, never a json::type_error that aborts the monitor.
      std::printf(
          "%s\n",
          toJson(msg).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
      std::fflush(stdout);
      ++received_;
      cv_.notify_all();
    }
  }
  // True once `count` fixes were printed (count 0: never), false when `timeout` (0: none) ran out.
  bool waitFor(std::chrono::duration<double> timeout) {
    std::unique_lock lock(mutex_);
    const auto enough = [&] { return count_ > 0 && received_ >= count_; };
    if (timeout.count() <= 0) {
      cv_.wait(lock, enough);
      return true;
    }
    return cv_.wait_for(lock, timeout, enough);
  }

 private:
  const std::size_t count_;  // fixes to print, 0: all
  std::mutex mutex_;
  std::condition_variable cv_;
  std::size_t received_ = 0;
};

irpos::dds::ParticipantConfig participantConfig(const EchoOptions& o) {
  irpos::dds::ParticipantConfig c;
  c.domain_id = o.domain_id;
  c.name = "irpos_dds_echo";
  c.xml_profiles_file = o.xml_profiles;
  c.udp_only = o.udp_only;
  c.initial_peers = o.peers;
  return c;
}

// The service's fix QoS as far as a reader must match it: reliable, volatile, keep-last 10.
fdds::DataReaderQos fixReaderQos() {
  fdds::DataReaderQos q;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 10;
  return q;
}

int run(const EchoOptions& o) {
  const std::string topic_name = irpos::dds::topicNames(o.ns, o.vehicle).fix;  // may throw
  FixPrinter printer{o.count};  // outlives the participant and so its reader
  irpos::dds::ParticipantPtr participant;
  try {
    participant = irpos::dds::makeParticipant(participantConfig(o));
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "irpos-dds-echo: %s\n", e.what());
    return kExitBadArgs;
  }
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  bool subscribed = subscriber != nullptr;
  try {
    if (subscribed) {
      irpos::dds::makeReader<irpos_msgs::msg::FixPubSubType>(*participant, *subscriber, topic_name,
                                                             fixReaderQos(), &printer);
    }
  } catch (const std::runtime_error&) {
    subscribed = false;
  }
  int rc = kExitBadArgs;
  if (!subscribed) {
    std::fprintf(stderr, "irpos-dds-echo: cannot subscribe to %s\n", topic_name.c_str());
  } else if (printer.waitFor(std::chrono::duration<double>(o.timeout_s))) {
    rc = 0;
  } else {
    std::fprintf(stderr, "irpos-dds-echo: %s: fewer than %zu fixes within %.1f s\n",
                 topic_name.c_str(), o.count, o.timeout_s);
    rc = o.count == 0 ? 0 : kExitTimeout;  // without --count, the timeout is the normal end
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "irpos-dds-echo: prints irpos-service's fixes (rt/[vehicle/]irpos/fix) as JSON "
      "lines"};
  EchoOptions o;
  cli.add_option("-d,--domain-id", o.domain_id, "DDS domain (ROS_DOMAIN_ID)")
      ->check(CLI::Range(0u, irpos::common::kMaxDdsDomainId));
  cli.add_option("--namespace", o.ns, "first topic name component");
  cli.add_option("--vehicle", o.vehicle, "second topic name component (irpos-service --vehicle)");
  cli.add_option("-n,--count", o.count, "exit 0 after this many fixes (0: run until --timeout)");
  cli.add_option("-t,--timeout", o.timeout_s, "seconds; exit 1 if --count fixes did not arrive")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--xml-profiles", o.xml_profiles, "Fast DDS XML profiles file")
      ->check(CLI::ExistingFile);
  cli.add_flag("--udp-only", o.udp_only, "UDPv4 only, no shared memory (across containers)");
  cli.add_option("--peer", o.peers, "unicast discovery peer, IPv4 (repeatable)");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : kExitBadArgs;
  }
  try {
    return run(o);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "irpos-dds-echo: %s\n", e.what());
    return kExitBadArgs;
  }
}
