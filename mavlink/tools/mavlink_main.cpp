// irpos-mavlink: the body estimate rt/[vehicle/]irpos/body (DDS) -> MAVLink external vision
// (ODOMETRY or VISION_POSITION_ESTIMATE, HEARTBEAT, TIMESYNC) on UDP or a serial port. Thin:
// config, link, transports are irpos_mavlink and app/; this wires them, runs the link thread
// (poll on the slot's eventfd and the transport) and handles signals.
#include <poll.h>
#include <signal.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <thread>

#include "config.hpp"
#include "dds_body.hpp"
#include "irpos/common/clock.hpp"
#include "irpos/common/exit_codes.hpp"
#include "irpos/common/latency_report.hpp"
#include "irpos/common/stop_signals.hpp"
#include "irpos/dds/participant.hpp"
#include "transports.hpp"

#ifndef IRPOS_VERSION
#define IRPOS_VERSION "unknown"
#endif

namespace {

using namespace irpos;

// What --latency-report measures.
constexpr const char* kLatencyWhat =
    "DDS sample taken in the listener -> write() of its MAVLink frame returned";
using common::kExitBadConfig;

// Sleeps until `deadline_ns` (steady) or until the slot or the transport has something.
void waitForWork(const mavlink::BodySlot& slot, const mavlink::Link& link,
                 std::int64_t deadline_ns) {
  const std::int64_t wait_ns = deadline_ns - common::steadyNowNs();
  if (wait_ns <= 0) return;
  pollfd fds[2] = {{slot.wakeFd(), POLLIN, 0}, {link.transport().pollFd(), POLLIN, 0}};
  const int count = fds[1].fd >= 0 ? 2 : 1;
  const auto ms = static_cast<int>(std::min<std::int64_t>((wait_ns + 999'999) / 1'000'000, 1000));
  ::poll(fds, static_cast<nfds_t>(count), ms);
}

}  // namespace

int main(int argc, char** argv) {
  const sigset_t signals = common::blockStopSignals();
  CLI::App cli{
      "irpos-mavlink: rt/irpos/body (DDS) -> MAVLink 2 external vision (ODOMETRY or "
      "VISION_POSITION_ESTIMATE, HEARTBEAT, TIMESYNC) on UDP, a serial port or DroneCAN"};
  std::string config_path;
  mavlink::MavlinkOverrides overrides;
  mavlink::addMavlinkOptions(cli, config_path, overrides);
  std::string latency_report;
  cli.add_option("--latency-report", latency_report,
                 "at exit, write receive -> write() latency percentiles as JSON here ('-': "
                 "stdout)");
  cli.set_version_flag("--version", IRPOS_VERSION);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : kExitBadConfig;
  }

  mavlink::MavlinkConfig config;
  try {
    if (!config_path.empty()) config = mavlink::loadMavlinkConfig(config_path);
    mavlink::applyOverrides(config, overrides);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitBadConfig;
  }
  const auto problems = mavlink::validate(config);
  if (!problems.empty()) {
    for (const auto& p : problems) spdlog::error("config: {}", p);
    return kExitBadConfig;
  }
  spdlog::set_level(spdlog::level::from_str(config.log_level));
  // The XML profiles and DDS Security: every enclave file checked now, so a bad one is a named
  // config error.
  const std::optional<dds::security::Plan> security = dds::prepareDdsLogged(config.dds, "mavlink");
  if (!security) return kExitBadConfig;

  mavlink::LinkOptions options = mavlink::toLinkOptions(config);
  options.record_latency = !latency_report.empty();
  std::unique_ptr<mavlink::Transport> transport =
      mavlink::findTransport(config.transport.type)->make(config, {IRPOS_VERSION});  // validated
  const std::string where = transport->describe();
  mavlink::BodySlot slot;
  mavlink::Link link(options, std::move(transport), slot, common::steadyNowNs, common::systemNowNs);

  const dds::ParticipantConfig pc = dds::participantConfig(config.dds, *security, "irpos_mavlink");
  const std::string topic = mavlink::bodyTopic(config);
  std::unique_ptr<mavlink::DdsBodyReader> reader;
  try {
    reader = std::make_unique<mavlink::DdsBodyReader>(pc, topic, slot);
  } catch (const std::exception& e) {
    return dds::reportDdsFailure(e);
  }

  std::thread link_thread([&] {
    while (!slot.stopped()) {
      slot.clearWake();  // before step(): a put() during the step wakes the next wait
      const std::int64_t next = link.step();
      waitForWork(slot, link, next);
    }
  });
  spdlog::info(
      "irpos-mavlink {}: {} -> MAVLink {} on {}, system {} component {}, domain {}, "
      "DDS Security {}",
      IRPOS_VERSION, topic, config.mavlink.message, where, config.mavlink.system_id,
      config.mavlink.component_id, config.dds.domain_id, dds::securitySummary(*security));

  for (;;) {
    const timespec period{1, 0};
    const int sig = sigtimedwait(&signals, nullptr, &period);
    if (sig > 0) {
      spdlog::info("signal {} ({}): stopping", sig, strsignal(sig));
      break;
    }
  }
  slot.stop();
  link_thread.join();
  reader.reset();
  const mavlink::LinkCounters c = link.counters();
  spdlog::info(
      "stopped: {} estimates received, {} positions sent, {} invalid, {} dropped, {} "
      "heartbeats, {} TIMESYNC answered, {} frames in ({} bad CRC), {} reconnects, {} writes "
      "refused (queue full)",
      c.samples_received, c.positions_sent, c.samples_invalid, c.positions_dropped,
      c.heartbeats_sent, c.timesync_answered, c.frames_received, c.bad_crc, c.reconnects,
      c.queue_full);
  if (!latency_report.empty() &&
      !common::writeLatencyReport(latency_report, link.latencies(), kLatencyWhat)) {
    spdlog::error("cannot write the latency report to '{}'", latency_report);
    return 1;
  }
  return 0;
}
