// The simulator's installation as a user sets it up: the LEDs' photometry learned once on a
// calibration flight (irpos-eval --photometry-from calibration_flight does the same), and, where
// a test says so, the flight controller's attitude (a simulated IMU from the ground truth,
// eval::simulatedImu). Shared by the integration tests of issue #11.
#pragma once

#include <filesystem>
#include <string>

#include "evaluation.hpp"
#include "irpos/runtime/photometry_store.hpp"
#include "irpos/sim/scenario.hpp"
#include "irpos/vision/pipeline.hpp"

namespace irpos::integration {

inline constexpr double kImuSigmaDeg = 0.5;  // a flight controller's attitude estimate, 1-sigma

// Learned on another seed's calibration flight than any evaluated scenario. Once per build of
// the test binary: every test is its own process (gtest_discover_tests), and the flight takes
// 20-60 s, so the first process keeps the model in the build dir (runtime::savePhotometry,
// atomic) under a name of this binary's size and time, and the others load it. A rebuilt binary
// (any change to the vision core or the simulator) has another name and learns afresh.
inline const vision::PhotometricModel& installationPhotometry() {
  static const vision::PhotometricModel model = [] {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    const auto stamp = ec ? 0 : fs::last_write_time(self, ec).time_since_epoch().count();
    const auto size = ec ? 0 : fs::file_size(self, ec);
    const fs::path cache =
        fs::path(IRPOS_TEST_CACHE_DIR) /
        ("installation_photometry_" + std::to_string(size) + "_" + std::to_string(stamp) + ".json");
    if (!ec) {
      if (runtime::PhotometryLoad load = runtime::loadPhotometry(cache); load.model) {
        return *load.model;
      }
    }
    vision::VisionConfig config;
    vision::Pipeline pipeline(config);
    sim::SimConfig sc;
    sc.camera = config.camera;
    sc.seed = 1001;
    const auto flight = sim::makeScenario("calibration_flight", sc);
    const eval::Processor process = [&pipeline](const cv::Mat& m, const vision::FrameInfo& i,
                                                bool restart) {
      if (restart) pipeline.reset();
      return pipeline.process(m, i);
    };
    eval::evaluate(*eval::simSource(*flight), process, eval::Options{});
    if (!ec) runtime::savePhotometry(pipeline.photometry(), cache);  // best effort: a cache
    return pipeline.photometry();
  }();
  return model;
}

}  // namespace irpos::integration
