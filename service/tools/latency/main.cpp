// irpos-latency-bench: capture -> DDS receive latency across a process boundary. The reader here
// takes every rt/irpos/fix and subtracts its source_stamp_ns (the source's capture time on the
// steady clock, CLOCK_MONOTONIC: one clock for every process on the machine) from its arrival.
//   60fps:    irpos-service (sim:figure_eight, real time) as a child process.
//   flat_out: irpos-service cannot run a sim source unpaced (SourceOptions::realtime is not
//             exposed), so a child copy of this binary (--publisher) runs the same Service +
//             DdsSink + PosePublisher on an unpaced sim source re-stamped at capture.
// Both over UDPv4 on loopback. Prints one JSON object per rate.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "irpos/app/clock.hpp"
#include "irpos/app/config.hpp"
#include "irpos/app/source.hpp"
#include "irpos/dds/publisher.hpp"
#include "irpos/runtime/dds_sink.hpp"
#include "irpos/runtime/service.hpp"
#include "irpos_msgs/msg/FixPubSubTypes.h"

extern char** environ;

namespace {

using namespace irpos;
namespace fdds = eprosima::fastdds::dds;
using namespace std::chrono_literals;

// Default participant profile for both sides: service/dds/profiles/loopback.xml (UDPv4 on lo
// only, unicast discovery to 127.0.0.1), overridable with --xml-profiles.
#ifndef IRPOS_LOOPBACK_PROFILE
#define IRPOS_LOOPBACK_PROFILE ""
#endif

// An unpaced source stamped with the steady clock when the frame is handed over, as a live
// camera is; the vision pipeline and the DDS path are then the service's own.
class StampAtCapture final : public app::FrameSource {
 public:
  explicit StampAtCapture(std::unique_ptr<app::FrameSource> inner)
      : FrameSource(inner->uri()), inner_(std::move(inner)) {
    setState(app::SourceState::kStreaming);
  }
  std::optional<app::Frame> next() override {
    std::optional<app::Frame> f = inner_->next();
    if (f) f->stamp_ns = app::steadyNowNs();
    return f;
  }

 private:
  std::unique_ptr<app::FrameSource> inner_;
};

// --publisher: the flat-out side, until SIGTERM.
int runPublisher(std::uint32_t domain, const std::string& xml) {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  app::ServiceConfig config;
  const vision::CameraModel camera = app::resolveCamera(config);
  app::SourceOptions so = app::sourceOptions(config, camera);
  so.realtime = false;
  irpos::dds::PublisherConfig pc;
  pc.domain_id = domain;
  pc.xml_profiles_file = xml;
  irpos::dds::PosePublisher publisher(pc);
  runtime::DdsSink sink(publisher, "latency-bench");
  runtime::Service service(
      app::toVisionConfig(config, camera),
      std::make_unique<StampAtCapture>(app::openSource("sim:figure_eight", so)), sink);
  std::thread stopper([&] {
    int sig = 0;
    sigwait(&signals, &sig);
    service.stop();
  });
  service.run();
  stopper.join();
  return 0;
}

// Latencies of the fix samples, microseconds, after the first `skip` (start-up).
class LatencyReader : public fdds::DataReaderListener {
 public:
  LatencyReader(std::size_t skip, std::size_t wanted) : skip_(skip), wanted_(wanted) {
    latencies_us_.reserve(wanted);
  }
  void on_data_available(fdds::DataReader* reader) override {
    irpos_msgs::msg::Fix msg;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      const std::int64_t now = app::steadyNowNs();
      if (!info.valid_data) continue;
      std::lock_guard lock(mutex_);
      if (seen_++ < skip_ || latencies_us_.size() >= wanted_) continue;
      latencies_us_.push_back(static_cast<double>(now - msg.source_stamp_ns()) * 1e-3);
      if (latencies_us_.size() == 1 || latencies_us_.size() >= wanted_) cv_.notify_all();
    }
  }
  // Waits until `wanted` samples or `timeout`; returns what was collected.
  // Gives up after 20 s without any sample (no match).
  std::vector<double> wait(std::chrono::seconds timeout) {
    std::unique_lock lock(mutex_);
    const auto until = std::chrono::steady_clock::now() + timeout;
    if (cv_.wait_for(lock, 20s, [&] { return seen_ > skip_; })) {
      cv_.wait_until(lock, until, [&] { return latencies_us_.size() >= wanted_; });
    }
    return latencies_us_;
  }

 private:
  std::size_t skip_, wanted_, seen_ = 0;
  std::vector<double> latencies_us_;
  std::mutex mutex_;
  std::condition_variable cv_;
};

