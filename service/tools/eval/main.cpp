// irpos-eval: accuracy and reliability of the vision pipeline on simulator scenarios or replay
// folders with ground truth. Prints a table (or --json) per scenario and distance.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "body_track.hpp"
#include "evaluation.hpp"
#include "irpos/baseline/paper_chain.hpp"
#include "irpos/replay/replay.hpp"
#include "irpos/sim/scenario.hpp"
#include "irpos/vision/camera_model.hpp"
#include "irpos/vision/evidence.hpp"
#include "progress.hpp"

namespace {

using namespace irpos;

// `irpos`: the pipeline is also kept in *keep (for --dump-wrong's blob details). With `site`,
// one Pipeline per LED set and the identification of vision::SitePipeline.
eval::Processor makeProcessor(const std::string& pipeline, const vision::VisionConfig& config,
                              const vision::PhotometricModel& photometry,
                              const vision::AttitudeAlignment& alignment,
                              const std::optional<vision::SiteMap>& site,
                              std::shared_ptr<vision::SitePipeline>* keep) {
  if (pipeline == "paper") {
    auto chain = std::make_shared<baseline::PaperChain>(config);
    return [chain](const cv::Mat& m, const vision::FrameInfo& i, bool) {
      return chain->process(m, i);
    };
  }
  if (pipeline == "simpleblob") {
    auto chain = std::make_shared<baseline::SimpleBlobChain>(config);
    return [chain](const cv::Mat& m, const vision::FrameInfo& i, bool) {
      return chain->process(m, i);
    };
  }
  auto p = site ? std::make_shared<vision::SitePipeline>(config, *site)
                : std::make_shared<vision::SitePipeline>(config);
  p->setPhotometry(photometry);
  p->setAttitudeAlignment(alignment);
  *keep = p;
  return [p](const cv::Mat& m, const vision::FrameInfo& i, bool restart) {
    if (restart) p->reset();
    return p->process(m, i);
  };
}

// One line per wrong fix: where it is and where the camera truly was (range, roll and pitch of
// the camera relative to the horizon), then per chosen image point the true LED it lies on
// (nearest projected LED within 3 px, '-' if none).
void writeWrongFix(std::FILE* out, const std::string& scenario, std::size_t index,
                   const eval::FrameSample& s, const vision::Fix& fix,
                   const vision::VisionConfig& config, const vision::SitePipeline* pipeline) {
  const vision::Pose& truth = *s.world_from_camera;
  const Eigen::Vector3d tripod = config.world_from_tripod.translation;
  std::fprintf(out,
               "%s %zu fix_expected %d range %.2f/%.2f roll %.1f/%.1f pitch %.1f/%.1f "
               "err %.2f m residual %.2f px tracking %d blobs %d |",
               scenario.c_str(), index, s.fix_expected ? 1 : 0, (fix.position_m - tripod).norm(),
               (truth.translation - tripod).norm(), vision::cameraRollDeg(fix.orientation),
               vision::cameraRollDeg(truth.rotation), vision::cameraPitchDeg(fix.orientation),
               vision::cameraPitchDeg(truth.rotation), (fix.position_m - truth.translation).norm(),
               fix.residual_px, fix.tracking ? 1 : 0, fix.blob_count);
  const vision::Pose camera_from_world = truth.inverse();
  const auto leds = config.leds.imageOrder();
  for (const auto& pt : fix.image_points_px) {
    char which = '-';
    double best = 3.0;
    for (int k = 0; k < 3; ++k) {
      const auto px =
          vision::project(config.camera, camera_from_world * (config.world_from_tripod * leds[k]));
      if (px && cv::norm(*px - pt) < best) best = cv::norm(*px - pt), which = "ABC"[k];
    }
    std::fprintf(out, " (%.1f,%.1f)%c", pt.x, pt.y, which);
    if (!pipeline) continue;
    // The blob the point came from: radius, area, peak, flux, elongation.
    const vision::Blob* blob = nullptr;
    for (const auto& b : pipeline->lastBlobs()) {
      if (!blob || cv::norm(b.centroid_px - pt) < cv::norm(blob->centroid_px - pt)) blob = &b;
    }
    if (blob) {
      std::fprintf(out, "[r %.1f a %d pk %d fx %.0f el %.2f", blob->radius_px, blob->area_px,
                   blob->peak_dn, blob->flux_dn, blob->elongation);
      // What the learned photometry expects of an LED where this pose puts the point's LED.
      const auto& model = pipeline->photometry();
      const auto k = static_cast<std::size_t>(&pt - fix.image_points_px.data());
      if (model.ready(config.photometry)) {
        const Eigen::Vector3d cam = config.world_from_tripod.inverse() * fix.position_m;
        const auto seen = vision::sightingsOf(cam, leds, fix.blob_radius_px,
                                              config.photometry.led_axis_tripod)[k];
        std::fprintf(out, " model %.2f at %.2f m cos %.2f",
                     model.predictRadiusPx(seen.range_m, seen.cos_emission), seen.range_m,
                     seen.cos_emission);
      }
      std::fprintf(out, "]");
    }
  }
  std::fprintf(out, "\n");
}

// One line per frame where a fix was expected and none came: why, the true range, then each true
// LED's projection followed by the blob nearest it (within 10 px; '-' none): radius, area,
// peak, flux, elongation, its distance from the projection. What tells a too-strict gate from a
// blob that is really not there.
void writeMissedFix(std::FILE* out, const std::string& scenario, std::size_t index,
                    const eval::FrameSample& s, const vision::Fix& fix,
                    const vision::VisionConfig& config, const vision::SitePipeline* pipeline) {
  std::fprintf(out, "%s %zu %s \"%s\" blobs %d", scenario.c_str(), index,
               std::string(vision::toString(fix.status)).c_str(), std::string(fix.detail).c_str(),
               fix.blob_count);
  if (s.world_from_camera) {
    const vision::Pose& truth = *s.world_from_camera;
    const vision::Pose camera_from_world = truth.inverse();
    // One set's LEDs: the range to its origin, then each LED's projection and its nearest blob.
    const auto writeSet = [&](const vision::Pose& world_from_set, const vision::LedLayout& layout) {
      const auto leds = layout.imageOrder();
      for (int k = 0; k < 3; ++k) {
        const auto px =
            vision::project(config.camera, camera_from_world * (world_from_set * leds[k]));
        if (!px) {
          std::fprintf(out, " %c:behind", "ABC"[k]);
          continue;
        }
        std::fprintf(out, " %c(%.1f,%.1f)", "ABC"[k], px -> x, px -> y);
        const vision::Blob* blob = nullptr;
        if (pipeline) {
          for (const auto& b : pipeline->lastBlobs()) {
            if (!blob || cv::norm(b.centroid_px - *px) < cv::norm(blob->centroid_px - *px)) {
              blob = &b;
            }
          }
        }
        if (blob && cv::norm(blob->centroid_px - *px) < 10) {
          std::fprintf(out, "[r %.1f a %d pk %d fx %.0f el %.2f d %.1f]", blob->radius_px,
                       blob->area_px, blob->peak_dn, blob->flux_dn, blob->elongation,
                       cv::norm(blob->centroid_px - *px));
        } else {
          std::fprintf(out, "[-]");
        }
      }
    };
    const auto writeRange = [&](const vision::Pose& world_from_set) {
      std::fprintf(out, " range %.2f roll %.1f pitch %.1f |",
                   (truth.translation - world_from_set.translation).norm(),
                   vision::cameraRollDeg(truth.rotation), vision::cameraPitchDeg(truth.rotation));
    };
    if (pipeline && pipeline->site().sets.size() > 1) {
      // Several sets: the projections of each set whose LEDs the truth has in view.
      for (const vision::LedSet& set : pipeline->site().sets) {
        const auto leds = set.leds.imageOrder();
        bool in_image = true;
        for (const auto& led : leds) {
          const auto px =
              vision::project(config.camera, camera_from_world * (set.world_from_set * led));
          in_image = in_image && px && px->x >= 0 && px->y >= 0 && px->x < config.camera.width_px &&
                     px->y < config.camera.height_px;
        }
        if (!in_image) continue;
        std::fprintf(out, " | set %d", set.id);
        writeRange(set.world_from_set);
        writeSet(set.world_from_set, set.leds);
      }
    } else {
      writeRange(config.world_from_tripod);
      writeSet(config.world_from_tripod, config.leds);
    }
  }
  // With several LED sets: what each set's pipeline said (the published failure is one of them).
  if (pipeline && pipeline->site().sets.size() > 1) {
    std::fprintf(out, " | sets:");
    for (std::size_t k = 0; k < pipeline->site().sets.size(); ++k) {
      const vision::Fix& r = pipeline->setResult(k);
      std::fprintf(out, " %d %s \"%s\";", pipeline->site().sets[k].id,
                   std::string(vision::toString(r.status)).c_str(), std::string(r.detail).c_str());
    }
  }
  std::fprintf(out, "\n");
}

// The configuration for replay folder `reader`: the camera of `calibration` if given, else the
// folder's calibration.yaml, else config's camera (the reference camera). A camera of another
// image size than the folder's frames is an error here, once, instead of BAD_INPUT on every
// frame without a word.
vision::VisionConfig folderConfig(const replay::ReplayReader& reader,
                                  const vision::VisionConfig& config,
                                  const std::string& calibration) {
  vision::VisionConfig dir_config = config;
  std::string camera_name = "calibration '" + calibration + "'";
  if (calibration.empty()) {
    const auto cam = reader.calibration();
    if (cam) dir_config.camera = *cam;
    camera_name = cam ? "its calibration.yaml" : "the reference camera (no --calibration)";
  }
  if (const auto why = replay::frameSizeMismatch(reader, dir_config.camera, camera_name)) {
    throw vision::CalibrationError(*why);
  }
  return dir_config;
}

// The installation's calibration flight: `from` is a scenario name or a replay folder. The
// pipeline tracks through it and learns the LEDs' photometry from its confirmed fixes, and, with
// the simulated IMU of the evaluated flights (imu_sigma_deg > 0: the same installation, the same
// mounting error), the camera-to-IMU alignment.
struct Learned {
  vision::PhotometricModel photometry;
  vision::AttitudeAlignment alignment;
};
Learned learnPhotometry(const std::string& from, vision::VisionConfig config,
                        const std::string& calibration, std::uint64_t seed, double imu_sigma_deg) {
  config.tracking.enabled = true;
  const auto names = sim::scenarioNames();
  const bool is_scenario = std::find(names.begin(), names.end(), from) != names.end();
  std::optional<replay::ReplayReader> reader;
  if (!is_scenario) {
    // A recorded flight is learned with its own camera, as it would be evaluated (--dir).
    reader.emplace(replay::ReplayReader::open(from));
    config = folderConfig(*reader, config, calibration);
  }
  vision::Pipeline pipeline(config);
  eval::Options options;
  options.imu_sigma_deg = imu_sigma_deg;
  const auto process = [&pipeline](const cv::Mat& m, const vision::FrameInfo& i, bool restart) {
    if (restart) pipeline.reset();
    return pipeline.process(m, i);
  };
  if (is_scenario) {
    sim::SimConfig sc;
    sc.camera = config.camera;
    sc.seed = seed + 1000;  // the calibration flight is another flight than the evaluated ones
    const auto scenario = sim::makeScenario(from, sc);
    eval::evaluate(*eval::simSource(*scenario), process, options);
  } else {
    eval::evaluate(*eval::replaySource(*reader, from, true), process, options);
  }
  return {pipeline.photometry(), pipeline.attitudeAlignment()};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "irpos-eval: valid-fix rate, wrong-fix rate, 3-D error and time per frame of the "
      "vision pipeline on simulated scenarios or replay folders with ground truth"};
  std::vector<std::string> scenarios;
  std::vector<std::string> dirs;
  std::string calibration;
  std::string pipeline = "irpos";
  std::string camera = "reference";
  std::string dump_wrong;
  std::string dump_missed;
  std::string photometry_from = "calibration_flight";
  double imu_sigma_deg = 0;
  std::size_t frames = 0;
  std::uint64_t seed = 1;
  bool json = false, progress = false, quiet = false, list = false, no_tracking = false,
       independent = false;
  std::vector<std::string> known_scenarios = sim::scenarioNames();
  for (const auto& n : sim::siteScenarioNames()) known_scenarios.push_back(n);
  app.add_option(
         "-s,--scenario", scenarios,
         "simulator scenario(s); default: all of one tripod (the LED-site scenarios " +
             [] {
               std::string s;
               for (const auto& n : sim::siteScenarioNames()) s += (s.empty() ? "" : ", ") + n;
               return s;
             }() +
             " run when named)")
      ->check(CLI::IsMember(known_scenarios));
  app.add_option("-d,--dir", dirs, "replay folder(s) (frames.csv + PNG frames)");
  app.add_option("-c,--calibration", calibration,
                 "camera calibration YAML (default: the folder's calibration.yaml, or the "
                 "reference camera)");
  app.add_option("--camera", camera,
                 "built-in camera for the scenarios and the pipeline: reference or second "
                 "(sim::secondCamera: fx 520 px, other distortion); --calibration overrides it")
      ->check(CLI::IsMember({"reference", "second"}));
  app.add_option("-p,--pipeline", pipeline, "irpos, paper (the paper's OpenCV chain) or simpleblob")
      ->check(CLI::IsMember({"irpos", "paper", "simpleblob"}));
  app.add_option("-n,--frames", frames, "at most this many frames per scenario (0: all)");
  app.add_option("--seed", seed, "simulator seed");
  app.add_flag("--no-tracking", no_tracking, "full search on every frame");
  app.add_flag("--independent", independent,
               "replay frames are independent snapshots (e.g. tests/data/golden): the pipeline "
               "restarts on every frame instead of carrying the last fix over");
  app.add_option("--dump-missed", dump_missed,
                 "write one line per frame where a fix was expected and none came to FILE: the "
                 "status, and per true LED its projection and the blob nearest it");
  app.add_option("--dump-wrong", dump_wrong,
                 "write one line per wrong fix to FILE: the chosen blobs, the resected and the "
                 "true pose, and which true LED each blob is");
  app.add_option("--photometry-from", photometry_from,
                 "the installation's calibration flight: a scenario or replay folder (with "
                 "--calibration's camera, else its calibration.yaml) processed (tracking on) "
                 "before the evaluation; the LED photometry learned on it "
                 "(vision::PhotometricModel) starts every evaluated pipeline. 'none': start "
                 "unlearned (the pipelines still learn on their own flights)");
  app.add_option("--imu-sigma-deg", imu_sigma_deg,
                 "give the pipeline a simulated flight-controller attitude from the ground truth "
                 "(1-sigma noise in degrees, plus a fixed 1 deg mounting error); 0: none")
      ->check(CLI::Range(0.0, 30.0));
  int stray_map_entries = vision::StrayMapParams{}.max_entries;
  app.add_option("--stray-map-entries", stray_map_entries,
                 "entries of the learned map of static IR sources (vision.stray_map_entries); "
                 "0: no map (the pipeline as before it)")
      ->check(CLI::Range(0, 4096))
      ->capture_default_str();
  bool body = false;
  std::vector<double> body_rpy_deg{0, 0, 0}, body_offset_m{0, 0, 0};
  body::VelocityFilterParams filter;
  app.add_flag("--body", body,
               "also the vehicle body's figures (irpos_body): body position error, velocity RMS "
               "against the truth's central difference, filter restarts");
  app.add_option("--body-rpy-deg", body_rpy_deg,
                 "the camera mounting, vehicle.body_from_camera.rpy_deg (roll pitch yaw)")
      ->expected(3)
      ->default_str("0 0 0");
  app.add_option("--body-offset-m", body_offset_m,
                 "the camera's offset in the body, vehicle.body_from_camera.offset_m (x y z)")
      ->expected(3)
      ->default_str("0 0 0");
  app.add_option("--body-jerk-psd", filter.jerk_psd_m2ps5,
                 "velocity filter jerk noise density, m^2/s^5 (odometry.jerk_psd_m2ps5)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--body-velocity-valid-sigma", filter.valid_sigma_mps,
                 "velocity valid only while its largest 1-sigma is at most this, m/s "
                 "(odometry.velocity_valid_sigma_mps)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  double body_max_range_m = 0;
  app.add_option("--body-max-range-m", body_max_range_m,
                 "body figures only over frames whose true range is at most this, metres (the "
                 "filter still runs on every frame); 0: every frame")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  std::string body_csv;
  app.add_option("--body-csv", body_csv,
                 "write every frame's body estimate, true velocity and velocity sigma as CSV "
                 "(with --body)");
  app.add_flag("--json", json, "print JSON instead of a table");
  app.add_flag("--progress", progress,
               "progress lines on stderr even when it is not a terminal (on a terminal: always)");
  app.add_flag("-q,--quiet", quiet, "no progress lines");
  app.add_flag("--list", list, "list the scenarios and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (list) {
    for (const auto& n : sim::scenarioNames()) std::cout << n << "\n";
    return 0;
  }
  if (scenarios.empty() && dirs.empty()) scenarios = sim::scenarioNames();

  std::unique_ptr<std::FILE, int (*)(std::FILE*)> dump(nullptr, &std::fclose);
  if (!dump_wrong.empty()) {
    dump.reset(std::fopen(dump_wrong.c_str(), "w"));
    if (!dump) {
      std::cerr << "irpos-eval: cannot write --dump-wrong file " << dump_wrong << "\n";
      return 2;
    }
  }
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> missed_dump(nullptr, &std::fclose);
  if (!dump_missed.empty()) {
    missed_dump.reset(std::fopen(dump_missed.c_str(), "w"));
    if (!missed_dump) {
      std::cerr << "irpos-eval: cannot write --dump-missed file " << dump_missed << "\n";
      return 2;
    }
  }
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> body_csv_file(nullptr, &std::fclose);
  if (!body_csv.empty()) {
    if (!body) {
      std::cerr << "irpos-eval: --body-csv needs --body\n";
      return 2;
    }
    body_csv_file.reset(std::fopen(body_csv.c_str(), "w"));
    if (!body_csv_file) {
      std::cerr << "irpos-eval: cannot write --body-csv file " << body_csv << "\n";
      return 2;
    }
    std::fputs(eval::kBodyCsvHeader, body_csv_file.get());
  }
  std::vector<eval::Row> rows;
  vision::PhotometricModel photometry;
  vision::AttitudeAlignment alignment;
  eval::Options options;
  options.max_frames = frames;
  options.imu_sigma_deg = imu_sigma_deg;
  if (body) {
    body::EstimatorParams p;
    p.mounting.body_from_camera = {
        body::bodyFromCameraRpy({body_rpy_deg[0], body_rpy_deg[1], body_rpy_deg[2]}),
        {body_offset_m[0], body_offset_m[1], body_offset_m[2]}};
    p.filter = filter;
    options.body = p;
    options.body_max_range_m = body_max_range_m;
    options.body_csv = body_csv_file.get();
  }
  // Frames, percent, frames/s and time left on stderr, once a second; stdout keeps the report.
  tools::Progress reporter(tools::progressMode(progress, quiet));
  const auto run = [&](const eval::FrameSource& source, const vision::VisionConfig& config,
                       const std::optional<vision::SiteMap>& site = std::nullopt) {
    if (reporter.enabled()) {
      options.progress = [&reporter, &source](std::size_t done, std::size_t total) {
        reporter.update(source.name(), done, total);
      };
    }
    options.world_from_tripod = config.world_from_tripod;
    options.orientation = config.orientation;
    options.site = site;
    options.camera = config.camera;
    std::shared_ptr<vision::SitePipeline> kept;
    const eval::Processor processor =
        makeProcessor(pipeline, config, photometry, alignment, site, &kept);
    options.single_set_position = nullptr;
    if (kept && site) {
      // The published set's own pose: what the joint solve started from.
      options.single_set_position = [&kept](const vision::Fix& fix) {
        std::optional<Eigen::Vector3d> p;
        for (std::size_t k = 0; k < kept->site().sets.size(); ++k) {
          if (kept->site().sets[k].id == fix.led_set) p = kept->setResult(k).position_m;
        }
        return p;
      };
    }
    if (dump) {
      options.on_wrong = [&, name = source.name()](std::size_t i, const eval::FrameSample& s,
                                                   const vision::Fix& fix) {
        writeWrongFix(dump.get(), name, i, s, fix, config, kept.get());
      };
    }
    if (missed_dump) {
      options.on_missed = [&, name = source.name()](std::size_t i, const eval::FrameSample& s,
                                                    const vision::Fix& fix) {
        writeMissedFix(missed_dump.get(), name, i, s, fix, config, kept.get());
      };
    }
    const auto r = eval::evaluate(source, processor, options);
    rows.insert(rows.end(), r.begin(), r.end());
  };
  try {
    vision::VisionConfig config;
    config.tracking.enabled = !no_tracking;
    config.stray_map.max_entries = stray_map_entries;
    if (camera == "second") config.camera = sim::secondCamera();
    if (!calibration.empty()) config.camera = vision::loadCameraModel(calibration);
    // The scenarios and folders are checked (folders opened, their cameras resolved) before the
    // calibration flight is learned (a minute or more), so bad input is said at once.
    for (const auto& name : scenarios) {
      if (pipeline != "irpos" && sim::scenarioSite(name)) {
        throw std::invalid_argument("scenario " + name +
                                    " has several LED sets: only -p irpos knows a site map");
      }
    }
    std::vector<std::pair<replay::ReplayReader, vision::VisionConfig>> folders;
    for (const auto& dir : dirs) {
      auto reader = replay::ReplayReader::open(dir);
      vision::VisionConfig dir_config = folderConfig(reader, config, calibration);
      folders.emplace_back(std::move(reader), std::move(dir_config));
    }
    if (photometry_from != "none" && pipeline == "irpos") {
      Learned learned = learnPhotometry(photometry_from, config, calibration, seed, imu_sigma_deg);
      photometry = learned.photometry;
      alignment = learned.alignment;
      if (imu_sigma_deg > 0) {
        const Eigen::Vector3d w = alignment.rotationRad() * 180.0 / 3.141592653589793;
        std::cerr << "irpos-eval: camera-to-IMU alignment learned on " << photometry_from << ": "
                  << alignment.fixes() << " fixes, rotation (" << w.x() << ", " << w.y() << ", "
                  << w.z() << ") deg, residual sigma "
                  << alignment.sigmaRad() * 180.0 / 3.141592653589793 << " deg"
                  << (alignment.ready(config.orientation) ? "" : " (not enough: unused)") << "\n";
      }
      std::cerr << "irpos-eval: photometry learned on " << photometry_from << ": "
                << photometry.fixes() << " fixes, " << photometry.minRangeM() << "-"
                << photometry.maxRangeM() << " m, cos >= " << photometry.minCosEmission()
                << ", sigma(ln r) at 2/5/10 m " << photometry.sigmaLn(2, config.photometry) << "/"
                << photometry.sigmaLn(5, config.photometry) << "/"
                << photometry.sigmaLn(10, config.photometry)
                << (photometry.ready(config.photometry) ? "" : " (not enough: unused)") << "\n";
    }
    for (const auto& name : scenarios) {
      sim::SimConfig sc;
      sc.camera = config.camera;
      sc.seed = seed;
      const auto scenario = sim::makeScenario(name, sc);
      if (const auto site = sim::scenarioSite(name)) {
        // The flight area and the level-flight prior of the site; no floor reflections (the
        // sets stand at different heights, and the simulator draws none for them).
        vision::VisionConfig site_config = config;
        site_config.plausibility.volume_min_m = site->volume_min_m;
        site_config.plausibility.volume_max_m = site->volume_max_m;
        site_config.orientation.max_abs_roll_deg = site->max_abs_roll_deg;
        site_config.orientation.max_abs_pitch_deg = site->max_abs_pitch_deg;
        site_config.led_height_above_floor_m = 0;
        run(*eval::simSource(*scenario), site_config, site->map);
        continue;
      }
      run(*eval::simSource(*scenario), config);
    }
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      run(*eval::replaySource(folders[i].first, dirs[i], !independent), folders[i].second);
    }
  } catch (const std::exception& e) {
    std::cerr << "irpos-eval: " << e.what() << "\n";
    // Bad input (calibration, replay folder, scenario or configuration): exit 2 like bad flags.
    const bool bad_input = dynamic_cast<const vision::CalibrationError*>(&e) ||
                           dynamic_cast<const replay::ReplayError*>(&e) ||
                           dynamic_cast<const std::invalid_argument*>(&e);
    return bad_input ? 2 : 1;
  }
  std::cout << (json ? eval::formatJson(rows, pipeline) + "\n" : eval::formatTable(rows));
  return 0;
}
