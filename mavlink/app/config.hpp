// Configuration of irpos-mavlink: one YAML file (mavlink/irpos-mavlink.yaml lists every key with
// its default), CLI flags on top, validate() naming every bad key and value (exit code 2).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "irpos/dds/dds_settings.hpp"
#include "irpos/mavlink/dronecan_transport.hpp"
#include "irpos/mavlink/link.hpp"
#include "irpos/mavlink/serial.hpp"
#include "irpos/mavlink/udp.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace irpos::mavlink {

struct MavlinkSettings {
  int system_id = 1;                    // ours: the vehicle's system id (1..255)
  int component_id = kMavCompIdVio;     // 197, MAV_COMP_ID_VISUAL_INERTIAL_ODOMETRY (1..255)
  std::string message = "odometry";     // odometry | vision_position_estimate
  double max_rate_hz = 50;              // positions per second at most (newest wins), 0: every fix
  int stale_timeout_ms = 200;           // no estimate for longer: positions stop
  double heartbeat_hz = 1;              // HEARTBEAT rate
  double timesync_hz = 1;               // our TIMESYNC requests per second, 0: none
  int timesync_max_rtt_ms = 50;         // slower TIMESYNC round trips are not used
  std::string time_base = "local";      // local | flight_controller
  bool gps_origin_enable = false;       // send SET_GPS_GLOBAL_ORIGIN
  double gps_origin_latitude_deg = 0;   // WGS84
  double gps_origin_longitude_deg = 0;  // WGS84
  double gps_origin_altitude_m = 0;     // above mean sea level
};

struct TransportSettings {
  std::string type = "udp";                    // a row of transports.hpp: udp | serial | dronecan
  std::string udp_bind = "0.0.0.0:14540";      // local address:port ("0.0.0.0:0": any port)
  std::string udp_remote;                      // host:port every frame goes to; empty: only answer
  std::string serial_device = "/dev/ttyAMA0";  // serial device path
  int serial_baud = 921600;                    // bits per second
  std::string can_interface = "can0";          // dronecan: SocketCAN interface
  int can_node_id = 100;                       // dronecan: our node id (1..127, unique on the bus)
  int can_target_node = 10;                    // dronecan: the flight controller's node id
  int can_serial_id = 0;     // dronecan: tunnel index on the FC (CAN_D1_UC_S1_IDX), 0..15
  int reopen_min_ms = 100;   // first reopen backoff
  int reopen_max_ms = 2000;  // backoff doubles up to this
};

struct MavlinkConfig {
  MavlinkSettings mavlink;
  TransportSettings transport;
  dds::DdsSettings dds;            // the same `dds` keys as irpos-service's
  std::string log_level = "info";  // trace, debug, info, warn, error
};

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

MavlinkConfig parseMavlinkConfig(const std::string& yaml, const std::string& name = "<config>");
MavlinkConfig loadMavlinkConfig(const std::string& path);

// CLI flags that override the file; unset fields leave the config as it is.
struct MavlinkOverrides {
  std::optional<std::string> transport;
  std::optional<std::string> udp_bind;
  std::optional<std::string> udp_remote;
  std::optional<std::string> serial_device;
  std::optional<int> serial_baud;
  std::optional<std::string> message;
  std::optional<double> max_rate_hz;
  std::optional<int> stale_timeout_ms;
  dds::DdsOverrides dds;
  std::optional<std::string> log_level;
};
void applyOverrides(MavlinkConfig& config, const MavlinkOverrides& overrides);
void addMavlinkOptions(CLI::App& app, std::string& config_path, MavlinkOverrides& overrides);

// Every problem, e.g. "mavlink.max_rate_hz: 500 is out of range ..."; empty if usable.
std::vector<std::string> validate(const MavlinkConfig& config);

// For a validated config.
LinkOptions toLinkOptions(const MavlinkConfig& config);
UdpOptions toUdpOptions(const MavlinkConfig& config);
SerialOptions toSerialOptions(const MavlinkConfig& config);
DroneCanOptions toDroneCanOptions(const MavlinkConfig& config);
// "rt/[<vehicle>/]<namespace>/body".
std::string bodyTopic(const MavlinkConfig& config);

}  // namespace irpos::mavlink
