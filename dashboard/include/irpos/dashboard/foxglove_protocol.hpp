// The Foxglove WebSocket protocol v1 (subprotocol foxglove.websocket.v1, also offered by newer
// clients as foxglove.sdk.v1), the parts a server streaming read-only channels needs, written
// from its spec (github.com/foxglove/ws-protocol, docs/spec.md): serverInfo, status, advertise
// (server -> client, JSON), subscribe / unsubscribe (client -> server, JSON) and Message Data
// (server -> client, binary: opcode 0x01, u32 subscription id, u64 timestamp ns, payload, little
// endian). Pure functions and a subscription table, so hostile input is tested without a socket;
// FoxgloveSession (foxglove_session.hpp) does the I/O.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "irpos/channels/channels.hpp"

namespace irpos::dashboard::foxglove {

// The subprotocols accepted, in order of preference when a client offers several.
inline constexpr std::array<std::string_view, 2> kSubprotocols = {"foxglove.websocket.v1",
                                                                  "foxglove.sdk.v1"};

// The one of kSubprotocols that `offered` (a Sec-WebSocket-Protocol header: a comma-separated
// list, RFC 6455 4.1) names, or nullopt.
std::optional<std::string_view> chooseSubprotocol(std::string_view offered);

// Status levels of the "status" op.
enum class Level : int { kInfo = 0, kWarning = 1, kError = 2 };

// Server -> client text messages.
std::string serverInfoJson(std::string_view name, std::string_view session_id);
std::string statusJson(Level level, std::string_view message);
// Every channel of the table, channel id = index + 1 (0 is not used: a client sending 0 meant
// nothing).
std::string advertiseJson(std::span<const channels::Channel> table);

// The channel id of table row `index`, and back (nullopt: no such row).
inline std::uint32_t channelId(std::size_t index) {
  return static_cast<std::uint32_t>(index + 1);
}
std::optional<std::size_t> channelIndex(std::uint64_t id, std::size_t table_size);

// The 13 bytes in front of a Message Data payload.
using DataHeader = std::array<std::uint8_t, 13>;
DataHeader messageDataHeader(std::uint32_t subscription_id, std::uint64_t timestamp_ns);

// What a client's text message asks for.
struct ClientMessage {
  enum class Kind {
    kSubscribe,    // `subscriptions` holds the (subscription id, channel id) pairs
    kUnsubscribe,  // `subscription_ids`
    kRejected,     // anything else: `error` says what is wrong, at `level`
  };
  Kind kind = Kind::kRejected;
  std::vector<std::pair<std::uint32_t, std::uint64_t>> subscriptions;  // kSubscribe
  std::vector<std::uint32_t> subscription_ids;                         // kUnsubscribe
  Level level = Level::kError;                                         // kRejected
  std::string error;                                                   // kRejected
};

// Parses one text message. Malformed JSON, a missing or mistyped field, an id outside 0..2^32-1,
// more than kMaxIdsPerMessage ids, an op this server does not offer (clientPublish, parameters,
// services, connection graph, assets: error) or an unknown op (warning) are kRejected, the error
// naming it; nothing throws.
ClientMessage parseClientMessage(std::string_view text);

// A message may name at most this many ids (the table has a handful of channels).
inline constexpr std::size_t kMaxIdsPerMessage = 256;

// One client's subscriptions: subscription id -> channel index, at most one per channel (as the
// spec has it), so the table is bounded by the channel count.
class Subscriptions {
 public:
  explicit Subscriptions(std::size_t channel_count) : by_channel_(channel_count) {}

  // Applies a subscribe or unsubscribe; every subscription that cannot be made (unknown channel,
  // id in use, channel already subscribed) or id that is not subscribed is skipped and named in
  // the returned problems, the rest applied. `changed` gets the channel indices added or removed.
  std::vector<std::string> apply(const ClientMessage& message, std::vector<std::size_t>& changed);

  // The subscription id of channel `index`, if subscribed.
  std::optional<std::uint32_t> subscription(std::size_t index) const { return by_channel_[index]; }
  std::size_t size() const { return by_id_.size(); }

 private:
  std::map<std::uint32_t, std::size_t> by_id_;
  std::vector<std::optional<std::uint32_t>> by_channel_;
};

}  // namespace irpos::dashboard::foxglove
