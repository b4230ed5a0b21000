// The simulator's installation as a user sets it up: the LEDs' photometry learned once on a
// calibration flight (irpos-eval --photometry-from calibration_flight does the same), and, where
// a test says so, the flight controller's attitude (a simulated IMU from the ground truth,
// eval::simulatedImu). Shared by the integration tests of issue #11.
#pragma once

#include "evaluation.hpp"
#include "irpos/sim/scenario.hpp"
#include "irpos/vision/pipeline.hpp"

namespace irpos::integration {

inline constexpr double kImuSigmaDeg = 0.5;  // a flight controller's attitude estimate, 1-sigma

// Learned on another seed's calibration flight than any evaluated scenario; once per process.
inline const vision::PhotometricModel& installationPhotometry() {
  static const vision::PhotometricModel model = [] {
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
    return pipeline.photometry();
  }();
  return model;
}

}  // namespace irpos::integration
