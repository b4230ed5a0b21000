// irpos-service: camera frames in, poses out on DDS. Thin: the config, the source, the vision
// pipeline and the DDS publisher are libraries; this wires them and handles signals.
#include <pthread.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstring>
#include <iostream>
#include <optional>
#include <thread>

#include "irpos/app/cli.hpp"
#include "irpos/app/config.hpp"
#include "irpos/app/site_map.hpp"
#include "irpos/app/source.hpp"
#include "irpos/common/exit_codes.hpp"
#include "irpos/common/stop_signals.hpp"
#include "irpos/dashboard/dashboard_sink.hpp"
#include "irpos/dashboard/recording_channels.hpp"
#include "irpos/dds/can_status_reader.hpp"
#include "irpos/dds/imu_reader.hpp"
#include "irpos/dds/participant.hpp"
#include "irpos/dds/publisher.hpp"
#include "irpos/dds/security_config.hpp"
#include "irpos/runtime/attitude_feed.hpp"
#include "irpos/runtime/dds_sink.hpp"
#include "irpos/runtime/mcap_recording.hpp"
#include "irpos/runtime/photometry_store.hpp"
#include "irpos/runtime/recorder_sink.hpp"
#include "irpos/runtime/service.hpp"

#ifndef IRPOS_VERSION
#define IRPOS_VERSION "unknown"
#endif

namespace {

using namespace irpos;

using common::kExitBadConfig;

}  // namespace

