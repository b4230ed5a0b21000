// transport.type dronecan: MAVLink tunnelled in DroneCAN frames on SocketCAN (ArduPilot's
// uavcan.tunnel.Targetted), the node answering GetNodeInfo and sending NodeStatus.
#include <net/if.h>

#include <cstdio>
#include <fstream>

#include "irpos/common/excerpt.hpp"
#include "irpos/mavlink/dronecan.hpp"
#include "irpos/mavlink/dronecan_transport.hpp"
#include "transports.hpp"

namespace irpos::mavlink::detail {
namespace {

void check(const TransportSettings& t, std::vector<std::string>& e) {
  if (t.can_interface.empty() || t.can_interface.size() >= IFNAMSIZ ||
      t.can_interface.find_first_of("/ \t\r\n:") != std::string::npos) {
    e.push_back("transport.dronecan.interface: " + common::quoteValue(t.can_interface) +
                " is not an interface name");
  }
  // 126 and 127 are left to maintenance tools (the DroneCAN GUI tool takes 127).
  checkRange("transport.dronecan.node_id", t.can_node_id, 1, dronecan::kMaxNodeId, e);
  checkRange("transport.dronecan.target_node", t.can_target_node, 1, 127, e);
  checkRange("transport.dronecan.serial_id", t.can_serial_id, 0, 15, e);
  if (t.can_node_id == t.can_target_node) {
    e.push_back("transport.dronecan.node_id: " + std::to_string(t.can_node_id) +
                " is the flight controller's (target_node): node ids must differ");
  }
}

// "MAJOR.MINOR.PATCH" -> major, minor (for GetNodeInfo); 0.0 when not a version.
void versionOf(const std::string& v, std::uint8_t& major, std::uint8_t& minor) {
  unsigned a = 0, b = 0;
  if (std::sscanf(v.c_str(), "%u.%u", &a, &b) == 2 && a < 256 && b < 256) {
    major = static_cast<std::uint8_t>(a);
    minor = static_cast<std::uint8_t>(b);
  }
}

// This host's /etc/machine-id (systemd; empty when there is none: the unique id is then the
// same on every such host, and GetNodeInfo still answers).
std::string machineId() {
  std::ifstream in("/etc/machine-id");
  std::string line;
  std::getline(in, line);
  return line.substr(0, 64);
}

std::unique_ptr<Transport> make(const MavlinkConfig& c, const LinkContext& context) {
  DroneCanOptions can = toDroneCanOptions(c);
  versionOf(context.version, can.info.software_major, can.info.software_minor);
  can.info.unique_id = dronecan::uniqueIdFrom(machineId(), can.node_id);
  return std::make_unique<DroneCanTransport>(std::move(can));
}

}  // namespace

TransportKind dronecanTransport() {
  return {"dronecan", check, make};
}

}  // namespace irpos::mavlink::detail
