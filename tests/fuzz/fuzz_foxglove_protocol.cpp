// libFuzzer target: what a Foxglove client sends the dashboard's /foxglove endpoint
// (dashboard/src/foxglove_protocol.hpp), without a socket. The input is a session: its first line
// is the Sec-WebSocket-Protocol header offered, every further line one text message, applied in
// order to one client's subscription table, as FoxgloveSession does. Checked here, besides no
// crash: a rejected message names its problem, a subscribe or unsubscribe carries at most
// kMaxIdsPerMessage ids, the table never holds more subscriptions than channels nor one id on two
// channels, and the chosen subprotocol is one of kSubprotocols.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string_view>
#include <vector>

#include "irpos/dashboard/foxglove_protocol.hpp"

using namespace irpos::dashboard::foxglove;

namespace {

constexpr std::size_t kChannels = 7;  // the table's size today; any size works

void checkTable(const Subscriptions& table) {
  if (table.size() > kChannels) std::abort();
  std::set<std::uint32_t> ids;
  std::size_t subscribed = 0;
  for (std::size_t i = 0; i < kChannels; ++i) {
    if (const auto id = table.subscription(i)) {
      ++subscribed;
      if (!ids.insert(*id).second) std::abort();  // one id on two channels
    }
  }
  if (subscribed != table.size()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t first_end = std::min(input.find('\n'), input.size());
  if (const auto chosen = chooseSubprotocol(input.substr(0, first_end))) {
    if (std::find(kSubprotocols.begin(), kSubprotocols.end(), *chosen) == kSubprotocols.end()) {
      std::abort();
    }
  }
  Subscriptions table(kChannels);
  std::size_t start = first_end + 1;
  while (start <= input.size()) {
    const std::size_t end = std::min(input.find('\n', start), input.size());
    const ClientMessage m = parseClientMessage(input.substr(start, end - start));
    if (m.kind == ClientMessage::Kind::kRejected && m.error.empty()) std::abort();
    if (m.subscriptions.size() > kMaxIdsPerMessage ||
        m.subscription_ids.size() > kMaxIdsPerMessage) {
      std::abort();
    }
    if (m.kind != ClientMessage::Kind::kRejected) {
      std::vector<std::size_t> changed;
      table.apply(m, changed);
      for (const std::size_t index : changed) {
        if (index >= kChannels) std::abort();
      }
      checkTable(table);
    }
    start = end + 1;
  }
  return 0;
}