std::vector<double> collect(std::uint32_t domain, const std::vector<std::string>& child_argv,
                            std::size_t samples, std::chrono::seconds timeout) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // UDPv4 with a unicast peer on 127.0.0.1, but no interface whitelist: with 127.0.0.1
  // whitelisted on both sides Fast DDS 2.9 does not match here (the children whitelist it).
  fdds::DomainParticipantQos pq;
  pq.transport().use_builtin_transports = false;
  pq.transport().user_transports.push_back(
      std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  eprosima::fastrtps::rtps::Locator_t peer;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, "127.0.0.1");
  pq.wire_protocol().builtin.initialPeersList.push_back(peer);
  fdds::DomainParticipant* p = factory->create_participant(domain, pq);
  if (p == nullptr) throw std::runtime_error("cannot create reader participant");
  fdds::TypeSupport ts(new irpos_msgs::msg::FixPubSubType());
  ts.register_type(p);
  fdds::Topic* topic = p->create_topic("rt/irpos/fix", ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::DataReaderQos q;  // ROS 2 default: reliable, volatile, keep-last 10
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.history().depth = 10;
  q.data_sharing().off();
  LatencyReader listener(120, samples);  // skip ~2 s of start-up at 60 fps
  p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT)->create_datareader(topic, q, &listener);

  std::vector<char*> args;
  for (const auto& a : child_argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t child = -1;
  if (posix_spawn(&child, args[0], nullptr, nullptr, args.data(), environ) != 0) {
    throw std::runtime_error("cannot start " + child_argv[0]);
  }
  std::vector<double> latencies = listener.wait(timeout);
  kill(child, SIGTERM);
  int status = 0;
  for (int i = 0; i < 500 && waitpid(child, &status, WNOHANG) == 0; ++i) {
    std::this_thread::sleep_for(10ms);
  }
  kill(child, SIGKILL);  // no-op if it has stopped; a hung child must not outlive the bench
  waitpid(child, &status, 0);
  p->delete_contained_entities();
  factory->delete_participant(p);
  return latencies;
}

nlohmann::ordered_json summary(const std::string& rate, std::vector<double> us) {
  nlohmann::ordered_json j{{"rate", rate}, {"samples", us.size()}};
  if (us.empty()) return j;
  std::sort(us.begin(), us.end());
  auto at = [&](double q) { return us[static_cast<std::size_t>(q * (us.size() - 1))]; };
  j["p50_us"] = std::round(at(0.5));
  j["p99_us"] = std::round(at(0.99));
  j["max_us"] = std::round(us.back());
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "irpos-latency-bench: capture -> DDS receive latency of rt/irpos/fix across "
      "processes on loopback; one JSON line per rate"};
  std::string rate = "both";
  std::size_t samples = 10000;
  std::string service_exe = (std::filesystem::path(argv[0]).parent_path() / "irpos-service");
  auto domain = static_cast<std::uint32_t>(1 + getpid() % 200);
  std::string publisher_xml;
  cli.add_option("--rate", rate, "60fps, flat_out or both")
      ->check(CLI::IsMember({"60fps", "flat_out", "both"}));
  cli.add_option("--samples", samples, "samples per rate");
  cli.add_option("--service", service_exe, "irpos-service binary");
  cli.add_option("--domain-id", domain, "DDS domain (default: 1 + pid % 200)");
  std::string xml = IRPOS_LOOPBACK_PROFILE;
  cli.add_option("--xml-profiles", xml,
                 "Fast DDS profiles for both sides (default: the repo's "
                 "service/dds/profiles/loopback.xml)");
  cli.add_option("--publisher", publisher_xml, "internal: run the flat-out publisher")->group("");
  CLI11_PARSE(cli, argc, argv);
  if (!publisher_xml.empty()) return runPublisher(domain, publisher_xml);

  if (!std::filesystem::is_regular_file(xml)) {
    std::fprintf(stderr, "irpos-latency-bench: XML profiles file '%s' not found\n", xml.c_str());
    return 2;
  }
  const std::string d = std::to_string(domain);
  int rc = 0;
  if (rate != "flat_out") {
    // 60 fps: ~170 s for 10 000 samples; the timeout leaves room for a slow start.
    const auto us = collect(domain,
                            {service_exe, "--source", "sim:figure_eight", "--domain-id", d,
                             "--xml-profiles", xml, "--log-level", "warn"},
                            samples, std::chrono::seconds(samples / 60 + 60));
    std::printf("%s\n", summary("60fps", us).dump().c_str());
    rc |= us.size() < samples;
  }
  if (rate != "60fps") {
    const auto us = collect(domain,
                            {std::filesystem::read_symlink("/proc/self/exe").string(),
                             "--publisher", xml, "--domain-id", d},
                            samples, std::chrono::seconds(samples / 60 + 60));
    std::printf("%s\n", summary("flat_out", us).dump().c_str());
    rc |= us.size() < samples;
  }
  return rc;
}
