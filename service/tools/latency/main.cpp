// irpos-latency-bench: capture -> DDS receive latency across a process boundary. The reader here
// takes every rt/irpos/fix and subtracts its source_stamp_ns (the source's capture time on the
// steady clock, CLOCK_MONOTONIC: one clock for every process on the machine) from its arrival.
//   60fps:    irpos-service (sim:figure_eight, real time) as a child process.
//   flat_out: irpos-service cannot run a sim source unpaced (SourceOptions::realtime is not
//             exposed), so a child copy of this binary (--publisher) runs the same Service +
//             DdsSink + ServicePublisher on an unpaced sim source re-stamped at capture, one frame
//             in flight (OneInFlight).
// Both over UDPv4 on loopback, with a plain-UDP floor beside (udp_floor.hpp). Prints one JSON
// object per rate.
#include <sched.h>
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
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "irpos/app/clock.hpp"
#include "irpos/app/config.hpp"
#include "irpos/app/source.hpp"
#include "irpos/common/clock.hpp"
#include "irpos/common/exit_codes.hpp"
#include "irpos/common/percentile.hpp"
#include "irpos/dds/participant.hpp"
#include "irpos/dds/publisher.hpp"
#include "irpos/dds/qos.hpp"
#include "irpos/dds/sample_listener.hpp"
#include "irpos/dds/topic.hpp"
#include "irpos/runtime/dds_sink.hpp"
#include "irpos/runtime/service.hpp"
#include "irpos_msgs/msg/FixPubSubTypes.h"
#include "udp_floor.hpp"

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
#ifndef IRPOS_LOOPBACK_SHM_PROFILE
#define IRPOS_LOOPBACK_SHM_PROFILE ""
#endif

// Flat out with one frame in flight: the source takes the next frame only after the sink has
// published the previous one. The simulator renders on the capture thread, and a camera's DMA
// costs no CPU; this way the rendering never competes with the frame in flight, and the rate
// is as fast as rendering + pipeline go. A missed release (not expected: every frame is
// published) costs a 100 ms wait, never a hang.
class OneInFlight {
 public:
  void acquire() {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, 100ms, [&] { return !busy_; });
    busy_ = true;
  }
  void release() {
    {
      std::lock_guard lock(mutex_);
      busy_ = false;
    }
    cv_.notify_one();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool busy_ = false;
};

// An unpaced source stamped with the steady clock when the frame is handed over, as a live
// camera is; the vision pipeline and the DDS path are then the service's own.
class StampAtCapture final : public app::FrameSource {
 public:
  StampAtCapture(std::unique_ptr<app::FrameSource> inner, OneInFlight* gate)
      : FrameSource(inner->uri()), inner_(std::move(inner)), gate_(gate) {
    setState(app::SourceState::kStreaming);
  }
  std::optional<app::Frame> next() override {
    if (gate_ != nullptr) gate_->acquire();
    std::optional<app::Frame> f = inner_->next();
    if (f) f->stamp_ns = common::steadyNowNs();
    return f;
  }

 private:
  std::unique_ptr<app::FrameSource> inner_;
  OneInFlight* gate_;  // nullptr: no gate (paced)
};

// When each frame reached the sink and left it, steady clock; written by the child at exit for
// the per-hop breakdown (--hops).
struct SinkTimes {
  std::uint64_t sequence;    // frame sequence
  std::int64_t stamp_ns;     // capture stamp
  std::int64_t sink_in_ns;   // vision done, DDS writes start
  std::int64_t sink_out_ns;  // fix, pose and pose_cov written
  double vision_us;          // the pipeline's own total_us
};

class TimingSink final : public runtime::FixSink {
 public:
  TimingSink(runtime::FixSink& inner, OneInFlight* gate) : inner_(inner), gate_(gate) {
    times_.reserve(1 << 16);
  }
  void publish(const runtime::ProcessedFrame& frame) override {
    const std::int64_t in = common::steadyNowNs();
    inner_.publish(frame);
    if (gate_ != nullptr) gate_->release();
    if (times_.size() < times_.capacity()) {
      times_.push_back({frame.fix.sequence, frame.fix.stamp_ns, in, common::steadyNowNs(),
                        frame.fix.timings.total_us});
    }
  }
  void publishStatus(const runtime::StatusReport& report) override { inner_.publishStatus(report); }
  void save(const std::string& path) const {
    if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
      std::fwrite(times_.data(), sizeof(SinkTimes), times_.size(), f);
      std::fclose(f);
    }
  }

 private:
  runtime::FixSink& inner_;
  OneInFlight* gate_;
  std::vector<SinkTimes> times_;
};

