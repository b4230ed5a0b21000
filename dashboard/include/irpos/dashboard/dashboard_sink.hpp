// The dashboard as one of irpos-service's FixSinks (plugged into the FanoutSink after the DDS
// sink). A separate target (irpos_dashboard_sink), so irpos_dashboard itself needs no runtime
// and no DDS.
#pragma once

#include "irpos/app/config.hpp"
#include "irpos/dashboard/dashboard.hpp"
#include "irpos/runtime/service.hpp"

namespace irpos::dashboard {

class DashboardSink final : public runtime::FixSink {
 public:
  // Borrows the dashboard, which must outlive the sink.
  explicit DashboardSink(Dashboard& dashboard) : dashboard_(dashboard) {}

  void publish(const runtime::ProcessedFrame& frame) override;
  void publishStatus(const runtime::StatusReport& report) override;

 private:
  Dashboard& dashboard_;
};

// The hello message's scene from the service's configuration and camera, with the Foxglove
// channels' context (its site map read from config.site).
SceneInfo sceneInfo(const app::ServiceConfig& config, const vision::CameraModel& camera,
                    const std::string& version);
// DashboardOptions from the config's dashboard section.
DashboardOptions dashboardOptions(const app::DashboardSettings& settings);

}  // namespace irpos::dashboard
