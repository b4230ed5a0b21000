#include "irpos/dashboard/dashboard.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>
#include <vector>

#include "irpos/app/clock.hpp"
#include "listener.hpp"
#include "messages.hpp"
#include "net.hpp"
#include "state.hpp"
#include "tls.hpp"

#ifndef IRPOS_DASHBOARD_WEB_ROOT
#define IRPOS_DASHBOARD_WEB_ROOT ""
#endif

namespace irpos::dashboard {

std::string defaultWebRoot() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share/irpos/dashboard/web";
    if (std::filesystem::is_directory(installed, ec)) return installed.string();
  }
  return IRPOS_DASHBOARD_WEB_ROOT;
}

struct Dashboard::Impl {
  // Declared first, destroyed last: sessions destroyed with the io_context still use it.
  std::shared_ptr<State> state;
  asio::io_context ioc;
  std::optional<asio::steady_timer> status_timer;
  std::shared_ptr<Listener> listener;
  tcp::endpoint bound;
  std::vector<std::thread> threads;
  std::atomic<bool> stopped{false};

  void statusTick() {
    status_timer->expires_after(state->options.status_period);
    status_timer->async_wait([this](beast::error_code ec) {
      if (ec) return;
      state->broadcastStatus();
      statusTick();
    });
  }
};

Dashboard::Dashboard(DashboardOptions options, SceneInfo scene) : impl_(std::make_unique<Impl>()) {
  if (options.web_root.empty()) options.web_root = defaultWebRoot();
  beast::error_code ec;
  const auto address = asio::ip::make_address(options.address, ec);
  if (ec) throw DashboardError("dashboard.address: '" + options.address + "' is not an IP address");
  const int threads = std::max(1, options.io_threads);
  // Before anything binds: a bad certificate or key is a configuration error (exit 2).
  std::shared_ptr<asio::ssl::context> tls;
  if (!options.tls_cert.empty() || !options.tls_key.empty()) {
    tls = makeTlsContext(options.tls_cert, options.tls_key);
  }
  raiseDescriptorLimit();  // before the first connection: 1024 is a few hundred clients
  try {
    impl_->state = std::make_shared<State>(impl_->ioc.get_executor(), std::move(options),
                                           std::move(scene), std::move(tls));
  } catch (const std::runtime_error& e) {
    throw DashboardError(std::string("dashboard: ") + e.what());
  }
  impl_->listener = std::make_shared<Listener>(
      impl_->ioc, tcp::endpoint(address, impl_->state->options.port), impl_->state);
  impl_->bound = impl_->listener->endpoint();
  impl_->listener->run();
  impl_->status_timer.emplace(impl_->ioc);
  impl_->statusTick();
  for (int i = 0; i < threads; ++i) {
    impl_->threads.emplace_back([this] { impl_->ioc.run(); });
  }
  spdlog::info("dashboard: listening on {} (web root {})", url(),
               impl_->state->files.root().string());
}

Dashboard::~Dashboard() {
  stop();
}

void Dashboard::stop() {
  if (impl_->stopped.exchange(true)) return;
  impl_->state->hub.stop();  // no more notifications into the sessions
  impl_->ioc.stop();         // abandons every session; their handlers die with the io_context
  for (auto& t : impl_->threads) t.join();
  impl_->threads.clear();
}

std::uint16_t Dashboard::port() const {
  return impl_->bound.port();
}

std::string Dashboard::url() const {
  const auto a = impl_->bound.address();
  const std::string host = a.is_v6() ? "[" + a.to_string() + "]" : a.to_string();
  return (impl_->state->tls ? "https://" : "http://") + host + ":" +
         std::to_string(impl_->bound.port()) + "/";
}

void Dashboard::publish(const FrameView& frame) {
  if (impl_->stopped.load(std::memory_order_relaxed)) return;
  State& s = *impl_->state;
  s.metrics.countFix(frame.fix.status, frame.fix.timings.total_us * 1e-6);
  if (s.wantsFixes()) {
    const auto now = std::chrono::system_clock::now().time_since_epoch();
    s.publishFix(
        toFixRecord(frame, std::chrono::duration_cast<std::chrono::nanoseconds>(now).count()),
        frame.fix);
  }
  if (s.hub.watchers() > 0) s.hub.offer(frame, app::steadyNowNs(), s.fpsOut());
}

void Dashboard::publishStatus(const app::StatsSnapshot& stats, const app::SourceStatus& source) {
  impl_->state->setReport(stats, source);
}

void Dashboard::setCanStatus(std::optional<CanStatus> status) {
  impl_->state->setCan(std::move(status));
}

}  // namespace irpos::dashboard
