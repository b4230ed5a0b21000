// What every session shares: options, scene, counters, the frame hub, the static files, the
// service's last status and the WebSocket broadcast. Holds no I/O objects (those belong to
// Dashboard), so a session may keep it alive past the io_context.
#pragma once

// Boost 1.74 asio/awaitable.hpp uses std::exchange without including <utility> (GCC 12):
// it must come first.
// clang-format off
#include <utility>
// clang-format on

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "connection_table.hpp"
#include "frame_hub.hpp"
#include "host_check.hpp"
#include "irpos/channels/channels.hpp"
#include "irpos/dashboard/dashboard.hpp"
#include "messages.hpp"
#include "metrics.hpp"
#include "static_files.hpp"

namespace boost::asio::ssl {
class context;
}

namespace irpos::dashboard {

// A WebSocket client as the broadcast sees it; send() posts to the client's strand.
class WsClient {
 public:
  virtual ~WsClient() = default;
  virtual void send(std::shared_ptr<const std::string> message, bool is_fix) = 0;
};

// A Foxglove client as the broadcast sees it; sendData() posts to the client's strand, which
// drops what it has not subscribed.
class FoxgloveClient {
 public:
  virtual ~FoxgloveClient() = default;
  // A message of channel `channel` (index into channels::channels()), shared by every client.
  virtual void sendData(std::size_t channel, std::shared_ptr<const channels::Bytes> payload,
                        std::int64_t stamp_ns) = 0;
};

// One encoded channel message and its timestamp (ns since the epoch).
struct ChannelMessage {
  std::shared_ptr<const channels::Bytes> payload;
  std::int64_t stamp_ns = 0;
};

class State {
 public:
  // `tls`: the HTTPS context (tls.hpp), null for plain HTTP.
  State(boost::asio::io_context::executor_type executor, DashboardOptions options, SceneInfo scene,
        std::shared_ptr<boost::asio::ssl::context> tls = nullptr);

  const DashboardOptions options;
  const std::shared_ptr<boost::asio::ssl::context> tls;  // HTTPS/WSS; null: plain HTTP
  const HostAllowList allowed_hosts;  // from options.address and options.allowed_hosts
  const SceneInfo scene;
  const std::string hello_json;  // helloJson(scene), made once
  Metrics metrics;
  ConnectionTable connections;  // pending connections and client slots
  FrameHub hub;
  const StaticFiles files;

  // Foxglove (/foxglove): the messages every client gets on connect, made once.
  const std::string foxglove_server_info;
  const std::string foxglove_advertise;

  // Vision thread: the newest fix for the WebSocket and Foxglove clients; one broadcast posted
  // at a time, which then sends the newest (so a burst costs one message per client, not a
  // queue). One broadcast at a time hands its fix to the clients, so each client gets the fixes
  // in published order even with several io threads. The Foxglove channels of the fix are
  // encoded there, once for all clients, and only those someone subscribes to.
  void publishFix(const FixRecord& record, const vision::Fix& fix);
  // Whether publishFix has anyone to send to (a /ws client or a Foxglove fix channel).
  bool wantsFixes() const;
  // Status thread / any thread.
  void setReport(const app::StatsSnapshot& stats, const app::SourceStatus& source);
  void setCan(std::optional<CanStatus> can);
  double fpsOut() const;

  StatusFigures figures() const;
  // Sends the status message to every WebSocket client (io thread, at the status period).
  void broadcastStatus();

  void addWs(WsClient* key, std::weak_ptr<WsClient> client);
  void removeWs(WsClient* key);

  void addFoxglove(FoxgloveClient* key, std::weak_ptr<FoxgloveClient> client);
  void removeFoxglove(FoxgloveClient* key);
  // A Foxglove client subscribed (+1) or unsubscribed (-1) channel `channel`.
  void countSubscriber(std::size_t channel, int delta);
  // The message of a latched channel (the site map), made at start; nullopt for the others.
  std::optional<ChannelMessage> latched(std::size_t channel) const;
  // The image channel's message of `jpeg`, encoded once for all Foxglove clients (the last one
  // is kept); null if the channel gives none.
  std::shared_ptr<const channels::Bytes> imageMessage(std::size_t channel,
                                                      const std::shared_ptr<const Jpeg>& jpeg);

 private:
  void broadcastFix();  // io thread
  void broadcast(std::shared_ptr<const std::string> message, bool is_fix);
  bool subscribed(channels::Input input) const;  // some client subscribes to a channel of it
  // Encodes `sample` for every subscribed channel of its input and sends it to the clients.
  void broadcastFoxglove(const channels::Sample& sample);

  boost::asio::io_context::executor_type executor_;

  // Held by broadcastFix from taking the fix until every client has it: a broadcast still
  // handing fix N to the clients on one io thread while fix N+1's runs on another would let N+1
  // reach a client first (and N then replace it). A mutex, not a strand: State outlives the
  // io_context, and a strand must not (its destructor uses the io_context's strand service).
  std::mutex fix_order_mutex_;

  mutable std::mutex fix_mutex_;
  FixRecord latest_fix_;
  vision::Fix latest_vision_fix_;
  bool fix_posted_ = false;  // a broadcastFix is on its way

  mutable std::mutex report_mutex_;
  app::StatsSnapshot stats_;
  app::SourceStatus source_;
  std::optional<CanStatus> can_;
  std::int64_t can_set_ns_ = 0;  // steady clock time of setCan

  mutable std::mutex ws_mutex_;
  std::map<WsClient*, std::weak_ptr<WsClient>> ws_clients_;

  std::vector<std::atomic<int>> subscribers_;           // per channel: Foxglove subscriptions
  std::vector<std::optional<ChannelMessage>> latched_;  // per channel: the latched message
  mutable std::mutex foxglove_mutex_;
  std::map<FoxgloveClient*, std::weak_ptr<FoxgloveClient>> foxglove_clients_;
  std::mutex image_mutex_;
  std::shared_ptr<const Jpeg> image_jpeg_;  // the JPEG of image_message_
  std::size_t image_channel_ = 0;
  std::shared_ptr<const channels::Bytes> image_message_;
};

}  // namespace irpos::dashboard
