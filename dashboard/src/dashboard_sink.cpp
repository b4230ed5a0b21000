#include "irpos/dashboard/dashboard_sink.hpp"

#include <algorithm>

#include "irpos/app/config.hpp"
#include "irpos/app/site_map.hpp"

namespace irpos::dashboard {

void DashboardSink::publish(const runtime::ProcessedFrame& frame) {
  const Eigen::Vector3d* truth =
      frame.truth != nullptr ? &frame.truth->world_from_camera.translation : nullptr;
  dashboard_.publish({frame.image, frame.fix, frame.blobs, frame.system_stamp_ns, truth});
}

void DashboardSink::publishStatus(const runtime::StatusReport& report) {
  dashboard_.publishStatus(report.stats, report.source);
}

SceneInfo sceneInfo(const app::ServiceConfig& config, const vision::CameraModel& camera,
                    const std::string& version) {
  SceneInfo s;
  s.version = version;
  s.source = config.source;
  // Where every frame carries its truth (the simulator), the page shows it.
  s.simulator = app::parseSourceUri(config.source).kind->truth;
  s.width_px = camera.width_px;
  s.height_px = camera.height_px;
  const vision::Pose world_from_tripod = app::worldFromTripod(config.vision);
  const auto leds = config.vision.leds.imageOrder();
  for (std::size_t i = 0; i < 3; ++i) s.leds_m[i] = world_from_tripod * leds[i];
  s.volume_min_m = config.vision.volume_min_m;
  s.volume_max_m = config.vision.volume_max_m;
  // The site map's LED sets for the Foxglove site map channel. validate() has read the file
  // already; if it changed since and no longer reads, the channel shows the one tripod (the
  // service itself then stops on it with the problem named).
  vision::SiteMap site;
  if (!config.site.empty() && !app::loadSiteMap(config.site, site).empty()) site = {};
  s.channels = channels::contextFor(config, std::move(site));
  return s;
}

DashboardOptions dashboardOptions(const app::DashboardSettings& d) {
  DashboardOptions o;
  o.address = d.address;
  o.port = static_cast<std::uint16_t>(d.port);
  o.token = d.token;
  o.tls_cert = d.tls_cert;
  o.tls_key = d.tls_key;
  o.tls_redirect_http = d.tls_redirect_http;
  o.allowed_hosts = d.allowed_hosts;
  o.max_clients = d.max_clients;
  // As many pending connections per address as client slots (a NAT's viewers, a burst of TLS
  // handshakes from one page), never fewer than the default.
  o.max_pending_per_address = std::max(o.max_pending_per_address, d.max_clients);
  o.web_root = d.web_root;
  o.max_fps = d.max_fps;
  o.jpeg_quality = d.jpeg_quality;
  return o;
}

}  // namespace irpos::dashboard
