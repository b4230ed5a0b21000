// Table-driven YAML reading (irpos/yaml/table.hpp), as irpos-can-bridge's config.
#include "config.hpp"

#include <net/if.h>
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <set>
#include <sstream>

#include "irpos/common/excerpt.hpp"
#include "irpos/yaml/table.hpp"
#include "transports.hpp"

namespace irpos::mavlink {
namespace {

using yaml::Errors;
using yaml::scalar;
using yaml::section;
using yaml::Table;

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

const std::set<std::string> kLogLevels{"trace", "debug", "info", "warn", "error"};

std::int64_t periodNs(double hz) {
  return static_cast<std::int64_t>(std::llround(1e9 / hz));
}

}  // namespace

MavlinkConfig parseMavlinkConfig(const std::string& yaml, const std::string& name) {
  MavlinkConfig c;
  Errors errors;
  MavlinkSettings& m = c.mavlink;
  const Table gps{{"enable", scalar(m.gps_origin_enable, errors)},
                  {"latitude_deg", scalar(m.gps_origin_latitude_deg, errors)},
                  {"longitude_deg", scalar(m.gps_origin_longitude_deg, errors)},
                  {"altitude_m", scalar(m.gps_origin_altitude_m, errors)}};
  const Table mavlink{{"system_id", scalar(m.system_id, errors)},
                      {"component_id", scalar(m.component_id, errors)},
                      {"message", scalar(m.message, errors)},
                      {"max_rate_hz", scalar(m.max_rate_hz, errors)},
                      {"stale_timeout_ms", scalar(m.stale_timeout_ms, errors)},
                      {"heartbeat_hz", scalar(m.heartbeat_hz, errors)},
                      {"timesync_hz", scalar(m.timesync_hz, errors)},
                      {"timesync_max_rtt_ms", scalar(m.timesync_max_rtt_ms, errors)},
                      {"time_base", scalar(m.time_base, errors)},
                      {"gps_origin", section(gps, errors)}};
  TransportSettings& t = c.transport;
  const Table udp{{"bind", scalar(t.udp_bind, errors)}, {"remote", scalar(t.udp_remote, errors)}};
  const Table serial{{"device", scalar(t.serial_device, errors)},
                     {"baud", scalar(t.serial_baud, errors)}};
  const Table dronecan{{"interface", scalar(t.can_interface, errors)},
                       {"node_id", scalar(t.can_node_id, errors)},
                       {"target_node", scalar(t.can_target_node, errors)},
                       {"serial_id", scalar(t.can_serial_id, errors)}};
  const Table transport{{"type", scalar(t.type, errors)},
                        {"dronecan", section(dronecan, errors)},
                        {"udp", section(udp, errors)},
                        {"serial", section(serial, errors)},
                        {"reopen_min_ms", scalar(t.reopen_min_ms, errors)},
                        {"reopen_max_ms", scalar(t.reopen_max_ms, errors)}};
  const Table top{{"mavlink", section(mavlink, errors)},
                  {"transport", section(transport, errors)},
                  {"dds", section(dds::ddsSettingsRows(c.dds, errors), errors)},
                  {"log_level", scalar(c.log_level, errors)}};
  const std::string problems = yaml::readDocument(yaml, name, top, errors);
  if (!problems.empty()) throw ConfigError(problems);
  return c;
}

MavlinkConfig loadMavlinkConfig(const std::string& path) {
  return parseMavlinkConfig(yaml::readConfigFile<ConfigError>(path), path);
}

void applyOverrides(MavlinkConfig& c, const MavlinkOverrides& o) {
  const auto set = [](auto& field, const auto& value) {
    if (value) field = *value;
  };
  set(c.transport.type, o.transport);
  set(c.transport.udp_bind, o.udp_bind);
  set(c.transport.udp_remote, o.udp_remote);
  set(c.transport.serial_device, o.serial_device);
  set(c.transport.serial_baud, o.serial_baud);
  set(c.mavlink.message, o.message);
  set(c.mavlink.max_rate_hz, o.max_rate_hz);
  set(c.mavlink.stale_timeout_ms, o.stale_timeout_ms);
  dds::applyDdsOverrides(c.dds, o.dds);
  set(c.log_level, o.log_level);
}

void addMavlinkOptions(CLI::App& app, std::string& config_path, MavlinkOverrides& o) {
  app.add_option("-c,--config", config_path, "YAML config file (see mavlink/irpos-mavlink.yaml)");
  app.add_option("--transport", o.transport, transportNames() + " (transport.type)");
  app.add_option("--udp-bind", o.udp_bind, "local address:port (transport.udp.bind)");
  app.add_option("--udp-remote", o.udp_remote, "host:port to send to (transport.udp.remote)");
  app.add_option("--serial", o.serial_device, "serial device (transport.serial.device)");
  app.add_option("--baud", o.serial_baud, "serial baud rate (transport.serial.baud)");
  app.add_option("--message", o.message, "odometry or vision_position_estimate (mavlink.message)");
  app.add_option("--max-rate", o.max_rate_hz,
                 "positions per second at most, 0: all "
                 "(mavlink.max_rate_hz)");
  app.add_option("--stale-timeout-ms", o.stale_timeout_ms,
                 "no estimate for longer: positions stop (mavlink.stale_timeout_ms)");
  dds::addDdsOptions(app, o.dds);
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error (log_level)");
}

std::vector<std::string> validate(const MavlinkConfig& c) {
  std::vector<std::string> e;
  const auto range = [&e](const std::string& key, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi)) {
      e.push_back(key + ": " + fmt(v) + " is out of range " + fmt(lo) + ".." + fmt(hi));
    }
  };
  const MavlinkSettings& m = c.mavlink;
  range("mavlink.system_id", m.system_id, 1, 255);
  range("mavlink.component_id", m.component_id, 1, 255);
  if (m.message != "odometry" && m.message != "vision_position_estimate") {
    e.push_back("mavlink.message: " + common::quoteValue(m.message) +
                " is not odometry or vision_position_estimate");
  }
  if (!(m.max_rate_hz == 0 || (m.max_rate_hz >= 1 && m.max_rate_hz <= 1000))) {
    e.push_back("mavlink.max_rate_hz: " + fmt(m.max_rate_hz) +
                " must be 0 (every fix) or in 1..1000");
  }
  // The service offers a 100 ms deadline and liveliness lease on the body topic; the link
  // requests its stale timeout for both, and DDS matches only if it requests no less.
  range("mavlink.stale_timeout_ms", m.stale_timeout_ms, 100, 10000);
  range("mavlink.heartbeat_hz", m.heartbeat_hz, 0.2, 10);
  if (!(m.timesync_hz == 0 || (m.timesync_hz >= 0.1 && m.timesync_hz <= 50))) {
    e.push_back("mavlink.timesync_hz: " + fmt(m.timesync_hz) + " must be 0 (none) or in 0.1..50");
  }
  range("mavlink.timesync_max_rtt_ms", m.timesync_max_rtt_ms, 1, 1000);
  if (m.time_base != "local" && m.time_base != "flight_controller") {
    e.push_back("mavlink.time_base: " + common::quoteValue(m.time_base) +
                " is not local or flight_controller");
  }
  if (m.time_base == "flight_controller" && m.timesync_hz == 0) {
    e.push_back("mavlink.time_base: flight_controller needs TIMESYNC (mavlink.timesync_hz > 0)");
  }
  if (m.gps_origin_enable) {
    range("mavlink.gps_origin.latitude_deg", m.gps_origin_latitude_deg, -90, 90);
    range("mavlink.gps_origin.longitude_deg", m.gps_origin_longitude_deg, -180, 180);
    range("mavlink.gps_origin.altitude_m", m.gps_origin_altitude_m, -1000, 10000);
  }

  const TransportSettings& t = c.transport;
  // Each link checks its own keys (transports.hpp); the others' keys are not used.
  if (const TransportKind* kind = findTransport(t.type)) {
    kind->check(t, e);
  } else {
    e.push_back("transport.type: " + common::quoteValue(t.type) + " is not " + transportNames());
  }
  range("transport.reopen_min_ms", t.reopen_min_ms, 10, 60000);
  range("transport.reopen_max_ms", t.reopen_max_ms, t.reopen_min_ms, 60000);

  for (std::string& p : dds::validateDdsSettings(c.dds)) e.push_back(std::move(p));
  if (!kLogLevels.count(c.log_level)) {
    e.push_back("log_level: " + common::quoteValue(c.log_level) +
                " is not one of trace, debug, info, warn, error");
  }
  return common::capProblems(std::move(e));
}

