#include "state.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/ssl/context.hpp>
#include <chrono>
#include <vector>

#include "irpos/app/clock.hpp"
#include "irpos/dashboard/foxglove_protocol.hpp"

namespace irpos::dashboard {
namespace {

std::int64_t systemNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// The clients of `clients` still alive, taken under `mutex` (sent to after it is released).
template <class Client>
std::vector<std::shared_ptr<Client>> alive(
    std::mutex& mutex, const std::map<Client*, std::weak_ptr<Client>>& clients) {
  std::vector<std::shared_ptr<Client>> out;
  std::lock_guard lock(mutex);
  for (const auto& [key, weak] : clients) {
    if (auto c = weak.lock()) out.push_back(std::move(c));
  }
  return out;
}

// Every latched channel's message (the site map), made once at start.
std::vector<std::optional<ChannelMessage>> latchedMessages(const channels::Context& context) {
  const auto table = channels::channels();
  std::vector<std::optional<ChannelMessage>> out(table.size());
  const std::int64_t now = systemNowNs();
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (table[i].input != channels::Input::kSiteMap) continue;
    channels::Bytes bytes;
    if (table[i].encode(context, channels::siteMapSample(now), bytes)) {
      out[i] = ChannelMessage{std::make_shared<const channels::Bytes>(std::move(bytes)), now};
    }
  }
  return out;
}

}  // namespace

State::State(boost::asio::io_context::executor_type executor, DashboardOptions opts, SceneInfo s,
             std::shared_ptr<boost::asio::ssl::context> tls_context)
    : options(std::move(opts)),
      tls(std::move(tls_context)),
      allowed_hosts(hostAllowList(options.address, options.allowed_hosts)),
      scene(std::move(s)),
      hello_json(helloJson(scene)),
      connections({options.max_clients, options.max_pending, options.max_pending_per_address}),
      hub(metrics, options.max_fps, options.jpeg_quality),
      files(options.web_root),
      foxglove_server_info(
          foxglove::serverInfoJson("irpos " + scene.version, std::to_string(systemNowNs()))),
      foxglove_advertise(foxglove::advertiseJson(channels::channels())),
      executor_(std::move(executor)),
      subscribers_(channels::channels().size()),
      latched_(latchedMessages(scene.channels)) {}

bool State::wantsFixes() const {
  return metrics.ws_clients.load(std::memory_order_relaxed) > 0 ||
         subscribed(channels::Input::kFix) || subscribed(channels::Input::kFixJson);
}

void State::publishFix(const FixRecord& record, const vision::Fix& fix) {
  if (!wantsFixes()) return;
  {
    std::lock_guard lock(fix_mutex_);
    latest_fix_ = record;
    latest_vision_fix_ = fix;
    if (fix_posted_) return;
    fix_posted_ = true;
  }
  boost::asio::post(executor_, [this] { broadcastFix(); });
}

void State::broadcastFix() {
  std::lock_guard order(fix_order_mutex_);
  FixRecord record;
  vision::Fix fix;
  {
    std::lock_guard lock(fix_mutex_);
    record = latest_fix_;
    fix = latest_vision_fix_;
    fix_posted_ = false;
  }
  const bool ws = metrics.ws_clients.load(std::memory_order_relaxed) > 0;
  const bool fox_json = subscribed(channels::Input::kFixJson);
  if (ws || fox_json) {
    // One text for /ws and the Foxglove fix channel: the same message in both.
    const auto json = std::make_shared<const std::string>(fixJson(record));
    if (ws) broadcast(json, true);
    if (fox_json) {
      broadcastFoxglove(channels::textSample(channels::Input::kFixJson, *json, record.stamp_ns));
    }
  }
  if (subscribed(channels::Input::kFix)) {
    broadcastFoxglove(channels::fixSample(fix, record.stamp_ns));
  }
}

void State::broadcastStatus() {
  const auto json = std::make_shared<const std::string>(statusJson(figures()));
  broadcast(json, false);
  if (subscribed(channels::Input::kStatusJson)) {
    broadcastFoxglove(channels::textSample(channels::Input::kStatusJson, *json, systemNowNs()));
  }
}

