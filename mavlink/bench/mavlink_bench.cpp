// irpos-mavlink-bench: the latency irpos-mavlink adds, fix -> bytes on the wire. This process
// writes BodyState on rt/irpos/body (UDPv4 on loopback) and reads the other end of the MAVLink
// link: a UDP socket on 127.0.0.1, the master side of a pseudo-terminal for the serial
// transport, or a CAN_RAW socket on the DroneCAN transport's interface (a vcan needs a kernel
// with AF_CAN: tests/system/can_uml/run.sh), whose Targetted broadcasts it reassembles. Each
// sample's stamp is unique, so each ODOMETRY received is matched to the steady-clock time its
// BodyState was written. irpos-mavlink runs as a child process with
// --latency-report (DDS listener take -> write() returned), reported beside. One JSON line per
// transport, µs.
#include <arpa/inet.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "irpos/common/clock.hpp"
#include "irpos/common/percentile.hpp"
#include "irpos/dds/participant.hpp"
#include "irpos/dds/qos.hpp"
#include "irpos/dds/topic.hpp"
#include "irpos/mavlink/dronecan.hpp"
#include "irpos/mavlink/frame.hpp"
#include "irpos/mavlink/messages.hpp"
#include "irpos_msgs/msg/BodyStatePubSubTypes.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
namespace fdds = eprosima::fastdds::dds;
using namespace irpos;

struct Options {
  std::string exe;                      // irpos-mavlink
  int samples = 1000;                   // per transport
  double rate_hz = 50;                  // BodyState rate
  int domain = 0;                       // 0: from the pid
  std::string transports = "both";      // udp, serial, both (udp and serial) or dronecan
  std::string can_interface = "vcan0";  // dronecan: the interface both ends use
};

// The far end of the link: where the bench reads MAVLink bytes.
struct Wire {
  int fd = -1;       // UDP socket, pty master or CAN_RAW socket
  std::string link;  // serial: the symlink irpos-mavlink opens
  int udp_port = 0;  // UDP: our port
  bool can = false;  // fd reads CAN frames (DroneCAN), not bytes
};