std::vector<SinkTimes> loadSinkTimes(const std::string& path) {
  std::vector<SinkTimes> times;
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    SinkTimes t{};
    while (std::fread(&t, sizeof t, 1, f) == 1) times.push_back(t);
    std::fclose(f);
  }
  return times;
}

// --publisher: the child side, until SIGTERM; flat out, or paced at the sim's 60 fps.
int runPublisher(std::uint32_t domain, const std::string& xml, bool paced,
                 const std::string& hops_file) {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  app::ServiceConfig config;
  const vision::CameraModel camera = app::resolveCamera(config);
  app::SourceOptions so = app::sourceOptions(config, camera);
  so.realtime = paced;
  irpos::dds::PublisherConfig pc;
  pc.participant.domain_id = domain;
  pc.participant.xml_profiles_file = xml;
  irpos::dds::ServicePublisher publisher(pc);
  runtime::DdsSink dds_sink(publisher, "latency-bench");
  OneInFlight gate;
  OneInFlight* const flat_out_gate = paced ? nullptr : &gate;
  TimingSink sink(dds_sink, flat_out_gate);
  runtime::Service service(
      app::toVisionConfig(config, camera),
      std::make_unique<StampAtCapture>(app::openSource("sim:figure_eight", so), flat_out_gate),
      sink);
  std::thread stopper([&] {
    int sig = 0;
    sigwait(&signals, &sig);
    service.stop();
  });
  service.run();
  stopper.join();
  if (!hops_file.empty()) sink.save(hops_file);
  return 0;
}

// One fix sample as the reader got it.
struct Arrival {
  std::uint64_t sequence;  // frame sequence
  std::int64_t stamp_ns;   // capture stamp (source_stamp_ns), steady clock
  std::int64_t recv_ns;    // listener callback, steady clock
  double latencyUs() const { return static_cast<double>(recv_ns - stamp_ns) * 1e-3; }
};

// The fix samples after the first `skip` (start-up).
class LatencyReader : public irpos::dds::SampleListener<irpos_msgs::msg::FixPubSubType> {
 public:
  LatencyReader(std::size_t skip, std::size_t wanted) : skip_(skip), wanted_(wanted) {
    arrivals_.reserve(wanted);
  }
  void onSample(const irpos_msgs::msg::Fix& msg, const fdds::SampleInfo&) override {
    const std::int64_t now = common::steadyNowNs();
    std::lock_guard lock(mutex_);
    if (seen_++ < skip_ || arrivals_.size() >= wanted_) return;
    arrivals_.push_back({msg.frame_sequence(), msg.source_stamp_ns(), now});
    if (arrivals_.size() == 1 || arrivals_.size() >= wanted_) cv_.notify_all();
  }
  // Waits until `wanted` samples or `timeout`; returns what was collected.
  // Gives up after 20 s without any sample (no match).
  std::vector<Arrival> wait(std::chrono::seconds timeout) {
    std::unique_lock lock(mutex_);
    const auto until = std::chrono::steady_clock::now() + timeout;
    if (cv_.wait_for(lock, 20s, [&] { return seen_ > skip_; })) {
      cv_.wait_until(lock, until, [&] { return arrivals_.size() >= wanted_; });
    }
    return arrivals_;
  }

 private:
  std::size_t skip_, wanted_, seen_ = 0;
  std::vector<Arrival> arrivals_;
  std::mutex mutex_;
  std::condition_variable cv_;
};

