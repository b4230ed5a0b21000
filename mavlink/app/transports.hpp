// The flight-controller links irpos-mavlink can use, one row each (`transport.type`). A new link
// is its Transport (include/irpos/mavlink/, src/), one file here defining its row (its keys'
// checks and its opener), and the row in transports.cpp: validate(), the --transport help and
// the binary ask this table and nothing else (DEVELOPERS.md, "Where to change what").
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "config.hpp"
#include "irpos/mavlink/transport.hpp"

namespace irpos::mavlink {

// What the binary knows about itself that a link may announce (DroneCAN's GetNodeInfo).
struct LinkContext {
  std::string version;  // irpos's "MAJOR.MINOR.PATCH"
};

struct TransportKind {
  std::string_view name;  // the `transport.type` value
  // Appends the problems of this link's own keys (transport.<name>.*) in a config of this type,
  // each starting with its full key.
  void (*check)(const TransportSettings& settings, std::vector<std::string>& problems);
  // The link for a validated config; it opens (and reopens) itself in the link thread.
  std::unique_ptr<Transport> (*make)(const MavlinkConfig& config, const LinkContext& context);
};

std::span<const TransportKind> transportKinds();
const TransportKind* findTransport(std::string_view name);  // nullptr: no such type
std::string transportNames();  // "udp, serial or dronecan", for help texts and errors

namespace detail {
// The rows, one file each.
TransportKind udpTransport();       // udp_link.cpp
TransportKind serialTransport();    // serial_link.cpp
TransportKind dronecanTransport();  // dronecan_link.cpp

// "<key>: <value> is out of range <lo>..<hi>" into `problems` when `value` is outside.
void checkRange(const std::string& key, int value, int lo, int hi,
                std::vector<std::string>& problems);
}  // namespace detail

}  // namespace irpos::mavlink