Wire udpWire() {
  Wire w;
  w.fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(w.fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(w.fd, reinterpret_cast<sockaddr*>(&a), &len);
  w.udp_port = ntohs(a.sin_port);
  return w;
}

Wire ptyWire(const fs::path& dir) {
  Wire w;
  int slave = -1;
  char name[256] = {};
  if (::openpty(&w.fd, &slave, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty");
  termios t{};
  ::tcgetattr(w.fd, &t);
  ::cfmakeraw(&t);
  ::tcsetattr(w.fd, TCSANOW, &t);
  ::close(slave);
  w.link = (dir / "ttyFC").string();
  fs::remove(w.link);
  fs::create_symlink(name, w.link);
  return w;
}

// The bus side of the DroneCAN transport: every frame on `interface` (extended identifiers only).
Wire canWire(const std::string& interface) {
  Wire w;
  w.can = true;
  w.fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (w.fd < 0) throw std::runtime_error(std::string("CAN_RAW socket: ") + std::strerror(errno));
  const unsigned index = ::if_nametoindex(interface.c_str());
  if (index == 0) throw std::runtime_error("no CAN interface " + interface);
  sockaddr_can a{};
  a.can_family = AF_CAN;
  a.can_ifindex = static_cast<int>(index);
  if (::bind(w.fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    throw std::runtime_error("bind " + interface + ": " + std::strerror(errno));
  }
  int rcvbuf = 4 << 20;  // a descheduled bench must not lose frames of a transfer
  ::setsockopt(w.fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  return w;
}

pid_t spawn(const std::vector<std::string>& argv, const std::string& log) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  return pid;
}

irpos_msgs::msg::BodyState sample(std::int64_t stamp_ns) {
  irpos_msgs::msg::BodyState m;
  m.header().stamp().sec(static_cast<std::int32_t>(stamp_ns / 1'000'000'000));
  m.header().stamp().nanosec(static_cast<std::uint32_t>(stamp_ns % 1'000'000'000));
  m.status(0);
  m.quality(90);
  m.pose().pose().orientation().w(1);
  m.pose().covariance()[0] = 0.01;
  m.velocity_valid(true);
  return m;
}

nlohmann::json percentiles(std::vector<double> us) {
  std::sort(us.begin(), us.end());
  const auto p = [&](double q) { return common::percentileOfSorted(us, q); };
  return {{"p50_us", p(50)}, {"p90_us", p(90)}, {"p99_us", p(99)}, {"max_us", p(100)}};
}

nlohmann::json run(const Options& o, const std::string& transport, const fs::path& dir) {
  Wire wire = transport == "udp"      ? udpWire()
              : transport == "serial" ? ptyWire(dir)
                                      : canWire(o.can_interface);
  const std::string report = (dir / (transport + "_report.json")).string();
  std::vector<std::string> argv{o.exe,
                                "--domain-id",
                                std::to_string(o.domain),
                                "--xml-profiles",
                                IRPOS_LOOPBACK_PROFILE,
                                "--max-rate",
                                "0",
                                "--latency-report",
                                report,
                                "--log-level",
                                "warn"};
  if (transport == "udp") {
    argv.insert(argv.end(), {"--udp-bind", "127.0.0.1:0", "--udp-remote",
                             "127.0.0.1:" + std::to_string(wire.udp_port)});
  } else if (transport == "serial") {
    argv.insert(argv.end(), {"--transport", "serial", "--serial", wire.link, "--baud", "921600"});
  } else {
    const std::string yaml = (dir / "dronecan.yaml").string();
    std::ofstream(yaml) << "transport:\n  type: dronecan\n  dronecan:\n    interface: "
                        << o.can_interface << "\n";
    argv.insert(argv.end(), {"-c", yaml});
  }
  const pid_t child = spawn(argv, (dir / (transport + ".log")).string());

  irpos::dds::ParticipantConfig pc;
  pc.domain_id = static_cast<std::uint32_t>(o.domain);
  pc.name = "irpos_mavlink_bench";
  pc.udp_only = true;
  pc.interface_whitelist = {"127.0.0.1"};
  pc.initial_peers = {"127.0.0.1"};
  irpos::dds::ParticipantPtr participant = irpos::dds::makeParticipant(pc);
  fdds::Publisher* pub = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  irpos::dds::TopicWriter<irpos_msgs::msg::BodyStatePubSubType> writer(
      *participant, *pub, "rt/irpos/body", irpos::dds::rosDefaultWriterQos(*pub));
  for (int i = 0; i < 400 && writer.matched() == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  if (writer.matched() == 0) throw std::runtime_error("irpos-mavlink never matched the writer");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // its link is up

  std::map<std::uint64_t, std::int64_t> written;  // time_usec -> steady write time
  std::vector<double> latencies_us;
  mavlink::Parser parser;
  mavlink::dronecan::Reassembler tunnel(mavlink::dronecan::kTargettedId,
                                        mavlink::dronecan::kTargettedSignature);
  std::size_t can_frames = 0;
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / o.rate_hz));
  const std::int64_t t0 = common::systemNowNs();
  auto next = std::chrono::steady_clock::now();
  const auto drain = [&](std::chrono::steady_clock::time_point until) {
    for (;;) {
      const auto left = until - std::chrono::steady_clock::now();
      const int ms = static_cast<int>(
          std::max<std::int64_t>(0, std::chrono::ceil<std::chrono::milliseconds>(left).count()));
      pollfd p{wire.fd, POLLIN, 0};
      if (::poll(&p, 1, ms) <= 0) return;
      std::uint8_t buffer[4096];
      ssize_t n = 0;
      std::vector<std::uint8_t> tunnelled;
      if (wire.can) {
        // One CAN frame; MAVLink bytes only when it ends a Targetted transfer.
        can_frame frame{};
        if (::read(wire.fd, &frame, sizeof frame) != static_cast<ssize_t>(sizeof frame)) return;
        ++can_frames;
        if ((frame.can_id & CAN_EFF_FLAG) == 0 || frame.can_dlc == 0) continue;
        mavlink::dronecan::CanFrame c;
        c.id = frame.can_id & CAN_EFF_MASK;
        c.length = frame.can_dlc;
        std::memcpy(c.data.data(), frame.data, frame.can_dlc);
        const auto t = tunnel.feed(c);
        if (!t) continue;
        const auto m = mavlink::dronecan::readTargetted(t->payload);
        if (!m) continue;
        tunnelled = m->buffer;
      } else {
        n = ::read(wire.fd, buffer, sizeof buffer);
        if (n <= 0) return;
      }
      const std::int64_t now = common::steadyNowNs();
      const std::span<const std::uint8_t> bytes =
          wire.can ? std::span<const std::uint8_t>(tunnelled)
                   : std::span<const std::uint8_t>(buffer, static_cast<std::size_t>(n));
      for (const mavlink::Frame& f : parser.feed(bytes)) {
        if (f.message_id != mavlink::kOdometry.id) continue;
        std::uint64_t usec = 0;
        std::memcpy(&usec, f.payload.data(), sizeof usec);
        const auto it = written.find(usec);
        if (it != written.end())
          latencies_us.push_back(static_cast<double>(now - it->second) / 1e3);
      }
    }
  };
  for (int i = 0; i < o.samples; ++i) {
    const std::int64_t stamp = t0 + i * 1000LL;  // 1 µs apart: every time_usec unique
    const irpos_msgs::msg::BodyState m = sample(stamp);
    written[static_cast<std::uint64_t>(stamp / 1000)] = common::steadyNowNs();
    writer.write(m);
    next += period;
    drain(next);
  }
  drain(std::chrono::steady_clock::now() + std::chrono::milliseconds(300));
  ::kill(child, SIGINT);
  int status = 0;
  ::waitpid(child, &status, 0);
  ::close(wire.fd);
  if (!wire.link.empty()) fs::remove(wire.link);

  nlohmann::json out = {{"transport", transport},
                        {"what",
                         "BodyState write() in this process -> ODOMETRY bytes read at the "
                         "far end of the link"},
                        {"written", o.samples},
                        {"samples", latencies_us.size()}};
  if (wire.can) {
    out["can_frames"] = can_frames;
    out["broken_transfer_frames"] = tunnel.dropped();
  }
  out["fix_to_wire"] = percentiles(latencies_us);
  std::ifstream in(report);
  if (in) out["link_only"] = nlohmann::json::parse(in);  // listener take -> write() returned
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  o.exe = (fs::path(argv[0]).parent_path() / "irpos-mavlink").string();
  CLI::App cli{"irpos-mavlink-bench: fix -> bytes on the wire latency of irpos-mavlink"};
  cli.add_option("--exe", o.exe, "irpos-mavlink to run (default: beside this binary)");
  cli.add_option("--samples", o.samples, "BodyState samples per transport")
      ->check(CLI::Range(10, 1000000));
  cli.add_option("--rate-hz", o.rate_hz, "BodyState rate")->check(CLI::Range(1.0, 1000.0));
  cli.add_option("--domain-id", o.domain, "DDS domain (0: one from the pid)")
      ->check(CLI::Range(0, 232));
  cli.add_option("--transport", o.transports,
                 "udp, serial, both (udp and serial) or dronecan (needs AF_CAN: run it in "
                 "user-mode-linux, docs/benchmarks.md)")
      ->check(CLI::IsMember({"udp", "serial", "both", "dronecan"}));
  cli.add_option("--can-interface", o.can_interface, "dronecan: the SocketCAN interface")
      ->capture_default_str();
  CLI11_PARSE(cli, argc, argv);
  if (o.domain == 0) o.domain = 1 + static_cast<int>(getpid() % 200);
  const fs::path dir =
      fs::temp_directory_path() / ("irpos-mavlink-bench-" + std::to_string(getpid()));
  fs::create_directories(dir);
  int rc = 0;
  try {
    for (const std::string t : {"udp", "serial", "dronecan"}) {
      const bool both = o.transports == "both" && t != "dronecan";  // both: udp and serial
      if (o.transports != t && !both) continue;
      std::printf("%s\n", run(o, t, dir).dump().c_str());
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "irpos-mavlink-bench: %s (logs in %s)\n", e.what(), dir.c_str());
    return 1;
  }
  fs::remove_all(dir);
  return rc;
}