bool State::subscribed(channels::Input input) const {
  const auto table = channels::channels();
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (table[i].input == input && subscribers_[i].load(std::memory_order_relaxed) > 0) {
      return true;
    }
  }
  return false;
}

void State::broadcastFoxglove(const channels::Sample& sample) {
  const auto clients = alive(foxglove_mutex_, foxglove_clients_);
  const auto table = channels::channels();
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (table[i].input != sample.input || subscribers_[i].load(std::memory_order_relaxed) <= 0) {
      continue;
    }
    channels::Bytes bytes;
    if (!table[i].encode(scene.channels, sample, bytes)) continue;  // e.g. no pose: invalid fix
    const auto payload = std::make_shared<const channels::Bytes>(std::move(bytes));
    for (const auto& c : clients) c->sendData(i, payload, sample.stamp_ns);
  }
}

void State::addFoxglove(FoxgloveClient* key, std::weak_ptr<FoxgloveClient> client) {
  std::lock_guard lock(foxglove_mutex_);
  foxglove_clients_[key] = std::move(client);
}

void State::removeFoxglove(FoxgloveClient* key) {
  std::lock_guard lock(foxglove_mutex_);
  foxglove_clients_.erase(key);
}

void State::countSubscriber(std::size_t channel, int delta) {
  subscribers_[channel].fetch_add(delta, std::memory_order_relaxed);
}

std::optional<ChannelMessage> State::latched(std::size_t channel) const {
  return latched_[channel];
}

std::shared_ptr<const channels::Bytes> State::imageMessage(
    std::size_t channel, const std::shared_ptr<const Jpeg>& jpeg) {
  std::lock_guard lock(image_mutex_);
  if (image_jpeg_ == jpeg && image_channel_ == channel) return image_message_;
  channels::Bytes bytes;
  const channels::Channel& c = channels::channels()[channel];
  if (!c.encode(scene.channels, channels::imageSample(jpeg->bytes, jpeg->stamp_ns), bytes)) {
    return nullptr;
  }
  image_jpeg_ = jpeg;
  image_channel_ = channel;
  image_message_ = std::make_shared<const channels::Bytes>(std::move(bytes));
  return image_message_;
}

void State::broadcast(std::shared_ptr<const std::string> message, bool is_fix) {
  for (const auto& c : alive(ws_mutex_, ws_clients_)) c->send(message, is_fix);
}

void State::setReport(const app::StatsSnapshot& stats, const app::SourceStatus& source) {
  std::lock_guard lock(report_mutex_);
  stats_ = stats;
  source_ = source;
}

void State::setCan(std::optional<CanStatus> can) {
  std::lock_guard lock(report_mutex_);
  can_ = std::move(can);
  can_set_ns_ = app::steadyNowNs();
}

double State::fpsOut() const {
  std::lock_guard lock(report_mutex_);
  return stats_.fps_out;
}

StatusFigures State::figures() const {
  StatusFigures f;
  {
    std::lock_guard lock(report_mutex_);
    f.stats = stats_;
    f.source = source_;
    f.can = can_;
    f.can_age_s = static_cast<double>(app::steadyNowNs() - can_set_ns_) * 1e-9;
  }
  for (std::size_t i = 0; i < kStatusCount; ++i) {
    const auto status = static_cast<vision::FixStatus>(i);
    f.fix_counts[statusName(status)] = metrics.fixes(status);
  }
  f.mjpeg_clients = metrics.mjpeg_clients.load();
  f.ws_clients = metrics.ws_clients.load();
  f.foxglove_clients = metrics.foxglove_clients.load();
  return f;
}

void State::addWs(WsClient* key, std::weak_ptr<WsClient> client) {
  std::lock_guard lock(ws_mutex_);
  ws_clients_[key] = std::move(client);
}

void State::removeWs(WsClient* key) {
  std::lock_guard lock(ws_mutex_);
  ws_clients_.erase(key);
}

}  // namespace irpos::dashboard
