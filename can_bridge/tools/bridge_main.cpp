// irpos-can-bridge: irpos/fix from DDS -> CAN frames on SocketCAN, status/heartbeat frames with
// the failsafe state, irpos/can_status on DDS at 1 Hz. Thin: config, bridge, socket and DDS
// link are the irpos_can_bridge library; this wires them, runs the CAN thread, handles signals.
#include <pthread.h>
#include <signal.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstring>
#include <thread>

#include "irpos/can/can_log_socket.hpp"
#include "irpos/can/config.hpp"
#include "irpos/can/dds_link.hpp"
#include "irpos/can/socketcan.hpp"
#include "irpos/common/clock.hpp"
#include "irpos/common/exit_codes.hpp"
#include "irpos/common/latency_report.hpp"
#include "irpos/common/stop_signals.hpp"
#include "irpos/dds/participant.hpp"

#ifndef IRPOS_VERSION
#define IRPOS_VERSION "unknown"
#endif

namespace {

using namespace irpos;

// What --latency-report measures.
constexpr const char* kLatencyWhat =
    "DDS sample taken in the listener -> write() of the fix's last CAN frame returned";

using common::kExitBadConfig;
constexpr int kExitNoAfCan = common::kExitCannotRun;

}  // namespace

int main(int argc, char** argv) {
  // Before any thread: SIGPIPE ignored (a closed log pipe must not stop the CAN frames), and
  // every stop signal (INT TERM HUP QUIT USR1 USR2) left to the sigtimedwait loop below.
  const sigset_t signals = common::blockStopSignals();
  CLI::App cli{
      "irpos-can-bridge: rt/irpos/fix (DDS) -> CAN frames of can_bridge/irpos.dbc on "
      "SocketCAN, status frames with the failsafe state, rt/irpos/can_status at 1 Hz"};
  std::string config_path;
  can::BridgeOverrides overrides;
  can::addBridgeOptions(cli, config_path, overrides);
  std::string latency_report;
  cli.add_option(
      "--latency-report", latency_report,
      "at exit, write receive -> write() latency percentiles as JSON here ('-': stdout)");
  std::string can_log;
  cli.add_option("--can-log", can_log,
                 "write the CAN frames to this file in candump -L format instead of SocketCAN "
                 "(tests, dry runs on hosts without CAN)");
  cli.set_version_flag("--version", IRPOS_VERSION);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : kExitBadConfig;
  }

  can::BridgeConfig config;
  try {
    if (!config_path.empty()) config = can::loadBridgeConfig(config_path);
    can::applyOverrides(config, overrides);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitBadConfig;
  }
  const auto problems = can::validate(config);
  if (!problems.empty()) {
    for (const auto& p : problems) spdlog::error("config: {}", p);
    return kExitBadConfig;
  }
  spdlog::set_level(spdlog::level::from_str(config.log_level));

  // The XML profiles and DDS Security: every enclave file checked now, so a bad one is a named
  // config error.
  const std::optional<dds::security::Plan> security = dds::prepareDdsLogged(config.dds, "bridge");
  if (!security) return kExitBadConfig;

  // No AF_CAN at all is a kernel without SocketCAN: no retry can help, say so and stop. A
  // missing or down interface is retried with backoff by the bridge instead.
  std::string af_can_error;
  if (can_log.empty() && !can::kernelHasAfCan(af_can_error)) {
    spdlog::error("{}", af_can_error);
    return kExitNoAfCan;
  }

  can::BridgeOptions options = can::toBridgeOptions(config);
  options.record_latency = !latency_report.empty();
  can::FixSlot slot;
  std::unique_ptr<can::CanSocket> socket;
  if (can_log.empty()) {
    socket = std::make_unique<can::SocketCan>(config.can.interface_name);
  } else {
    socket = std::make_unique<can::CanLogSocket>(can_log, config.can.interface_name);
  }
  can::Bridge bridge(options, std::move(socket), slot, common::steadyNowNs);

  can::DdsLinkConfig dc;
  dc.participant = dds::participantConfig(config.dds, *security, dc.participant.name);
  dc.ns = config.dds.ns;
  dc.vehicle = config.dds.vehicle;
  dc.fix_deadline_s = config.bridge.stale_timeout_ms * 1e-3;
  dc.fix_lease_s = config.bridge.stale_timeout_ms * 1e-3;
  std::unique_ptr<can::DdsLink> link;
  try {
    link = std::make_unique<can::DdsLink>(dc, slot);
  } catch (const std::exception& e) {
    return dds::reportDdsFailure(e);
  }

  std::thread can_thread([&] {
    while (!slot.stopped()) {
      const std::uint64_t seen = slot.events();
      const std::int64_t next = bridge.step();
      if (bridge.counters().fatal) break;
      slot.waitUntil(next, seen);
    }
  });
  spdlog::info(
      "irpos-can-bridge {}: {} -> CAN {} (base 0x{:x}{}), status on {}, domain {}, DDS Security {}",
      IRPOS_VERSION, link->topics().fix, config.can.interface_name, config.can.base_id,
      config.can.extended_ids ? ", 29-bit" : "", link->topics().can_status, config.dds.domain_id,
      dds::securitySummary(*security));

  // This thread: signals, and the status topic once a second.
  const std::int64_t started = common::steadyNowNs();
  int exit_code = 0;
  for (;;) {
    const timespec period{1, 0};
    const int sig = sigtimedwait(&signals, nullptr, &period);
    const can::BridgeCounters c = bridge.counters();
    const std::int64_t now = common::steadyNowNs();
    link->publishStatus(
        c, {config.can.interface_name, static_cast<double>(now - started) * 1e-9, now});
    if (c.fatal) {
      spdlog::error("stopping: {}", c.last_error);
      exit_code = kExitNoAfCan;
      break;
    }
    if (sig > 0) {
      spdlog::info("signal {} ({}): stopping", sig, strsignal(sig));
      break;
    }
  }
  slot.stop();
  can_thread.join();
  const can::BridgeCounters c = bridge.counters();
  const can::WriterTrust trust = link->trust();
  link.reset();
  spdlog::info(
      "stopped: {} fixes received, {} sent, {} dropped, {} skipped, {} frames, {} reconnects, "
      "{} error frames, {} refused from {} other fix writers",
      c.fixes_received, c.fixes_sent, c.fixes_dropped, c.fixes_skipped, c.frames_sent, c.reconnects,
      c.error_frames, trust.refused_samples, trust.foreign_seen);
  if (!latency_report.empty() &&
      !common::writeLatencyReport(latency_report, bridge.latencies(), kLatencyWhat)) {
    spdlog::error("cannot write the latency report to '{}'", latency_report);
    return 1;
  }
  return exit_code;
}
