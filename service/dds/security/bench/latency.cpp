// irpos-dds-security-bench: writer -> reader latency of irpos_msgs/Fix with DDS Security on and
// off, in one run: two writer/reader pairs in two DDS domains, one secured (the v1 service's and
// a reader's enclaves of a fresh irpos-keystore keystore), one not, written alternately at the
// same rate so the same scheduler moments hit both. UDPv4 on loopback, intra-process delivery
// off (every sample crosses the kernel), reliable keep-last 10 (ROS 2 default). Latency: the
// write's steady-clock stamp (in source_stamp_ns) to the reader's listener. One JSON line.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "irpos/dds/qos.hpp"
#include "irpos/dds/security.hpp"
#include "irpos_msgs/msg/FixPubSubTypes.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
namespace sec = irpos::dds::security;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

// Latencies (µs) of the samples one reader received.
class LatencyListener : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    irpos_msgs::msg::Fix m;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const double us = static_cast<double>(nowNs() - m.source_stamp_ns()) / 1e3;
      std::lock_guard lock(mutex);
      latencies_us.push_back(us);
    }
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    matched = s.current_count;
  }
  std::mutex mutex;
  std::vector<double> latencies_us;  // arrival order
  std::atomic<int> matched{0};
};

// One participant (UDPv4 only, unicast discovery to 127.0.0.1) with a fix writer or reader.
class Endpoint {
 public:
  Endpoint(std::uint32_t domain, const std::vector<sec::Property>& props, const std::string& topic,
           LatencyListener* listener) {
    fdds::DomainParticipantQos q;
    q.transport().use_builtin_transports = false;
    q.transport().user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
    eprosima::fastrtps::rtps::Locator_t peer;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, "127.0.0.1");
    q.wire_protocol().builtin.initialPeersList.push_back(peer);
    sec::applyPlan(sec::Plan{props, "", ""}, q);
    p_ = fdds::DomainParticipantFactory::get_instance()->create_participant(domain, q);
    if (p_ == nullptr) throw std::runtime_error("cannot create a participant");
    fdds::TypeSupport type(new irpos_msgs::msg::FixPubSubType());
    type.register_type(p_);
    fdds::Topic* t = p_->create_topic(topic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (listener != nullptr) {
      fdds::Subscriber* s = p_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
      if (!s->create_datareader(t, irpos::dds::rosDefaultReaderQos(*s), listener)) {
        throw std::runtime_error("cannot create the reader");
      }
    } else {
      fdds::Publisher* pub = p_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
      writer = pub->create_datawriter(t, irpos::dds::rosDefaultWriterQos(*pub));
      if (writer == nullptr) throw std::runtime_error("cannot create the writer");
    }
  }
  ~Endpoint() {
    p_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(p_);
  }
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;
  fdds::DataWriter* writer = nullptr;  // set for a writer endpoint

 private:
  fdds::DomainParticipant* p_ = nullptr;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

std::string statsJson(LatencyListener& l, std::size_t skip) {
  std::vector<double> v;
  {
    std::lock_guard lock(l.mutex);
    v.assign(
        l.latencies_us.begin() + static_cast<std::ptrdiff_t>(std::min(skip, l.latencies_us.size())),
        l.latencies_us.end());
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, R"({"samples":%zu,"p50_us":%.1f,"p99_us":%.1f,"max_us":%.1f})",
                v.size(), percentile(v, 0.5), percentile(v, 0.99), percentile(v, 1.0));
  return buf;
}

// The validated properties of `enclave` in `keystore`; throws with the validator's message.
std::vector<sec::Property> enclaveProperties(const fs::path& keystore, const std::string& enclave) {
  sec::Settings s;
  s.enable = true;
  s.strategy = sec::Strategy::Enforce;
  s.keystore = keystore.string();
  const auto r = sec::planSecurity(
      s, [](const char*) { return std::nullopt; }, enclave);
  if (!r.plan) throw std::runtime_error(r.error);
  return r.plan->properties;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Writer -> reader latency of irpos/fix with DDS Security on and off, one run"};
  int samples = 3000;
  double rate_hz = 100;
  std::string keystore;
  std::string tool = IRPOS_KEYSTORE_TOOL;
  cli.add_option("--samples", samples, "samples per mode (after 100 warm-up ones)")
      ->check(CLI::Range(10, 1'000'000));
  cli.add_option("--rate", rate_hz, "writes per second per mode")->check(CLI::Range(1.0, 5000.0));
  cli.add_option("--keystore", keystore,
                 "keystore with /irpos/v1/service and /irpos/dashboard (default: a fresh one)");
  cli.add_option("--keystore-tool", tool, "irpos-keystore, to make the fresh keystore");
  CLI11_PARSE(cli, argc, argv);

  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);

  fs::path temp;
  try {
    if (keystore.empty()) {
      temp = fs::temp_directory_path() / ("irpos_security_bench_" + std::to_string(getpid()));
      keystore = (temp / "ks").string();
      for (const std::string& args :
           {"create-keystore " + keystore,
            "create-enclave " + keystore + " /irpos/v1/service --role service --vehicle v1",
            "create-enclave " + keystore + " /irpos/dashboard --role reader"}) {
        if (std::system((tool + " " + args + " >/dev/null").c_str()) != 0) {
          throw std::runtime_error("irpos-keystore " + args + " failed");
        }
      }
    }
    const auto writer_props = enclaveProperties(keystore, "/irpos/v1/service");
    const auto reader_props = enclaveProperties(keystore, "/irpos/dashboard");
    const std::uint32_t domain = 1 + static_cast<std::uint32_t>(getpid()) % 100;
    const std::string topic = "rt/v1/irpos/fix";
    LatencyListener secured, plain;
    Endpoint secured_reader(domain, reader_props, topic, &secured);
    Endpoint secured_writer(domain, writer_props, topic, nullptr);
    Endpoint plain_reader(domain + 100, {}, topic, &plain);
    Endpoint plain_writer(domain + 100, {}, topic, nullptr);
    const auto deadline = Clock::now() + std::chrono::seconds(30);
    while ((secured.matched == 0 || plain.matched == 0) && Clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (secured.matched == 0 || plain.matched == 0) throw std::runtime_error("no match in 30 s");

    constexpr int kWarmUp = 100;
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate_hz));
    auto next = Clock::now();
    irpos_msgs::msg::Fix m;
    m.header().frame_id("world");
    for (int i = 0; i < samples + kWarmUp; ++i) {
      // Alternate which mode goes first, so neither always gets the fresher cache.
      fdds::DataWriter* order[2] = {secured_writer.writer, plain_writer.writer};
      if (i % 2 != 0) std::swap(order[0], order[1]);
      for (fdds::DataWriter* w : order) {
        m.frame_sequence(static_cast<std::uint64_t>(i));
        m.source_stamp_ns(nowNs());
        w->write(&m);
      }
      next += period;
      std::this_thread::sleep_until(next);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the last ones arrive
    std::printf("{\"rate_hz\":%.0f,\"transport\":\"udp_loopback\",\"secured\":%s,\"plain\":%s}\n",
                rate_hz, statsJson(secured, kWarmUp).c_str(), statsJson(plain, kWarmUp).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "irpos-dds-security-bench: %s\n", e.what());
    if (!temp.empty()) fs::remove_all(temp);
    return 1;
  }
  if (!temp.empty()) fs::remove_all(temp);
  return 0;
}
