// The browser dashboard (dashboard/README.md) on threads of its own, never blocking the vision
// one, with its CAN panel fed by irpos-can-bridge's irpos/can_status while a bridge runs.
#include <spdlog/spdlog.h>

#include "irpos/common/exit_codes.hpp"
#include "irpos/dashboard/dashboard_sink.hpp"
#include "irpos/dds/can_status_reader.hpp"
#include "sinks.hpp"

namespace irpos::service {

namespace {

std::unique_ptr<dashboard::Dashboard> openDashboard(const SinkContext& c) {
  try {
    return std::make_unique<dashboard::Dashboard>(
        dashboard::dashboardOptions(c.config.dashboard),
        dashboard::sceneInfo(c.config, c.camera, c.version));
  } catch (const dashboard::DashboardConfigError& e) {
    // A TLS certificate or key that cannot be used; the message names the key.
    throw SinkError(common::kExitBadConfig, std::string("config: ") + e.what());
  } catch (const std::exception& e) {
    throw SinkError(
        1, std::string(e.what()) + " (another port: --dashboard-port, none: --no-dashboard)");
  }
}

// The dashboard's CAN panel; without it the page shows no bridge (a warning, not a failure).
std::unique_ptr<dds::CanStatusReader> readCanStatus(dds::ServicePublisher* publisher,
                                                    dashboard::Dashboard& dash) {
  if (publisher == nullptr) return nullptr;
  try {
    return std::make_unique<dds::CanStatusReader>(
        publisher->participant(), publisher->topics().can_status,
        [&dash](std::optional<dds::CanBridgeStatus> s) {
          if (!s) return dash.setCanStatus(std::nullopt);
          dash.setCanStatus(dashboard::CanStatus{
              s->summary(), s->fixes_sent, s->fixes_dropped, s->errors, s->reconnects,
              s->interface_name, s->last_error, s->fix_writer_state, s->fixes_refused,
              s->foreign_writers, s->fixes_received, s->fixes_skipped});
        });
  } catch (const std::exception& e) {
    spdlog::warn("dds: {}; the dashboard will show no CAN bridge", e.what());
    return nullptr;
  }
}

class OpenedDashboard final : public OpenedSink {
 public:
  explicit OpenedDashboard(const SinkContext& c)
      : dashboard_(openDashboard(c)),
        sink_(*dashboard_),
        can_status_(readCanStatus(c.publisher, *dashboard_)) {}
  runtime::FixSink& sink() override { return sink_; }

 private:
  // Destroyed in reverse: the CAN status reader (whose handler uses the dashboard) first.
  std::unique_ptr<dashboard::Dashboard> dashboard_;
  dashboard::DashboardSink sink_;
  std::unique_ptr<dds::CanStatusReader> can_status_;
};

}  // namespace

SinkRow detail::dashboardRow() {
  return {"dashboard", [](const app::ServiceConfig& c) { return c.dashboard.enabled; },
          [](const SinkContext& c) -> std::unique_ptr<OpenedSink> {
            return std::make_unique<OpenedDashboard>(c);
          }};
}

}  // namespace irpos::service
