#include "irpos/app/cli.hpp"

#include <CLI/CLI.hpp>
#include <string>

namespace irpos::app {

void addConfigOptions(CLI::App& app, std::string& config_path, Overrides& o) {
  app.add_option("-c,--config", config_path, "YAML config file (see service/app/irpos.yaml)");
  app.add_option("-s,--source", o.source, "frame source, one of:\n" + sourceHelp());
  app.add_option("--calibration", o.calibration, "camera calibration file");
  app.add_option("--site", o.site,
                 "site map YAML: several LED sets over one flight area (README, 'Site map')");
  app.add_flag_callback(
      "--no-loop", [&o] { o.sim_loop = false; }, "sim: stop at the end");
  app.add_flag_callback(
      "--drop-late-frames", [&o] { o.drop_late_frames = true; },
      "a source that is not live (a replay, a video, the simulator) runs at its own pace and "
      "drops the frames the vision thread is late for, like a camera (default: it waits, "
      "every frame is processed)");
  app.add_option("--exposure-us", o.exposure_us, "v4l2 manual exposure, microseconds");
  app.add_option("--gain", o.gain, "v4l2 manual gain, device units");
  dds::addDdsOptions(app, o.dds);
  app.add_option("--frame-id", o.frame_id, "header.frame_id of the poses (dds.frame_id)");
  app.add_option("--status-period", o.status_period_s, "status topic period, seconds");
  app.add_flag_callback(
      "--no-tracking", [&o] { o.tracking = false; }, "full search every frame");
  app.add_option("--record", o.record_dir,
                 "record frames, fixes and stamps into this replay folder (replaces a recording "
                 "there; replay it with --source dir:DIR)");
  app.add_option("--record-mcap", o.record_mcap,
                 "record fixes, poses, status and JPEG frames into this MCAP file (replaced if "
                 "it exists; open it in Foxglove or Lichtblick)");
  app.add_flag_callback(
      "--no-dashboard", [&o] { o.dashboard_enabled = false; }, "no dashboard server");
  const DashboardSettings defaults;
  app.add_option("--dashboard-address", o.dashboard_address,
                 "dashboard IP address to bind (default " + defaults.address + ")");
  app.add_option(
      "--dashboard-port", o.dashboard_port,
      "dashboard TCP port (default " + std::to_string(defaults.port) + "; 0: ephemeral, logged)");
  app.add_option("--dashboard-token", o.dashboard_token,
                 "dashboard access token (?token= or Authorization: Bearer)");
  app.add_option("--dashboard-web-root", o.dashboard_web_root, "folder of the dashboard page");
  app.add_option("--dashboard-max-fps", o.dashboard_max_fps, "MJPEG frame-rate cap per client");
}

}  // namespace irpos::app
