#include "transports.hpp"

namespace irpos::mavlink {

std::span<const TransportKind> transportKinds() {
  // The table: one row per link. The first is the default (TransportSettings::type).
  static const TransportKind kinds[] = {
      detail::udpTransport(),
      detail::serialTransport(),
      detail::dronecanTransport(),
  };
  return kinds;
}

const TransportKind* findTransport(std::string_view name) {
  for (const TransportKind& k : transportKinds()) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

std::string transportNames() {
  const std::span<const TransportKind> kinds = transportKinds();
  std::string out;
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    if (i > 0) out += i + 1 == kinds.size() ? " or " : ", ";
    out += kinds[i].name;
  }
  return out;
}

void detail::checkRange(const std::string& key, int value, int lo, int hi,
                        std::vector<std::string>& problems) {
  if (value >= lo && value <= hi) return;
  problems.push_back(key + ": " + std::to_string(value) + " is out of range " + std::to_string(lo) +
                     ".." + std::to_string(hi));
}

}  // namespace irpos::mavlink
