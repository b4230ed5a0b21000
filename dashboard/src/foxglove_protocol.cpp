#include "irpos/dashboard/foxglove_protocol.hpp"

#include <limits>
#include <nlohmann/json.hpp>

namespace irpos::dashboard::foxglove {
namespace {

using nlohmann::json;

std::string dump(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

// Trims spaces and tabs (the header list's optional whitespace).
std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

ClientMessage rejected(Level level, std::string error) {
  ClientMessage m;
  m.kind = ClientMessage::Kind::kRejected;
  m.level = level;
  m.error = std::move(error);
  return m;
}

// A subscription or channel id: an integer in 0..2^32-1 (or 2^64-1 for a channel id, which the
// table then refuses by name); nullopt otherwise.
std::optional<std::uint64_t> idOf(const json& v, std::uint64_t max) {
  if (v.is_number_unsigned()) {
    const auto id = v.get<std::uint64_t>();
    if (id <= max) return id;
  } else if (v.is_number_integer()) {
    const auto id = v.get<std::int64_t>();
    if (id >= 0 && static_cast<std::uint64_t>(id) <= max) return static_cast<std::uint64_t>(id);
  }
  return std::nullopt;
}

constexpr std::uint64_t kMaxU32 = std::numeric_limits<std::uint32_t>::max();

// The ops of the spec's client that need a capability this server does not announce.
constexpr std::array<std::string_view, 11> kUnsupportedOps = {"advertise",
                                                              "unadvertise",
                                                              "getParameters",
                                                              "setParameters",
                                                              "subscribeParameterUpdates",
                                                              "unsubscribeParameterUpdates",
                                                              "callService",
                                                              "subscribeConnectionGraph",
                                                              "unsubscribeConnectionGraph",
                                                              "fetchAsset",
                                                              "clientMessageData"};

ClientMessage parseSubscribe(const json& j) {
  const auto it = j.find("subscriptions");
  if (it == j.end() || !it->is_array()) {
    return rejected(Level::kError, "subscribe: \"subscriptions\" must be an array");
  }
  if (it->size() > kMaxIdsPerMessage) {
    return rejected(Level::kError, "subscribe: " + std::to_string(it->size()) +
                                       " subscriptions in one message, at most " +
                                       std::to_string(kMaxIdsPerMessage));
  }
  ClientMessage m;
  m.kind = ClientMessage::Kind::kSubscribe;
  for (std::size_t i = 0; i < it->size(); ++i) {
    const json& s = (*it)[i];
    const std::string where = "subscribe: subscriptions[" + std::to_string(i) + "]";
    if (!s.is_object()) return rejected(Level::kError, where + " must be an object");
    const auto id = s.find("id");
    const auto channel = s.find("channelId");
    const auto sid = id == s.end() ? std::nullopt : idOf(*id, kMaxU32);
    const auto cid = channel == s.end() ? std::nullopt
                                        : idOf(*channel, std::numeric_limits<std::uint64_t>::max());
    if (!sid) return rejected(Level::kError, where + ".id must be an integer in 0..4294967295");
    if (!cid) return rejected(Level::kError, where + ".channelId must be a non-negative integer");
    m.subscriptions.emplace_back(static_cast<std::uint32_t>(*sid), *cid);
  }
  return m;
}

ClientMessage parseUnsubscribe(const json& j) {
  const auto it = j.find("subscriptionIds");
  if (it == j.end() || !it->is_array()) {
    return rejected(Level::kError, "unsubscribe: \"subscriptionIds\" must be an array");
  }
  if (it->size() > kMaxIdsPerMessage) {
    return rejected(Level::kError, "unsubscribe: " + std::to_string(it->size()) +
                                       " ids in one message, at most " +
                                       std::to_string(kMaxIdsPerMessage));
  }
  ClientMessage m;
  m.kind = ClientMessage::Kind::kUnsubscribe;
  for (std::size_t i = 0; i < it->size(); ++i) {
    const auto id = idOf((*it)[i], kMaxU32);
    if (!id) {
      return rejected(Level::kError, "unsubscribe: subscriptionIds[" + std::to_string(i) +
                                         "] must be an integer in 0..4294967295");
    }
    m.subscription_ids.push_back(static_cast<std::uint32_t>(*id));
  }
  return m;
}

// A value cut for a message: at most 40 characters of what the client sent.
std::string cutQuoted(std::string_view s) {
  constexpr std::size_t kMax = 40;
  std::string out = "'";
  out += s.substr(0, kMax);
  out += s.size() > kMax ? "...'" : "'";
  return out;
}

}  // namespace

std::optional<std::string_view> chooseSubprotocol(std::string_view offered) {
  for (std::string_view wanted : kSubprotocols) {
    std::string_view rest = offered;
    while (!rest.empty()) {
      const std::size_t comma = rest.find(',');
      const std::string_view item = trim(rest.substr(0, comma));
      if (item == wanted) return wanted;
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  }
  return std::nullopt;
}

std::string serverInfoJson(std::string_view name, std::string_view session_id) {
  return dump({{"op", "serverInfo"},
               {"name", name},
               {"capabilities", json::array()},
               {"supportedEncodings", json::array()},
               {"metadata", json::object()},
               {"sessionId", session_id}});
}

std::string statusJson(Level level, std::string_view message) {
  return dump({{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}});
}

std::string advertiseJson(std::span<const channels::Channel> table) {
  json list = json::array();
  for (std::size_t i = 0; i < table.size(); ++i) {
    const channels::Channel& c = table[i];
    list.push_back({{"id", channelId(i)},
                    {"topic", c.topic},
                    {"encoding", c.message_encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  }
  return dump({{"op", "advertise"}, {"channels", list}});
}

std::optional<std::size_t> channelIndex(std::uint64_t id, std::size_t table_size) {
  if (id == 0 || id > table_size) return std::nullopt;
  return static_cast<std::size_t>(id - 1);
}

DataHeader messageDataHeader(std::uint32_t subscription_id, std::uint64_t timestamp_ns) {
  DataHeader h{};
  h[0] = 0x01;
  for (int i = 0; i < 4; ++i) h[1 + i] = static_cast<std::uint8_t>(subscription_id >> (8 * i));
  for (int i = 0; i < 8; ++i) h[5 + i] = static_cast<std::uint8_t>(timestamp_ns >> (8 * i));
  return h;
}

ClientMessage parseClientMessage(std::string_view text) {
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    return rejected(Level::kError, "malformed JSON (" + std::to_string(text.size()) + " bytes)");
  }
  if (!j.is_object()) return rejected(Level::kError, "a message must be a JSON object");
  const auto op = j.find("op");
  if (op == j.end() || !op->is_string()) {
    return rejected(Level::kError, "a message needs \"op\", a string");
  }
  const auto& name = op->get_ref<const std::string&>();
  if (name == "subscribe") return parseSubscribe(j);
  if (name == "unsubscribe") return parseUnsubscribe(j);
  for (std::string_view unsupported : kUnsupportedOps) {
    if (name == unsupported) {
      return rejected(Level::kError, "op " + cutQuoted(name) +
                                         " is not offered: this server's capabilities are none "
                                         "(read-only channels)");
    }
  }
  return rejected(Level::kWarning, "unknown op " + cutQuoted(name) + " ignored");
}

std::vector<std::string> Subscriptions::apply(const ClientMessage& message,
                                              std::vector<std::size_t>& changed) {
  std::vector<std::string> problems;
  if (message.kind == ClientMessage::Kind::kSubscribe) {
    for (const auto& [id, channel] : message.subscriptions) {
      const auto index = channelIndex(channel, by_channel_.size());
      if (!index) {
        problems.push_back("subscribe: no channel " + std::to_string(channel) + " (channels 1.." +
                           std::to_string(by_channel_.size()) + ")");
      } else if (const auto in_use = by_id_.find(id); in_use != by_id_.end()) {
        problems.push_back("subscribe: subscription id " + std::to_string(id) +
                           " is in use (channel " + std::to_string(channelId(in_use->second)) +
                           ")");
      } else if (by_channel_[*index]) {
        problems.push_back("subscribe: channel " + std::to_string(channel) +
                           " is already subscribed as " + std::to_string(*by_channel_[*index]));
      } else {
        by_id_.emplace(id, *index);
        by_channel_[*index] = id;
        changed.push_back(*index);
      }
    }
  } else if (message.kind == ClientMessage::Kind::kUnsubscribe) {
    for (std::uint32_t id : message.subscription_ids) {
      const auto it = by_id_.find(id);
      if (it == by_id_.end()) {
        problems.push_back("unsubscribe: no subscription " + std::to_string(id));
        continue;
      }
      by_channel_[it->second].reset();
      changed.push_back(it->second);
      by_id_.erase(it);
    }
  }
  return problems;
}

}  // namespace irpos::dashboard::foxglove
