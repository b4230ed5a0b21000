// irpos-eval: accuracy and reliability of the vision pipeline on simulator scenarios or replay
// folders with ground truth. Prints a table (or --json) per scenario and distance.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "evaluation.hpp"
#include "irpos/baseline/paper_chain.hpp"
#include "irpos/replay/replay.hpp"
#include "irpos/sim/scenario.hpp"
#include "progress.hpp"

namespace {

using namespace irpos;

eval::Processor makeProcessor(const std::string& pipeline, const vision::VisionConfig& config) {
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
  auto p = std::make_shared<vision::Pipeline>(config);
  return [p](const cv::Mat& m, const vision::FrameInfo& i, bool restart) {
    if (restart) p->reset();
    return p->process(m, i);
  };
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
  std::size_t frames = 0;
  std::uint64_t seed = 1;
  bool json = false, progress = false, quiet = false, list = false, no_tracking = false,
       independent = false;
  app.add_option("-s,--scenario", scenarios, "simulator scenario(s); default: all")
      ->check(CLI::IsMember(sim::scenarioNames()));
  app.add_option("-d,--dir", dirs, "replay folder(s) (frames.csv + PNG frames)");
  app.add_option("-c,--calibration", calibration,
                 "camera calibration YAML (default: the folder's calibration.yaml, or the "
                 "reference camera)");
  app.add_option("-p,--pipeline", pipeline, "irpos, paper (the paper's OpenCV chain) or simpleblob")
      ->check(CLI::IsMember({"irpos", "paper", "simpleblob"}));
  app.add_option("-n,--frames", frames, "at most this many frames per scenario (0: all)");
  app.add_option("--seed", seed, "simulator seed");
  app.add_flag("--no-tracking", no_tracking, "full search on every frame");
  app.add_flag("--independent", independent,
               "replay frames are independent snapshots (e.g. tests/data/golden): the pipeline "
               "restarts on every frame instead of carrying the last fix over");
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

  std::vector<eval::Row> rows;
  eval::Options options;
  options.max_frames = frames;
  // Frames, percent, frames/s and time left on stderr, once a second; stdout keeps the report.
  tools::Progress reporter(tools::progressMode(progress, quiet));
  const auto run = [&](const eval::FrameSource& source, const vision::VisionConfig& config) {
    if (reporter.enabled()) {
      options.progress = [&reporter, &source](std::size_t done, std::size_t total) {
        reporter.update(source.name(), done, total);
      };
    }
    options.world_from_tripod = config.world_from_tripod;
    const auto r = eval::evaluate(source, makeProcessor(pipeline, config), options);
    rows.insert(rows.end(), r.begin(), r.end());
  };
  try {
    vision::VisionConfig config;
    config.tracking.enabled = !no_tracking;
    if (!calibration.empty()) config.camera = vision::loadCameraModel(calibration);
    for (const auto& name : scenarios) {
      sim::SimConfig sc;
      sc.camera = config.camera;
      sc.seed = seed;
      const auto scenario = sim::makeScenario(name, sc);
      run(*eval::simSource(*scenario), config);
    }
    for (const auto& dir : dirs) {
      const auto reader = replay::ReplayReader::open(dir);
      vision::VisionConfig dir_config = config;
      std::string camera_name = "calibration '" + calibration + "'";
      if (calibration.empty()) {
        const auto cam = reader.calibration();
        if (cam) dir_config.camera = *cam;
        camera_name = cam ? "its calibration.yaml" : "the reference camera (no --calibration)";
      }
      // Once, here, instead of BAD_INPUT on every frame without a word.
      if (const auto why = replay::frameSizeMismatch(reader, dir_config.camera, camera_name)) {
        throw vision::CalibrationError(*why);
      }
      run(*eval::replaySource(reader, dir, !independent), dir_config);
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