int main(int argc, char** argv) {
  // Before any thread: SIGPIPE ignored (a closed log pipe must not kill positioning), and every
  // stop signal (INT TERM HUP QUIT USR1 USR2) left to the signal thread below.
  const sigset_t signals = common::blockStopSignals();
  CLI::App cli{
      "irpos-service: infrared LED positioning; publishes the camera pose on DDS "
      "(rt/irpos/fix, rt/irpos/pose, rt/irpos/pose_cov, rt/irpos/status)"};
  std::string config_path;
  app::Overrides overrides;
  app::addConfigOptions(cli, config_path, overrides);
  std::string log_level = "info";
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  cli.set_version_flag("--version", IRPOS_VERSION);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : kExitBadConfig;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));

  app::ServiceConfig config;
  vision::CameraModel camera;
  try {
    if (!config_path.empty()) config = app::loadConfig(config_path);
    app::applyOverrides(config, overrides);
    const auto problems = app::validate(config);
    if (!problems.empty()) {
      for (const auto& p : problems) spdlog::error("config: {}", p);
      return kExitBadConfig;
    }
    camera = app::resolveCamera(config);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitBadConfig;
  }
  // The installation's learned photometry: a damaged file stops the start rather than flying
  // with the look-alike check off until it is learned again.
  std::optional<vision::PhotometricModel> photometry;
  if (!config.photometry.state_file.empty()) {
    runtime::PhotometryLoad load = runtime::loadPhotometry(config.photometry.state_file);
    if (!load.error.empty()) {
      spdlog::error("config: {} (move it away to learn afresh)", load.error);
      return kExitBadConfig;
    }
    if (load.missing) {
      spdlog::info("photometry: no {} yet; learning from the first confirmed fixes",
                   config.photometry.state_file);
    } else {
      photometry = std::move(load.model);
      spdlog::info("photometry: {} fixes learned, from {}", photometry->fixes(),
                   config.photometry.state_file);
    }
  }

  // The XML profiles and DDS Security: every enclave file checked now, so a bad one is a named
  // config error.
  const dds::security::PlanResult security = dds::prepareDds(config.dds, "service");
  if (!security.plan) {
    spdlog::error("config: {}", security.error);
    return kExitBadConfig;
  }
  if (!security.plan->notice.empty()) spdlog::warn("dds security: {}", security.plan->notice);

  std::unique_ptr<app::FrameSource> source;
  try {
    source = app::openServiceSource(config.source, app::sourceOptions(config, camera));
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitBadConfig;
  }

  dds::PublisherConfig pc;
  pc.participant = dds::participantConfig(config.dds, *security.plan, "irpos");
  pc.ns = config.dds.ns;
  pc.vehicle = config.dds.vehicle;
  pc.frame_id = config.dds.frame_id;
  pc.body = runtime::bodyOutputs(config);
  std::unique_ptr<dds::ServicePublisher> publisher;
  try {
    publisher = std::make_unique<dds::ServicePublisher>(pc);
  } catch (const std::invalid_argument& e) {
    spdlog::error("dds: {}", e.what());
    return kExitBadConfig;
  } catch (const std::exception& e) {
    spdlog::error("dds: {}", e.what());
    return 1;
  }
  runtime::DdsSink dds_sink{*publisher, IRPOS_VERSION, app::bodyEstimatorParams(config)};
  runtime::FanoutSink sink;
  sink.add(dds_sink);  // first: it carries the latency budget
  // The browser dashboard (dashboard/README.md); its own threads, never blocking the vision one.
  std::unique_ptr<dashboard::Dashboard> dash;
  std::unique_ptr<dashboard::DashboardSink> dash_sink;
  if (config.dashboard.enabled) {
    try {
      dash = std::make_unique<dashboard::Dashboard>(
          dashboard::dashboardOptions(config.dashboard),
          dashboard::sceneInfo(config, camera, IRPOS_VERSION));
    } catch (const dashboard::DashboardConfigError& e) {
      spdlog::error("config: {}", e.what());  // a bad TLS certificate or key
      return kExitBadConfig;
    } catch (const std::exception& e) {
      spdlog::error("{} (another port: --dashboard-port, none: --no-dashboard)", e.what());
      return 1;
    }
    dash_sink = std::make_unique<dashboard::DashboardSink>(*dash);
    sink.add(*dash_sink);
  }
  // The dashboard's CAN panel: irpos-can-bridge's irpos/can_status, while a bridge runs.
  std::unique_ptr<dds::CanStatusReader> can_status;
  if (dash) {
    try {
      can_status = std::make_unique<dds::CanStatusReader>(
          publisher->participant(), publisher->topics().can_status,
          [&dash = *dash](std::optional<dds::CanBridgeStatus> s) {
            if (!s) return dash.setCanStatus(std::nullopt);
            dash.setCanStatus(dashboard::CanStatus{s->summary(), s->fixes_sent, s->fixes_dropped,
                                                   s->errors, s->reconnects, s->interface_name,
                                                   s->last_error, s->fix_writer_state,
                                                   s->fixes_refused, s->foreign_writers});
          });
    } catch (const std::exception& e) {
      spdlog::warn("dds: {}; the dashboard will show no CAN bridge", e.what());
    }
  }
  // --record / record.dir: frames, fixes and stamps into a replay folder, on its own thread.
  std::unique_ptr<runtime::RecorderSink> recorder;
  if (!config.record.dir.empty()) {
    runtime::RecorderOptions ro;
    ro.queue_frames = static_cast<std::size_t>(config.record.queue_frames);
    recorder = std::make_unique<runtime::RecorderSink>(
        config.record.dir,
        [dir = config.record.dir, camera] { return runtime::openReplayRecording(dir, camera); },
        ro);
    sink.add(*recorder);
  }
  // attitude.enable: the vehicle's IMU (sensor_msgs/Imu) on the service's participant. The
  // reader's thread only fills the feed's slot; the vision thread hands it to the pipeline.
  runtime::ServiceOptions service_options = runtime::serviceOptions(config);
  if (photometry) service_options.photometry = &*photometry;
  if (!config.site.empty()) {
    vision::SiteMap site;
    if (const auto problems = app::loadSiteMap(config.site, site); !problems.empty()) {
      // validate() read it a moment ago: it changed since.
      for (const auto& p : problems) spdlog::error("config: site: {}", p);
      return kExitBadConfig;
    }
    spdlog::info("site: {} LED sets from {}", site.sets.size(), config.site);
    service_options.site = std::move(site);
  }
  // irpos/site: the LED sets the pipeline uses (the map, or the one tripod as set 0), once, on a
  // latched topic, before the first fix: a reader joining at any time gets it.
  try {
    if (!publisher->publishSite(
            channels::contextFor(config, service_options.site.value_or(vision::SiteMap{})).site)) {
      spdlog::warn("dds: the site map could not be written on {}", publisher->topics().site);
    }
  } catch (const std::invalid_argument& e) {
    spdlog::error("config: site: {}", e.what());  // validate() bounds the ids: not reached
    return kExitBadConfig;
  }
  // --record-mcap / record.mcap: the shared channel table's messages (the ones the Foxglove
  // endpoint sends) into an MCAP file, on a recorder thread of its own with the same queue and
  // error handling as --record.
  std::unique_ptr<runtime::RecorderSink> mcap_recorder;
  if (!config.record.mcap.empty()) {
    mcap_recorder = std::make_unique<runtime::RecorderSink>(
        config.record.mcap,
        [path = config.record.mcap,
         rows = dashboard::recordingChannels(
             channels::contextFor(config, service_options.site.value_or(vision::SiteMap{})),
             config.dashboard.jpeg_quality)] {
          return runtime::openMcapRecording(path, rows, {"irpos-service " IRPOS_VERSION});
        },
        dashboard::mcapRecorderOptions(config.record.queue_frames));
    sink.add(*mcap_recorder);
  }
  std::unique_ptr<runtime::AttitudeFeed> attitude;
  std::unique_ptr<dds::ImuReader> imu_reader;
  if (config.attitude.enable) {
    const std::string topic = runtime::attitudeDdsTopic(config);  // validated above
    attitude = std::make_unique<runtime::AttitudeFeed>(runtime::imuMounting(config), topic);
    try {
      imu_reader = std::make_unique<dds::ImuReader>(
          publisher->participant(), topic,
          [&feed = *attitude](const dds::ImuSample& s) { feed.offer(s); });
    } catch (const std::exception& e) {
      spdlog::error("dds: {}", e.what());
      return 1;
    }
    service_options.attitude = attitude.get();
    spdlog::info("attitude: reading sensor_msgs/Imu on {}", topic);
  }
  runtime::Service service{app::toVisionConfig(config, camera), std::move(source), sink,
                           service_options};

  std::atomic<bool> finished{false};
  std::thread signal_thread([&] {
    int sig = 0;
    sigwait(&signals, &sig);
    if (!finished) spdlog::info("signal {} ({}): stopping", sig, strsignal(sig));
    service.stop();
  });
  std::string body_topics = publisher->topics().body;
  if (config.odometry.enable) body_topics += " " + publisher->topics().odom;
  if (config.odometry.tf) body_topics += " " + std::string(dds::kTfTopic);
  if (config.px4.enable) body_topics += " " + publisher->px4Topic();
  spdlog::info(
      "irpos-service {}: source {}, topics {} {} {} {} {}, domain {}, DDS Security {}",
      IRPOS_VERSION, config.source, publisher->topics().fix, publisher->topics().pose,
      publisher->topics().pose_cov, publisher->topics().status, body_topics, config.dds.domain_id,
      security.plan->enclave.empty() ? "off" : "on (enclave " + security.plan->enclave + ")");
  service.run();
  // run() returned by itself (a finite source ended) or after a signal; wake the signal thread.
  finished = true;
  pthread_kill(signal_thread.native_handle(), SIGTERM);
  signal_thread.join();
  const auto s = service.status();
  spdlog::info("stopped: {} frames in, {} out, {} dropped", s.stats.frames_in, s.stats.frames_out,
               s.stats.dropped);
  if (attitude) {
    spdlog::info("attitude: {} IMU samples, {} rejected, {} frames with a current attitude",
                 s.attitude.samples, s.attitude.rejected, s.attitude.frames);
  }
  // Each writes what is queued, logs what was recorded and dropped; the MCAP file gets its summary.
  if (recorder) recorder->close();
  if (mcap_recorder) mcap_recorder->close();
  return 0;
}
