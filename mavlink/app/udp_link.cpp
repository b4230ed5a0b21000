// transport.type udp: MAVLink over UDP (SITL, a companion computer's router, a Wi-Fi link).
#include "irpos/common/excerpt.hpp"
#include "irpos/mavlink/udp.hpp"
#include "transports.hpp"

namespace irpos::mavlink::detail {
namespace {

void check(const TransportSettings& t, std::vector<std::string>& e) {
  std::string why;
  if (!parseUdpEndpoint(t.udp_bind, why)) {
    // Port 0 (any) is allowed for bind; parseUdpEndpoint wants 1..65535, so try it as :1.
    const std::size_t colon = t.udp_bind.rfind(':');
    std::string why0;
    if (colon == std::string::npos || t.udp_bind.substr(colon + 1) != "0" ||
        !parseUdpEndpoint(t.udp_bind.substr(0, colon) + ":1", why0)) {
      e.push_back("transport.udp.bind: " + common::quoteValue(t.udp_bind) + ": " + why);
    }
  }
  if (!t.udp_remote.empty() && !parseUdpEndpoint(t.udp_remote, why)) {
    e.push_back("transport.udp.remote: " + common::quoteValue(t.udp_remote) + ": " + why);
  }
  if (t.udp_remote.empty() && t.udp_bind.ends_with(":0")) {
    e.push_back(
        "transport.udp: with no remote and bind port 0 nobody can reach us "
        "(set transport.udp.remote or a bind port)");
  }
}

std::unique_ptr<Transport> make(const MavlinkConfig& c, const LinkContext&) {
  return std::make_unique<UdpTransport>(toUdpOptions(c));
}

}  // namespace

TransportKind udpTransport() {
  return {"udp", check, make};
}

}  // namespace irpos::mavlink::detail
