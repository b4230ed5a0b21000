// irpos-sim: renders a simulator scenario into a replay folder (docs/replay-format.md).
#include <CLI/CLI.hpp>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "irpos/replay/replay.hpp"
#include "irpos/sim/scenario.hpp"

namespace {

namespace fs = std::filesystem;
using irpos::sim::GroundTruth;

constexpr int kBadArgs = 2;  // exit code for unusable arguments
constexpr const char* kExpectedCsv = "expected.csv";
constexpr const char* kExpectedHeader =
    "sequence,scenario,ax_px,ay_px,bx_px,by_px,cx_px,cy_px,a_visible,b_visible,c_visible,"
    "range_m,group_distance_m,fix_expected,scenario_frame,seed";

// Shortest round-trip text; empty for NaN (a point that does not project).
std::string number(double v) {
  if (!std::isfinite(v)) return {};
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), end);
}

std::string expectedRow(std::uint64_t sequence, const std::string& scenario, std::size_t index,
                        std::uint64_t seed, const GroundTruth& t) {
  std::string s = std::to_string(sequence) + "," + scenario;
  for (const auto& p : t.led_pixels_px) s += "," + number(p.x) + "," + number(p.y);
  for (const bool v : t.led_visible) s += v ? ",1" : ",0";
  s += "," + number(t.range_m) + "," + number(t.group_distance_m);
  s += std::string(t.fix_expected ? ",1," : ",0,") + std::to_string(index) + "," +
       std::to_string(seed);
  return s;
}

irpos::replay::FrameTruth replayTruth(const GroundTruth& t) {
  return {t.world_from_camera, t.group_distance_m, t.fix_expected};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Renders a simulator scenario (LED tripod seen by the MAV camera) into a replay folder:\n"
      "frame_NNNNNN.png, frames.csv with the camera ground truth, calibration.yaml."};
  std::string scenario, out, calibration, camera = "reference";
  std::size_t frames = 0, first = 0;
  std::uint64_t seed = 1;
  bool list = false, append = false, expected = false, force = false;
  app.add_option("--scenario", scenario, "Scenario to render (see --list)");
  app.add_option("--out", out, "Replay folder to write");
  app.add_option("--frames", frames, "Number of frames (default: all from --first on)");
  app.add_option("--first", first, "Index of the first scenario frame (default 0)");
  app.add_option("--seed", seed, "Noise and pose seed (default 1)");
  app.add_option("--calibration", calibration,
                 "Camera calibration to render with (OpenCV or ROS YAML; default: reference)")
      ->check(CLI::ExistingFile);
  app.add_option("--camera", camera,
                 "Built-in camera: reference (fx 345 px) or second (fx 520 px, other distortion); "
                 "--calibration overrides it")
      ->check(CLI::IsMember({"reference", "second"}));
  app.add_flag("--list", list, "List the scenarios and their frame counts, then exit");
  app.add_flag("--append", append,
               "Append to an existing replay; sequence numbers continue after its last frame");
  app.add_flag("--expected", expected,
               "Also write expected.csv: ground-truth LED pixels per frame (golden data)");
  app.add_flag("--force", force, "Replace an existing replay in --out");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kBadArgs;  // --help: 0; anything else: 2
  }

  irpos::sim::SimConfig config;
  config.seed = seed;
  if (camera == "second") config.camera = irpos::sim::secondCamera();
  if (list) {
    for (const auto& n : irpos::sim::scenarioNames()) {
      std::cout << n << " (" << irpos::sim::makeScenario(n, config)->frameCount() << " frames)\n";
    }
    return 0;
  }
  if (scenario.empty() || out.empty()) {
    std::cerr << "irpos-sim: --scenario and --out are required (see --help)\n";
    return kBadArgs;
  }
  try {
    if (!calibration.empty()) config.camera = irpos::vision::loadCameraModel(calibration);
  } catch (const irpos::vision::CalibrationError& e) {
    std::cerr << "irpos-sim: " << e.what() << "\n";
    return kBadArgs;
  }
  std::unique_ptr<irpos::sim::Scenario> sim;
  try {
    sim = irpos::sim::makeScenario(scenario, config);
  } catch (const std::invalid_argument& e) {
    std::cerr << "irpos-sim: " << e.what() << "\n";
    return kBadArgs;
  }
  const std::size_t count = sim->frameCount();
  if (first >= count || (frames > 0 && frames > count - first)) {
    std::cerr << "irpos-sim: --first " << first << " --frames " << frames << ": scenario "
              << scenario << " has frames 0.." << count - 1 << "\n";
    return kBadArgs;
  }
  if (frames == 0) frames = count - first;
  std::error_code ec;
  if (!append && !force && fs::exists(fs::path(out) / irpos::replay::kFramesCsv, ec)) {
    std::cerr << "irpos-sim: " << out << " already holds a replay; use --force or --append\n";
    return kBadArgs;
  }

  try {
    if (force && !append) {  // a replaced replay must not keep stale frames of the old one
      for (const auto& f : fs::directory_iterator(out, ec)) {
        const std::string n = f.path().filename().string();
        if ((n.rfind("frame_", 0) == 0 && f.path().extension() == ".png") || n == kExpectedCsv) {
          fs::remove(f.path());
        }
      }
    }
    using Mode = irpos::replay::ReplayWriter::Mode;
    irpos::replay::ReplayWriter writer(out, append ? Mode::kAppend : Mode::kCreate);
    writer.writeCalibration(config.camera);
    const fs::path expected_path = fs::path(out) / kExpectedCsv;
    std::ofstream exp;
    if (expected) {
      const bool had = append && fs::exists(expected_path, ec);
      exp.open(expected_path, had ? std::ios::app : std::ios::trunc);
      if (!exp) throw irpos::replay::ReplayError("cannot write " + expected_path.string());
      if (!had) exp << kExpectedHeader << '\n';
    }
    // Appending renumbers: sequences continue after the folder's last frame, stamps at fps.
    const std::uint64_t base = writer.lastSequence() ? *writer.lastSequence() + 1 : 0;
    for (std::size_t k = 0; k < frames; ++k) {
      const irpos::sim::SimFrame f = sim->frame(first + k);
      const std::uint64_t sequence = append ? base + k : f.sequence;
      const std::int64_t stamp =
          append ? std::llround(static_cast<double>(sequence) * 1e9 / config.fps) : f.stamp_ns;
      // A scene break of the scenario (independent snapshots) is marked for replays.
      writer.write(f.image, sequence, stamp, replayTruth(f.truth), !f.truth.continues_previous);
      if (expected) exp << expectedRow(sequence, scenario, first + k, seed, f.truth) << '\n';
    }
    if (expected && !exp.flush()) {
      throw irpos::replay::ReplayError("cannot write " + expected_path.string());
    }
    std::cout << "irpos-sim: wrote " << frames << " frame(s) of " << scenario << " to " << out
              << "\n";
  } catch (const std::exception& e) {
    std::cerr << "irpos-sim: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
