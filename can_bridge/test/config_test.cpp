#include "irpos/can/config.hpp"

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>

#include "irpos/dds/security_config.hpp"

namespace irpos::can {
namespace {

bool hasProblem(const BridgeConfig& c, const std::string& text) {
  for (const auto& p : validate(c)) {
    if (p.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(BridgeConfig, ShippedFileIsTheDefaults) {
  const BridgeConfig c = loadBridgeConfig(IRPOS_BRIDGE_YAML);
  const BridgeConfig d;
  EXPECT_EQ(c.can.interface_name, d.can.interface_name);
  EXPECT_EQ(c.can.base_id, 0x300);
  EXPECT_EQ(c.can.extended_ids, d.can.extended_ids);
  EXPECT_EQ(c.can.tx_pending_fixes, d.can.tx_pending_fixes);
  EXPECT_EQ(c.bridge.max_rate_hz, d.bridge.max_rate_hz);
  EXPECT_EQ(c.bridge.stale_timeout_ms, 100);
  EXPECT_EQ(c.bridge.heartbeat_hz, 10);
  EXPECT_EQ(c.dds.domain_id, d.dds.domain_id);
  EXPECT_EQ(c.dds.ns, d.dds.ns);
  EXPECT_EQ(c.dds.vehicle, "");
  EXPECT_EQ(c.dds.xml_profiles, "");
  EXPECT_EQ(c.log_level, "info");
  // Commented out in the file: a shipped `enable: false` would override ROS_SECURITY_ENABLE.
  EXPECT_FALSE(c.dds.security.enable);
  EXPECT_FALSE(c.dds.security.keystore);
  EXPECT_FALSE(c.dds.security.enclave);
  EXPECT_FALSE(c.dds.security.strategy);
  EXPECT_TRUE(validate(c).empty());
}

TEST(BridgeConfig, DdsSecurityKeys) {
  const BridgeConfig c = parseBridgeConfig(R"(
dds:
  vehicle: v1
  security: {enable: true, keystore: /srv/ks, enclave: /irpos/v1/bridge, strategy: Permissive}
)");
  EXPECT_EQ(c.dds.security.enable, true);
  EXPECT_EQ(c.dds.security.keystore, "/srv/ks");
  EXPECT_EQ(c.dds.security.enclave, "/irpos/v1/bridge");
  EXPECT_EQ(c.dds.security.strategy, dds::security::Strategy::Permissive);
  EXPECT_EQ(dds::security::defaultEnclave(c.dds.vehicle, "bridge"), "/irpos/v1/bridge");
  EXPECT_EQ(dds::security::defaultEnclave("", "bridge"), "/irpos/bridge");
  try {
    parseBridgeConfig("dds:\n  security: {strategy: [Enforce], keystore: [a]}\n", "b.yaml");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("b.yaml: dds.security.strategy: expected Enforce or Permissive, got a "
                        "sequence"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("b.yaml: dds.security.keystore: expected a string"), std::string::npos)
        << what;
  }
}

TEST(BridgeConfig, ReadsEveryKey) {
  const BridgeConfig c = parseBridgeConfig(R"(
can: {interface: vcan1, base_id: 0x18FF0000, extended_ids: true, tx_pending_fixes: 8}
bridge: {max_rate_hz: 50, stale_timeout_ms: 250, heartbeat_hz: 20}
dds: {domain_id: 7, namespace: loc, vehicle: v1, udp_only: true}
log_level: debug
)");
  EXPECT_EQ(c.can.interface_name, "vcan1");
  EXPECT_EQ(c.can.base_id, 0x18FF0000);
  EXPECT_TRUE(c.can.extended_ids);
  EXPECT_EQ(c.can.tx_pending_fixes, 8);
  EXPECT_EQ(c.bridge.max_rate_hz, 50);
  EXPECT_EQ(c.bridge.stale_timeout_ms, 250);
  EXPECT_EQ(c.bridge.heartbeat_hz, 20);
  EXPECT_EQ(c.dds.domain_id, 7);
  EXPECT_EQ(c.dds.ns, "loc");
  EXPECT_EQ(c.dds.vehicle, "v1");
  EXPECT_TRUE(c.dds.udp_only);
  EXPECT_EQ(c.log_level, "debug");
  EXPECT_TRUE(validate(c).empty());
  const BridgeOptions o = toBridgeOptions(c);
  EXPECT_EQ(o.encoder.base_id, 0x18FF0000u);
  EXPECT_TRUE(o.encoder.extended);
  EXPECT_EQ(o.stale_timeout_ns, 250'000'000);
  EXPECT_EQ(o.heartbeat_period_ns, 50'000'000);
  EXPECT_EQ(o.min_fix_interval_ns, 20'000'000);
  EXPECT_EQ(o.pending_fixes, 8u);
}

TEST(BridgeConfig, FileErrorsNameTheKey) {
  const auto message = [](const std::string& yaml) {
    try {
      parseBridgeConfig(yaml, "b.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("can: {interfce: vcan0}").find("b.yaml: can.interfce: unknown key"),
            std::string::npos);
  EXPECT_NE(message("bridge: {heartbeat_hz: fast}")
                .find("bridge.heartbeat_hz: expected a number, got 'fast'"),
            std::string::npos);
  EXPECT_NE(message("can: {base_id: 0x3G0}").find("can.base_id: expected an identifier"),
            std::string::npos);
  EXPECT_NE(message("can: {base_id: 12, base_id: 13}").find("can.base_id: duplicate key"),
            std::string::npos);
  EXPECT_NE(message("can: [1, 2]").find("can: expected a mapping"), std::string::npos);
  EXPECT_THROW(loadBridgeConfig("/nonexistent/bridge.yaml"), ConfigError);
}

TEST(BridgeConfig, ValidationNamesKeyAndValue) {
  BridgeConfig c;
  c.bridge.heartbeat_hz = 0;
  EXPECT_TRUE(hasProblem(c, "bridge.heartbeat_hz: 0 is out of range 1..100"));
  c = {};
  c.bridge.stale_timeout_ms = 50;  // below the offered deadline: would never match
  EXPECT_TRUE(hasProblem(c, "bridge.stale_timeout_ms: 50 is out of range 100..10000"));
  c = {};
  c.bridge.max_rate_hz = 0.5;
  EXPECT_TRUE(hasProblem(c, "bridge.max_rate_hz: 0.5 must be 0"));
  c = {};
  c.can.base_id = 0x7FC;  // 0x7FC + 4 (the LED-set frame) > 0x7FF
  EXPECT_TRUE(hasProblem(c, "can.base_id: 0x7fc is out of range 0x0..0x7fb"));
  c.can.extended_ids = true;
  EXPECT_TRUE(validate(c).empty());
  c = {};
  c.can.interface_name = "a_very_long_can_name0";
  EXPECT_TRUE(hasProblem(c, "can.interface: 'a_very_long_can_name0' is not an interface name"));
  c = {};
  c.can.interface_name = "";
  EXPECT_TRUE(hasProblem(c, "can.interface: ''"));
  c = {};
  c.can.tx_pending_fixes = 0;
  EXPECT_TRUE(hasProblem(c, "can.tx_pending_fixes: 0 is out of range 1..64"));
  c = {};
  c.dds.domain_id = 300;
  EXPECT_TRUE(hasProblem(c, "dds.domain_id: 300 is out of range 0..232"));
  c = {};
  c.dds.ns = "1x";
  EXPECT_TRUE(hasProblem(c, "dds.namespace: '1x'"));
  c = {};
  c.dds.vehicle = "v 1";
  EXPECT_TRUE(hasProblem(c, "dds.vehicle: 'v 1'"));
  c = {};
  c.dds.xml_profiles = "/nonexistent.xml";
  EXPECT_TRUE(hasProblem(c, "dds.xml_profiles: '/nonexistent.xml' does not exist"));
  c = {};
  c.log_level = "loud";
  EXPECT_TRUE(hasProblem(c, "log_level: 'loud'"));
  c = {};
  c.bridge.heartbeat_hz = 0;
  c.dds.domain_id = -1;
  EXPECT_EQ(validate(c).size(), 2u);  // every problem, not just the first
}

TEST(BridgeConfig, FlagsOverrideTheFile) {
  CLI::App app;
  std::string path;
  BridgeOverrides o;
  addBridgeOptions(app, path, o);
  const char* argv[] = {"x",
                        "-c",
                        "f.yaml",
                        "--interface",
                        "vcan3",
                        "--base-id",
                        "0x200",
                        "--max-rate",
                        "30",
                        "--stale-timeout-ms",
                        "150",
                        "--heartbeat-hz",
                        "5",
                        "--domain-id",
                        "12",
                        "--vehicle",
                        "v2",
                        "--udp-only",
                        "--extended-ids"};
  app.parse(static_cast<int>(std::size(argv)), argv);
  BridgeConfig c = parseBridgeConfig("can: {interface: vcan0}\ndds: {domain_id: 3}\n");
  applyOverrides(c, o);
  EXPECT_EQ(path, "f.yaml");
  EXPECT_EQ(c.can.interface_name, "vcan3");
  EXPECT_EQ(c.can.base_id, 0x200);
  EXPECT_TRUE(c.can.extended_ids);
  EXPECT_EQ(c.bridge.max_rate_hz, 30);
  EXPECT_EQ(c.bridge.stale_timeout_ms, 150);
  EXPECT_EQ(c.bridge.heartbeat_hz, 5);
  EXPECT_EQ(c.dds.domain_id, 12);
  EXPECT_EQ(c.dds.vehicle, "v2");
  EXPECT_TRUE(c.dds.udp_only);

  CLI::App bad;
  BridgeOverrides ob;
  addBridgeOptions(bad, path, ob);
  const char* argv_bad[] = {"x", "--base-id", "0xZZ"};
  EXPECT_THROW(bad.parse(3, argv_bad), CLI::ParseError);
}

TEST(BridgeConfig, CanIdsDecimalOrHex) {
  EXPECT_EQ(parseCanId("768"), 768);
  EXPECT_EQ(parseCanId("0x300"), 0x300);
  EXPECT_EQ(parseCanId("0X1fffFFFF"), 0x1FFFFFFF);
  EXPECT_FALSE(parseCanId(""));
  EXPECT_FALSE(parseCanId("0x"));
  EXPECT_FALSE(parseCanId("-1"));
  EXPECT_FALSE(parseCanId("12a"));
  EXPECT_FALSE(parseCanId("0x1234567890123"));
}

}  // namespace
}  // namespace irpos::can

namespace irpos::can {
namespace {

// Hostile configs (issue #17): a folder or a device as the file, two documents, megabyte values.
TEST(BridgeConfig, HostileFilesAndValuesAreNamedShortly) {
  const auto loadMessage = [](const std::string& path) {
    try {
      (void)loadBridgeConfig(path);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(loadMessage("/tmp"), "/tmp: cannot read the config file: is a folder, not a file");
  EXPECT_EQ(loadMessage("/dev/zero"),
            "/dev/zero: cannot read the config file: is a character device, not a regular file");
  try {
    (void)parseBridgeConfig("can: {interface: vcan0}\n---\ncan: {interface: can9}\n", "b.yaml");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "b.yaml: has 2 YAML documents (separated by '---'); a config is one document");
  }
  BridgeConfig c;
  c.dds.vehicle = "1" + std::string(10 << 20, 'v');
  c.dds.xml_profiles = "/dev/zero";
  const auto problems = validate(c);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_LT(problems[0].size(), 300u);
  EXPECT_NE(problems[0].find("...' (10485761 bytes) is not a ROS name"), std::string::npos)
      << problems[0].substr(0, 300);
  EXPECT_EQ(problems[1], "dds.xml_profiles: '/dev/zero' is a character device, not a regular file");
}

}  // namespace
}  // namespace irpos::can