LinkOptions toLinkOptions(const MavlinkConfig& c) {
  const MavlinkSettings& m = c.mavlink;
  LinkOptions o;
  o.system_id = static_cast<std::uint8_t>(m.system_id);
  o.component_id = static_cast<std::uint8_t>(m.component_id);
  o.message = m.message == "vision_position_estimate" ? PositionMessage::VisionPositionEstimate
                                                      : PositionMessage::Odometry;
  o.min_interval_ns = m.max_rate_hz > 0 ? periodNs(m.max_rate_hz) : 0;
  o.stale_timeout_ns = static_cast<std::int64_t>(m.stale_timeout_ms) * 1'000'000;
  o.heartbeat_period_ns = periodNs(m.heartbeat_hz);
  o.timesync_period_ns = m.timesync_hz > 0 ? periodNs(m.timesync_hz) : 0;
  o.timesync.max_round_trip_ns = static_cast<std::int64_t>(m.timesync_max_rtt_ms) * 1'000'000;
  o.time_base = m.time_base == "flight_controller" ? TimeBase::FlightController : TimeBase::Local;
  if (m.gps_origin_enable) {
    o.gps_origin =
        GpsOrigin{m.gps_origin_latitude_deg, m.gps_origin_longitude_deg, m.gps_origin_altitude_m};
  }
  o.reopen_min_ns = static_cast<std::int64_t>(c.transport.reopen_min_ms) * 1'000'000;
  o.reopen_max_ns = static_cast<std::int64_t>(c.transport.reopen_max_ms) * 1'000'000;
  return o;
}

UdpOptions toUdpOptions(const MavlinkConfig& c) {
  UdpOptions o;
  const std::size_t colon = c.transport.udp_bind.rfind(':');
  o.bind_host = c.transport.udp_bind.substr(0, colon);
  o.bind_port = std::stoi(c.transport.udp_bind.substr(colon + 1));
  std::string why;
  if (!c.transport.udp_remote.empty()) o.remote = parseUdpEndpoint(c.transport.udp_remote, why);
  return o;
}

DroneCanOptions toDroneCanOptions(const MavlinkConfig& c) {
  DroneCanOptions o;
  o.interface_name = c.transport.can_interface;
  o.node_id = static_cast<std::uint8_t>(c.transport.can_node_id);
  o.target_node = static_cast<std::uint8_t>(c.transport.can_target_node);
  o.serial_id = static_cast<std::int8_t>(c.transport.can_serial_id);
  return o;
}

SerialOptions toSerialOptions(const MavlinkConfig& c) {
  return {c.transport.serial_device, c.transport.serial_baud};
}

std::string bodyTopic(const MavlinkConfig& c) {
  return "rt/" + (c.dds.vehicle.empty() ? std::string() : c.dds.vehicle + "/") + c.dds.ns + "/body";
}

}  // namespace irpos::mavlink
