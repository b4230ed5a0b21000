// The simulator's installation as a user sets it up: the LEDs' photometry learned once on a
// calibration flight (irpos-eval --photometry-from calibration_flight does the same), and, where
// a test says so, the flight controller's attitude (a simulated IMU from the ground truth,
// eval::simulatedImu). Shared by the integration tests of issue #11.
#pragma once

#include <filesystem>
#include <fstream>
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

// The camera-to-IMU alignment (vision::AttitudeAlignment) the installation's pipeline learns on
// the same calibration flight flown with the simulated IMU (kImuSigmaDeg and its fixed mounting
// error: the same installation as the evaluated flights), as irpos-eval --imu-sigma-deg does.
// Cached in the build dir like the photometry (plain numbers).
inline const vision::AttitudeAlignment& installationAlignment() {
  static const vision::AttitudeAlignment alignment = [] {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    const auto stamp = ec ? 0 : fs::last_write_time(self, ec).time_since_epoch().count();
    const auto size = ec ? 0 : fs::file_size(self, ec);
    const fs::path cache =
        fs::path(IRPOS_TEST_CACHE_DIR) /
        ("installation_alignment_" + std::to_string(size) + "_" + std::to_string(stamp) + ".txt");
    vision::AttitudeAlignment::State st;
    if (!ec) {
      std::ifstream in(cache);
      for (int i = 0; i < 9; ++i) in >> st.ata(i / 3, i % 3);
      in >> st.atb.x() >> st.atb.y() >> st.atb.z() >> st.rr >> st.fixes;
      if (in) {
        if (auto a = vision::AttitudeAlignment::fromState(st)) return *a;
      }
    }
    vision::VisionConfig config;
    vision::Pipeline pipeline(config);
    pipeline.setPhotometry(installationPhotometry());
    sim::SimConfig sc;
    sc.camera = config.camera;
    sc.seed = 1001;
    const auto flight = sim::makeScenario("calibration_flight", sc);
    const eval::Processor process = [&pipeline](const cv::Mat& m, const vision::FrameInfo& i,
                                                bool restart) {
      if (restart) pipeline.reset();
      return pipeline.process(m, i);
    };
    eval::Options options;
    options.imu_sigma_deg = kImuSigmaDeg;
    eval::evaluate(*eval::simSource(*flight), process, options);
    if (!ec) {  // best effort: a cache
      const auto& s = pipeline.attitudeAlignment().state();
      const fs::path tmp = cache.string() + ".tmp";
      {
        std::ofstream out(tmp);
        out.precision(17);
        for (int i = 0; i < 9; ++i) out << s.ata(i / 3, i % 3) << " ";
        out << s.atb.x() << " " << s.atb.y() << " " << s.atb.z() << " " << s.rr << " " << s.fixes
            << "\n";
      }
      fs::rename(tmp, cache, ec);
    }
    return pipeline.attitudeAlignment();
  }();
  return alignment;
}

}  // namespace irpos::integration
