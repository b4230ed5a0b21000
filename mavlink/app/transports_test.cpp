// The link table: every type validate() accepts is a row, and the binary's opener is the row's.
#include "transports.hpp"

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <set>

namespace irpos::mavlink {
namespace {

bool mentions(const std::vector<std::string>& problems, const std::string& text) {
  for (const auto& p : problems) {
    if (p.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(Transports, EveryRowIsNamedOnceAndTheDefaultIsARow) {
  std::set<std::string_view> names;
  for (const TransportKind& k : transportKinds()) {
    EXPECT_TRUE(names.insert(k.name).second) << k.name;
    EXPECT_NE(k.check, nullptr);
    EXPECT_NE(k.make, nullptr);
    EXPECT_EQ(findTransport(k.name), &k);
  }
  EXPECT_NE(findTransport(TransportSettings{}.type), nullptr);
  EXPECT_EQ(findTransport("can"), nullptr);
  EXPECT_EQ(transportNames(), "udp, serial or dronecan");
}

TEST(Transports, AnUnknownTypeIsNamedWithTheTableAndNothingElseIsChecked) {
  MavlinkConfig c;
  c.transport.type = "carrier_pigeon";
  c.transport.serial_baud = 12345;  // a serial key: not checked for another type
  const std::vector<std::string> p = validate(c);
  EXPECT_TRUE(mentions(p, "transport.type: 'carrier_pigeon' is not udp, serial or dronecan"));
  EXPECT_FALSE(mentions(p, "transport.serial.baud"));
}

TEST(Transports, EachRowChecksItsOwnKeysOnly) {
  MavlinkConfig c;
  c.transport.udp_remote = "10.0.0.1";  // no port: a udp problem
  c.transport.type = "serial";
  EXPECT_TRUE(validate(c).empty()) << validate(c).front();
  c.transport.type = "udp";
  EXPECT_TRUE(mentions(validate(c), "transport.udp.remote: '10.0.0.1'"));
}

TEST(Transports, TheRowMakesItsLink) {
  MavlinkConfig c;
  c.transport.udp_bind = "127.0.0.1:0";
  c.transport.udp_remote = "127.0.0.1:14580";
  c.transport.serial_device = "/dev/ttyIRPOS_TEST";
  c.transport.can_interface = "vcan7";
  for (const TransportKind& k : transportKinds()) {
    c.transport.type = std::string(k.name);
    ASSERT_TRUE(validate(c).empty()) << k.name << ": " << validate(c).front();
    const std::unique_ptr<Transport> t = k.make(c, LinkContext{"1.2.3"});
    ASSERT_NE(t, nullptr) << k.name;
    const std::string where = t->describe();  // no device is opened before open()
    EXPECT_FALSE(where.empty()) << k.name;
  }
}

TEST(Transports, TheTransportFlagListsTheTable) {
  CLI::App app;
  std::string path;
  MavlinkOverrides o;
  addMavlinkOptions(app, path, o);
  EXPECT_NE(app.help().find("udp, serial or dronecan (transport.type)"), std::string::npos)
      << app.help();
}

}  // namespace
}  // namespace irpos::mavlink