std::vector<Arrival> collect(std::uint32_t domain, bool shm,
                             const std::vector<std::string>& child_argv, std::size_t samples,
                             std::chrono::seconds timeout) {
  // UDPv4 on 127.0.0.1 only with a unicast peer there, as the children's loopback profile (which
  // makeParticipant applies since the default-profile fix: a reader on every interface then
  // announces LAN locators the children cannot reach, and no sample arrives).
  // With shm the built-in transports: shared memory, and UDPv4 for discovery.
  irpos::dds::ParticipantConfig pc;
  pc.domain_id = domain;
  pc.name = "irpos_latency_bench";
  pc.udp_only = !shm;
  if (!shm) pc.interface_whitelist = {"127.0.0.1"};
  pc.initial_peers = {"127.0.0.1"};
  LatencyReader listener(120, samples);  // skip ~2 s of start-up at 60 fps; outlives the reader
  const irpos::dds::ParticipantPtr p = irpos::dds::makeParticipant(pc);
  fdds::Subscriber* subscriber = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (subscriber == nullptr) throw std::runtime_error("cannot create the reader's subscriber");
  // ROS 2 default: reliable, volatile, keep-last 10.
  irpos::dds::makeReader<irpos_msgs::msg::FixPubSubType>(
      *p, *subscriber, irpos::dds::topicNames().fix, irpos::dds::rosDefaultReaderQos(*subscriber),
      &listener);

  std::vector<char*> args;
  for (const auto& a : child_argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t child = -1;
  if (posix_spawn(&child, args[0], nullptr, nullptr, args.data(), environ) != 0) {
    throw std::runtime_error("cannot start " + child_argv[0]);
  }
  std::vector<Arrival> arrivals = listener.wait(timeout);
  kill(child, SIGTERM);
  int status = 0;
  for (int i = 0; i < 500 && waitpid(child, &status, WNOHANG) == 0; ++i) {
    std::this_thread::sleep_for(10ms);
  }
  kill(child, SIGKILL);  // no-op if it has stopped; a hung child must not outlive the bench
  waitpid(child, &status, 0);
  return arrivals;
}

// The common percentile (p in percent); sorts `v` in place, so v.back() is then the maximum.
double sortedPercentile(std::vector<double>& v, double p) {
  std::sort(v.begin(), v.end());
  return common::percentileOfSorted(v, p);
}

nlohmann::ordered_json summary(const std::string& rate, const std::vector<Arrival>& arrivals) {
  nlohmann::ordered_json j{{"rate", rate}, {"samples", arrivals.size()}};
  if (arrivals.empty()) return j;
  std::vector<double> us;
  for (const Arrival& a : arrivals) us.push_back(a.latencyUs());
  j["p50_us"] = std::round(sortedPercentile(us, 50));
  j["p99_us"] = std::round(sortedPercentile(us, 99));
  j["max_us"] = std::round(us.back());
  if (arrivals.size() > 1) {  // arrival order: the reader's
    const double span_s =
        static_cast<double>(arrivals.back().recv_ns - arrivals.front().recv_ns) * 1e-9;
    if (span_s > 0) {
      j["fixes_per_s"] = std::round(static_cast<double>(arrivals.size() - 1) / span_s);
    }
  }
  return j;
}

// Per hop, p50/p99/max in microseconds: capture -> vision start (slot hand-over, thread wake),
// vision, DDS writes (fix, pose, pose_cov), vision done -> reader callback (the fix's trip).
// And for the samples over the end-to-end p99, the median of each hop: where the tail is.
nlohmann::ordered_json hops(const std::vector<Arrival>& arrivals,
                            const std::vector<SinkTimes>& sink_times) {
  std::unordered_map<std::uint64_t, const SinkTimes*> by_sequence;
  for (const SinkTimes& t : sink_times) by_sequence[t.sequence] = &t;
  struct Row {
    double total, wait, vision, write, trip;
  };
  std::vector<Row> rows;
  for (const Arrival& a : arrivals) {
    const auto it = by_sequence.find(a.sequence);
    if (it == by_sequence.end()) continue;
    const SinkTimes& t = *it->second;
    const double vision_start_us = static_cast<double>(t.sink_in_ns - t.stamp_ns) * 1e-3;
    rows.push_back({a.latencyUs(), vision_start_us - t.vision_us, t.vision_us,
                    static_cast<double>(t.sink_out_ns - t.sink_in_ns) * 1e-3,
                    static_cast<double>(a.recv_ns - t.sink_in_ns) * 1e-3});
  }
  nlohmann::ordered_json j{{"joined", rows.size()}};
  if (rows.empty()) return j;
  const auto column = [&](double Row::*field, bool tail_only, double tail_from) {
    std::vector<double> v;
    for (const Row& r : rows) {
      if (!tail_only || r.total >= tail_from) v.push_back(r.*field);
    }
    return v;
  };
  std::vector<double> totals = column(&Row::total, false, 0);
  const double p99 = sortedPercentile(totals, 99);
  const std::pair<const char*, double Row::*> fields[] = {{"capture_to_vision", &Row::wait},
                                                          {"vision", &Row::vision},
                                                          {"dds_write", &Row::write},
                                                          {"vision_done_to_reader", &Row::trip}};
  for (const auto& [name, field] : fields) {
    std::vector<double> all = column(field, false, 0);
    std::vector<double> tail = column(field, true, p99);
    j[name] = {{"p50_us", std::round(sortedPercentile(all, 50))},
               {"p99_us", std::round(sortedPercentile(all, 99))},
               {"max_us", std::round(all.back())},
               {"median_in_tail_us", std::round(sortedPercentile(tail, 50))}};
  }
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
  bool with_hops = false;
  cli.add_flag("--hops", with_hops,
               "per-hop breakdown: both rates from this binary's own publisher child (the same "
               "Service + DDS sink, timed at the sink) instead of irpos-service at 60 fps");
  bool paced = false;
  std::string hops_file;
  cli.add_option("--publisher", publisher_xml, "internal: run the publisher")->group("");
  cli.add_flag("--paced", paced, "internal: publisher at the sim's 60 fps")->group("");
  cli.add_option("--hops-file", hops_file, "internal: publisher's sink times")->group("");
  std::string transport = "udp";
  cli.add_option("--transport", transport,
                 "udp: UDPv4 on loopback, shared memory off (loopback.xml); shm: Fast DDS's "
                 "built-in shared-memory transport (loopback-shm.xml)")
      ->check(CLI::IsMember({"udp", "shm"}));
  bool floor = true;
  cli.add_flag("--floor,!--no-floor", floor,
               "plain UDP datagrams between two other processes at the same rate: the "
               "machine's own floor, side by side (during the 60 fps run, after flat out)");
  int pin_cpu = -1;
  cli.add_option("--pin", pin_cpu,
                 "run this reader, the publisher (irpos-service) and the floor's sender on this "
                 "one CPU (children inherit the affinity): no wake-up crosses CPUs")
      ->check(CLI::NonNegativeNumber);
  std::string series_path;
  cli.add_option("--series", series_path,
                 "CSV of every sample (rate, dds|udp, arrival s, latency us): where the tail is "
                 "in time");
  std::uint16_t udp_port = 0;
  std::size_t udp_count = 0;
  long udp_period_us = 0;
  cli.add_option("--udp-sender", udp_port, "internal: floor sender")->group("");
  cli.add_option("--udp-count", udp_count, "internal: floor datagrams")->group("");
  cli.add_option("--udp-period-us", udp_period_us, "internal: floor period")->group("");
  CLI11_PARSE(cli, argc, argv);
  if (udp_port != 0) {
    return latency::runUdpSender(udp_port, udp_count, std::chrono::microseconds(udp_period_us));
  }
  if (!publisher_xml.empty()) return runPublisher(domain, publisher_xml, paced, hops_file);
  if (pin_cpu >= 0) {
    cpu_set_t cpus;
    CPU_ZERO(&cpus);
    CPU_SET(pin_cpu, &cpus);
    if (sched_setaffinity(0, sizeof cpus, &cpus) != 0) {
      std::fprintf(stderr, "irpos-latency-bench: --pin %d: %s\n", pin_cpu, std::strerror(errno));
      return common::kExitBadConfig;
    }
  }
  const bool shm = transport == "shm";
  if (shm && xml == IRPOS_LOOPBACK_PROFILE) xml = IRPOS_LOOPBACK_SHM_PROFILE;

  if (!std::filesystem::is_regular_file(xml)) {
    std::fprintf(stderr, "irpos-latency-bench: XML profiles file '%s' not found\n", xml.c_str());
    return common::kExitBadConfig;
  }
  const std::string d = std::to_string(domain);
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const auto timeout = std::chrono::seconds(samples / 60 + 60);  // 60 fps: ~170 s per 10 000
  // One rate: the child publishes, this process reads; with --hops the child is our own
  // publisher and saves its sink times for the join.
  // Per-sample series for --series: one CSV for every rate, floor datagrams beside.
  std::FILE* series = nullptr;
  if (!series_path.empty()) {
    series = std::fopen(series_path.c_str(), "w");
    if (series == nullptr) {
      std::fprintf(stderr, "irpos-latency-bench: cannot write --series '%s'\n",
                   series_path.c_str());
      return common::kExitBadConfig;
    }
    std::fprintf(series, "rate,kind,recv_s,latency_us\n");
  }
  // One rate: the child publishes, this process reads; with --hops the child is our own
  // publisher and saves its sink times for the join. At 60 fps the UDP floor runs at the same
  // time (same rate, other processes): the same scheduler and VM moments hit both. Flat out
  // it runs after, at the rate measured, so that it does not take the pipeline's CPU.
  const auto run = [&](const std::string& name, std::vector<std::string> child_argv,
                       bool concurrent_floor) {
    const std::string times_path = (std::filesystem::temp_directory_path() /
                                    ("irpos-hops-" + std::to_string(getpid()) + "-" + name))
                                       .string();
    if (with_hops) child_argv.insert(child_argv.end(), {"--hops-file", times_path});
    std::vector<latency::UdpArrival> udp;
    std::chrono::microseconds udp_period{1'000'000 / 60};
    std::string floor_error;
    // A jthread: joined on every path out of here, a throwing collect() included.
    std::jthread floor_thread;
    if (floor && concurrent_floor) {
      floor_thread = std::jthread([&] {
        try {
          // Start-up skip as the DDS reader's (~2 s), so both cover the same stretch.
          udp = latency::measureUdpFloor(self, samples, 120, udp_period);
        } catch (const std::exception& e) {
          floor_error = e.what();
        }
      });
    }
    const std::vector<Arrival> arrivals = collect(domain, shm, child_argv, samples, timeout);
    if (floor_thread.joinable()) floor_thread.join();
    nlohmann::ordered_json j = summary(name, arrivals);
    j["transport"] = shm ? "shm" : "udp";
    j["cpu"] = pin_cpu >= 0 ? nlohmann::ordered_json(pin_cpu) : nlohmann::ordered_json("any");
    if (floor && !concurrent_floor && arrivals.size() > 1) {
      const auto span_ns = arrivals.back().recv_ns - arrivals.front().recv_ns;
      udp_period = std::chrono::microseconds(span_ns / 1000 /
                                             static_cast<std::int64_t>(arrivals.size() - 1));
      udp = latency::measureUdpFloor(self, arrivals.size(), 120, udp_period);
    }
    if (!floor_error.empty()) j["udp_floor"] = {{"error", floor_error}};
    if (!udp.empty()) {
      std::vector<double> us;
      for (const auto& u : udp) us.push_back(u.latency_us);
      j["udp_floor"] = {{"when", concurrent_floor ? "concurrent" : "after"},
                        {"period_us", udp_period.count()},
                        {"samples", us.size()},
                        {"p50_us", std::round(sortedPercentile(us, 50))},
                        {"p99_us", std::round(sortedPercentile(us, 99))},
                        {"max_us", std::round(us.back())}};
    }
    if (with_hops) {
      j["hops"] = hops(arrivals, loadSinkTimes(times_path));
      std::filesystem::remove(times_path);
    }
    if (series != nullptr && !arrivals.empty()) {
      const std::int64_t t0 = arrivals.front().recv_ns;
      for (const Arrival& a : arrivals) {
        std::fprintf(series, "%s,dds,%.6f,%.1f\n", name.c_str(),
                     static_cast<double>(a.recv_ns - t0) * 1e-9, a.latencyUs());
      }
      for (const auto& u : udp) {
        std::fprintf(series, "%s,udp,%.6f,%.1f\n", name.c_str(),
                     static_cast<double>(u.recv_ns - t0) * 1e-9, u.latency_us);
      }
    }
    std::printf("%s\n", j.dump().c_str());
    std::fflush(stdout);
    return arrivals.size() < samples ? 1 : 0;
  };
  int rc = 0;
  try {
    if (rate != "flat_out") {
      rc |= with_hops ? run("60fps", {self, "--publisher", xml, "--domain-id", d, "--paced"}, true)
                      : run("60fps",
                            {service_exe, "--source", "sim:figure_eight", "--domain-id", d,
                             "--xml-profiles", xml, "--log-level", "warn", "--no-dashboard"},
                            true);
    }
    if (rate != "60fps") {
      rc |= run("flat_out", {self, "--publisher", xml, "--domain-id", d}, false);
    }
  } catch (const std::exception& e) {  // a participant, a socket or a child that cannot be made
    std::fprintf(stderr, "irpos-latency-bench: %s\n", e.what());
    rc = 1;
  }
  if (series != nullptr) std::fclose(series);
  return rc;
}
