// Table-driven YAML reading (irpos/yaml/table.hpp), as irpos-service's config.
#include "irpos/can/config.hpp"

#include <net/if.h>
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <set>
#include <sstream>

#include "irpos/common/excerpt.hpp"
#include "irpos/dds/topics.hpp"
#include "irpos/yaml/table.hpp"

namespace irpos::can {
namespace {

using yaml::Errors;
using yaml::Handler;
using yaml::scalar;
using yaml::section;
using yaml::Table;

Handler identifier(long long& out, Errors& errors) {
  return [&out, &errors](const YAML::Node& n, const std::string& key) {
    const std::optional<long long> v = n.IsScalar() ? parseCanId(n.Scalar()) : std::nullopt;
    if (!v) {
      errors.push_back(key + ": expected an identifier (decimal or 0x hex), got " +
                       yaml::describe(n));
      return;
    }
    out = *v;
  };
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

const std::set<std::string> kLogLevels{"trace", "debug", "info", "warn", "error"};

}  // namespace

std::optional<long long> parseCanId(const std::string& s) {
  const bool hex = s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X');
  const std::string digits = hex ? s.substr(2) : s;
  if (digits.empty() || digits.size() > 12) return std::nullopt;
  for (const char c : digits) {
    if (!(std::isdigit(static_cast<unsigned char>(c)) ||
          (hex && std::isxdigit(static_cast<unsigned char>(c))))) {
      return std::nullopt;
    }
  }
  return std::stoll(digits, nullptr, hex ? 16 : 10);
}

BridgeConfig parseBridgeConfig(const std::string& yaml, const std::string& name) {
  BridgeConfig c;
  Errors errors;
  const Table can{{"interface", scalar(c.can.interface_name, errors)},
                  {"base_id", identifier(c.can.base_id, errors)},
                  {"extended_ids", scalar(c.can.extended_ids, errors)},
                  {"tx_pending_fixes", scalar(c.can.tx_pending_fixes, errors)}};
  const Table bridge{{"max_rate_hz", scalar(c.bridge.max_rate_hz, errors)},
                     {"stale_timeout_ms", scalar(c.bridge.stale_timeout_ms, errors)},
                     {"heartbeat_hz", scalar(c.bridge.heartbeat_hz, errors)}};
  const Table top{{"can", section(can, errors)},
                  {"bridge", section(bridge, errors)},
                  {"dds", section(dds::ddsSettingsRows(c.dds, errors), errors)},
                  {"log_level", scalar(c.log_level, errors)}};
  const std::string problems = yaml::readDocument(yaml, name, top, errors);
  if (!problems.empty()) throw ConfigError(problems);
  return c;
}

BridgeConfig loadBridgeConfig(const std::string& path) {
  return parseBridgeConfig(yaml::readConfigFile<ConfigError>(path), path);
}

void applyOverrides(BridgeConfig& c, const BridgeOverrides& o) {
  const auto set = [](auto& field, const auto& value) {
    if (value) field = *value;
  };
  set(c.can.interface_name, o.interface_name);
  set(c.can.base_id, o.base_id);
  set(c.can.extended_ids, o.extended_ids);
  set(c.can.tx_pending_fixes, o.tx_pending_fixes);
  set(c.bridge.max_rate_hz, o.max_rate_hz);
  set(c.bridge.stale_timeout_ms, o.stale_timeout_ms);
  set(c.bridge.heartbeat_hz, o.heartbeat_hz);
  dds::applyDdsOverrides(c.dds, o.dds);
  set(c.log_level, o.log_level);
}

void addBridgeOptions(CLI::App& app, std::string& config_path, BridgeOverrides& o) {
  app.add_option("-c,--config", config_path,
                 "YAML config file (see can_bridge/irpos-can-bridge.yaml)");
  app.add_option("-i,--interface", o.interface_name, "SocketCAN interface (can.interface)");
  app.add_option_function<std::string>(
      "--base-id",
      [&o](const std::string& s) {
        const std::optional<long long> v = parseCanId(s);
        if (!v) {
          throw CLI::ValidationError("--base-id",
                                     common::quoteValue(s) + " is not decimal or 0x hex");
        }
        o.base_id = *v;
      },
      "identifier of the position frame, decimal or 0x hex (can.base_id)");
  app.add_flag_callback(
      "--extended-ids", [&o] { o.extended_ids = true; }, "29-bit identifiers (can.extended_ids)");
  app.add_option("--tx-pending-fixes", o.tx_pending_fixes,
                 "fixes kept while the TX queue is full (can.tx_pending_fixes)");
  app.add_option("--max-rate", o.max_rate_hz,
                 "fixes per second at most, 0: all (bridge.max_rate_hz)");
  app.add_option("--stale-timeout-ms", o.stale_timeout_ms,
                 "no fix for longer: STALE (bridge.stale_timeout_ms)");
  app.add_option("--heartbeat-hz", o.heartbeat_hz, "status frame rate (bridge.heartbeat_hz)");
  dds::addDdsOptions(app, o.dds);
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error (log_level)");
}

std::vector<std::string> validate(const BridgeConfig& c) {
  std::vector<std::string> e;
  const auto range = [&e](const std::string& key, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi)) {
      e.push_back(key + ": " + fmt(v) + " is out of range " + fmt(lo) + ".." + fmt(hi));
    }
  };
  const std::string& ifname = c.can.interface_name;
  if (ifname.empty() || ifname.size() >= IFNAMSIZ ||
      ifname.find_first_of("/ \t\r\n:") != std::string::npos) {
    e.push_back("can.interface: " + common::quoteValue(ifname) + " is not an interface name (1.." +
                std::to_string(IFNAMSIZ - 1) + " characters, no '/', ':' or spaces)");
  }
  const long long max_base = c.can.extended_ids ? 0x1FFFFFFF - 4 : 0x7FF - 4;  // base + 0..4
  if (c.can.base_id < 0 || c.can.base_id > max_base) {
    std::ostringstream s;
    s << "can.base_id: 0x" << std::hex << c.can.base_id << " is out of range 0x0..0x" << max_base
      << (c.can.extended_ids ? " (base + 4 must fit 29 bits)"
                             : " (base + 4 must fit 11 bits; can.extended_ids for 29)");
    e.push_back(s.str());
  }
  range("can.tx_pending_fixes", c.can.tx_pending_fixes, 1, 64);
  if (!(c.bridge.max_rate_hz == 0 || (c.bridge.max_rate_hz >= 1 && c.bridge.max_rate_hz <= 1000))) {
    e.push_back("bridge.max_rate_hz: " + fmt(c.bridge.max_rate_hz) +
                " must be 0 (every fix) or in 1..1000");
  }
  // The service offers a 100 ms deadline and liveliness lease; the bridge requests its stale
  // timeout for both, and DDS matches a reader only if it requests no less than is offered.
  range("bridge.stale_timeout_ms", c.bridge.stale_timeout_ms, 100, 10000);
  range("bridge.heartbeat_hz", c.bridge.heartbeat_hz, 1, 100);
  for (std::string& p : dds::validateDdsSettings(c.dds)) e.push_back(std::move(p));
  if (!kLogLevels.count(c.log_level)) {
    e.push_back("log_level: " + common::quoteValue(c.log_level) +
                " is not one of trace, debug, info, warn, error");
  }
  return common::capProblems(std::move(e));
}

BridgeOptions toBridgeOptions(const BridgeConfig& c) {
  BridgeOptions o;
  o.encoder.base_id = static_cast<std::uint32_t>(c.can.base_id);
  o.encoder.extended = c.can.extended_ids;
  o.stale_timeout_ns = static_cast<std::int64_t>(c.bridge.stale_timeout_ms) * 1'000'000;
  o.heartbeat_period_ns = static_cast<std::int64_t>(std::llround(1e9 / c.bridge.heartbeat_hz));
  o.min_fix_interval_ns = c.bridge.max_rate_hz > 0
                              ? static_cast<std::int64_t>(std::llround(1e9 / c.bridge.max_rate_hz))
                              : 0;
  o.pending_fixes = static_cast<std::size_t>(c.can.tx_pending_fixes);
  return o;
}

}  // namespace irpos::can
