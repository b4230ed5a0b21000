// Configuration of irpos-can-bridge: one YAML file (can_bridge/irpos-can-bridge.yaml lists every
// key with its default), CLI flags on top, validate() naming every bad key and value.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "irpos/can/bridge.hpp"
#include "irpos/dds/dds_settings.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace irpos::can {

struct CanSettings {
  std::string interface_name = "can0";  // YAML `interface`: SocketCAN interface
  long long base_id = 0x300;            // identifier of the position frame; +1..+3 follow
  bool extended_ids = false;            // 29-bit identifiers
  int tx_pending_fixes = 4;             // fixes kept while the TX queue is full (1..64)
};

struct BridgeSettings {
  double max_rate_hz = 0;      // at most this many fixes per second on CAN, 0: every fix
  int stale_timeout_ms = 100;  // no fix for longer (or publisher lost): status says STALE
  double heartbeat_hz = 10;    // status frame rate, also without fixes
};

struct BridgeConfig {
  CanSettings can;                 // the CAN side
  BridgeSettings bridge;           // rates and failsafe
  dds::DdsSettings dds;            // the DDS side: the same `dds` keys as irpos-service's
  std::string log_level = "info";  // trace, debug, info, warn, error
};

// Unreadable file, unknown key or wrongly typed value; one line per problem naming the key.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A CAN identifier written as decimal or 0x hex; nullopt if it is neither.
std::optional<long long> parseCanId(const std::string& text);

BridgeConfig parseBridgeConfig(const std::string& yaml, const std::string& name = "<config>");
BridgeConfig loadBridgeConfig(const std::string& path);

// CLI flags that override the file; unset fields leave the config as it is.
struct BridgeOverrides {
  std::optional<std::string> interface_name;
  std::optional<long long> base_id;
  std::optional<bool> extended_ids;
  std::optional<int> tx_pending_fixes;
  std::optional<double> max_rate_hz;
  std::optional<int> stale_timeout_ms;
  std::optional<double> heartbeat_hz;
  dds::DdsOverrides dds;
  std::optional<std::string> log_level;
};
void applyOverrides(BridgeConfig& config, const BridgeOverrides& overrides);
// -c/--config and one flag per BridgeOverrides field (--interface, --base-id, ...).
void addBridgeOptions(CLI::App& app, std::string& config_path, BridgeOverrides& overrides);

// Every problem, e.g. "bridge.heartbeat_hz: 0 is out of range 1..100"; empty if usable.
std::vector<std::string> validate(const BridgeConfig& config);

// The bridge's options for a validated config.
BridgeOptions toBridgeOptions(const BridgeConfig& config);

}  // namespace irpos::can
