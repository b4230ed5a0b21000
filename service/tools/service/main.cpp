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
#include <vector>

#include "irpos/app/cli.hpp"
#include "irpos/app/config.hpp"
#include "irpos/app/site_map.hpp"
#include "irpos/app/source.hpp"
#include "irpos/channels/channels.hpp"
#include "irpos/common/exit_codes.hpp"
#include "irpos/common/stop_signals.hpp"
#include "irpos/dds/imu_reader.hpp"
#include "irpos/dds/participant.hpp"
#include "irpos/dds/publisher.hpp"
#include "irpos/runtime/attitude_feed.hpp"
#include "irpos/runtime/dds_sink.hpp"
#include "irpos/runtime/photometry_store.hpp"
#include "irpos/runtime/service.hpp"
#include "sinks.hpp"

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
  // A source that defines its own flight area (sim:hall): applied to the config before anything
  // reads it, so the pipeline, the dashboard and irpos/site all see the source's scene.
  std::optional<vision::SiteMap> source_site;
  try {
    if (!config_path.empty()) config = app::loadConfig(config_path);
    app::applyOverrides(config, overrides);
    const auto problems = app::validate(config);
    if (!problems.empty()) {
      for (const auto& p : problems) spdlog::error("config: {}", p);
      return kExitBadConfig;
    }
    camera = app::resolveCamera(config);
    source_site = app::applySourceSite(config);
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
  const std::optional<dds::security::Plan> security = dds::prepareDdsLogged(config.dds, "service");
  if (!security) return kExitBadConfig;

  std::unique_ptr<app::FrameSource> source;
  try {
    source = app::openServiceSource(config.source, app::sourceOptions(config, camera));
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitBadConfig;
  }

  dds::PublisherConfig pc;
  pc.participant = dds::participantConfig(config.dds, *security, "irpos");
  pc.ns = config.dds.ns;
  pc.vehicle = config.dds.vehicle;
  pc.frame_id = config.dds.frame_id;
  pc.body = runtime::bodyOutputs(config);
  std::unique_ptr<dds::ServicePublisher> publisher;
  try {
    publisher = std::make_unique<dds::ServicePublisher>(pc);
  } catch (const std::exception& e) {
    return dds::reportDdsFailure(e);
  }

  runtime::ServiceOptions service_options = runtime::serviceOptions(config);
  if (photometry) service_options.photometry = &*photometry;
  if (source_site) {
    spdlog::info("site: {} LED sets of {} (its flight volume and roll/pitch bounds)",
                 source_site->sets.size(), config.source);
    service_options.site = std::move(source_site);
  } else if (!config.site.empty()) {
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

  runtime::DdsSink dds_sink{*publisher, IRPOS_VERSION, app::bodyEstimatorParams(config)};
  runtime::FanoutSink sink;
  sink.add(dds_sink);  // first: it carries the latency budget
  // The other outputs (dashboard, --record, --record-mcap): the rows of sinks.cpp that the
  // config asks for, each on threads of its own, never blocking the vision thread.
  std::vector<std::unique_ptr<service::OpenedSink>> outputs;
  try {
    outputs =
        service::openSinks({config, camera, service_options.site ? &*service_options.site : nullptr,
                            publisher.get(), IRPOS_VERSION});
  } catch (const service::SinkError& e) {
    spdlog::error("{}", e.what());
    return e.exit_code;
  }
  for (const auto& output : outputs) sink.add(output->sink());

  // attitude.enable: the vehicle's IMU (sensor_msgs/Imu) on the service's participant. The
  // reader's thread only fills the feed's slot; the vision thread hands it to the pipeline.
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
  spdlog::info("irpos-service {}: source {}, topics {} {} {} {} {}, domain {}, DDS Security {}",
               IRPOS_VERSION, config.source, publisher->topics().fix, publisher->topics().pose,
               publisher->topics().pose_cov, publisher->topics().status, body_topics,
               config.dds.domain_id, dds::securitySummary(*security));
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
  for (const auto& output : outputs) output->close();
  return 0;
}
