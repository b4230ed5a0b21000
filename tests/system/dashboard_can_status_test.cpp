// The dashboard's CAN panel end to end: a test participant writes irpos/can_status as
// irpos-can-bridge does (the real bridge needs AF_CAN, which this kernel lacks; the UML test
// runs it), irpos-service reads it over DDS and /api/status reports it; when the writer goes
// away the panel goes back to null.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "irpos/testing/child_process.hpp"
#include "irpos/testing/dds_reader.hpp"
#include "irpos/testing/temp_dir.hpp"
#include "irpos_msgs/msg/CanStatusPubSubTypes.h"
#include "logged_service.hpp"
#include "test_client.hpp"

namespace irpos::testing {
namespace {

using namespace irpos::dashboard::test;

// Writes `status` every 200 ms and polls /api/status until `accept(can)` holds (or `timeout`);
// returns the last "can" value seen.
template <class Accept>
nlohmann::json writeUntil(fdds::DataWriter* writer, irpos_msgs::msg::CanStatus status,
                          std::uint16_t port, Accept accept, std::chrono::seconds timeout) {
  nlohmann::json can;
  const auto until = Clock::now() + timeout;
  while (Clock::now() < until) {
    if (writer != nullptr) writer->write(&status);
    can = nlohmann::json::parse(get(port, "/api/status").body())["can"];
    if (accept(can)) break;
    std::this_thread::sleep_for(200ms);
  }
  return can;
}

TEST(DashboardCanStatus, ShowsTheBridgeStatusFromDdsAndForgetsAGoneBridge) {
  TempDir dir;
  const auto log = dir.path() / "service.log";
  const std::string xml = writeFile(dir.path() / "loopback.xml", loopbackProfileXml());
  Reader peer(testDomain());
  fdds::DataWriter* writer =
      peer.advertise(new irpos_msgs::msg::CanStatusPubSubType(), "rt/irpos/can_status");
  ChildProcess service =
      startLogged(log, IRPOS_SERVICE_EXE,
                  {"--source", "sim:roll", "--domain-id", std::to_string(testDomain()),
                   "--xml-profiles", xml, "--dashboard-port", "0"});
  const std::uint16_t port = waitForPort(log, 15s);
  ASSERT_NE(port, 0) << "no listening line in the log:\n" << readLog(log);
  EXPECT_TRUE(nlohmann::json::parse(get(port, "/api/status").body())["can"].is_null())
      << "a CAN status before any bridge wrote one";

  irpos_msgs::msg::CanStatus status;
  status.interface_name("vcan0");
  status.link_state("up");
  status.bridge_state(0);  // BRIDGE_OK
  status.publisher_alive(true);
  status.fixes_received(45);
  status.fixes_skipped(6);
  status.fixes_sent(42);
  status.fixes_dropped(1);
  status.write_errors(2);
  status.error_frames(3);
  status.reconnects(4);
  nlohmann::json can = writeUntil(
      writer, status, port, [](const nlohmann::json& c) { return !c.is_null(); }, 15s);
  ASSERT_FALSE(can.is_null()) << "irpos-service never showed the CAN status:\n" << readLog(log);
  EXPECT_EQ(can["state"], "ok") << can.dump();
  EXPECT_EQ(can["interface"], "vcan0");
  EXPECT_EQ(can["sent"], 42);
  EXPECT_EQ(can["dropped"], 1);
  EXPECT_EQ(can["received"], 45);
  EXPECT_EQ(can["skipped"], 6);
  EXPECT_EQ(can["errors"], 5) << "write errors + error frames";
  EXPECT_EQ(can["reconnects"], 4);
  EXPECT_LT(can["age_s"].get<double>(), 5.0);

  // The link goes down: the panel says so, with the bridge's error.
  status.link_state("down");
  status.bridge_state(2);  // BRIDGE_STALE
  status.last_error("write vcan0: Network is down");
  can = writeUntil(
      writer, status, port, [](const nlohmann::json& c) { return c.value("state", "") == "down"; },
      10s);
  EXPECT_EQ(can["state"], "down") << can.dump();
  EXPECT_EQ(can["last_error"], "write vcan0: Network is down");

  // The bridge stops (its writer is deleted): no stale panel.
  peer.removeWriter(writer);
  can = writeUntil(
      nullptr, status, port, [](const nlohmann::json& c) { return c.is_null(); }, 10s);
  EXPECT_TRUE(can.is_null()) << "still shown after the bridge's writer went away: " << can.dump();

  stopCleanly(service, log);
}

}  // namespace
}  // namespace irpos::testing
