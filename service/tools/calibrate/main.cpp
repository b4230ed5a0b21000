// irpos-calibrate: chessboard calibration of the camera from a folder of images or from a live
// source (the service's source URIs); writes the calibration YAML irpos-service reads. Thin: the
// work is in irpos_calib (service/calib).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "irpos/app/source.hpp"
#include "irpos/calib/calibration.hpp"
#include "progress.hpp"

namespace {

using namespace irpos;

constexpr int kExitBadInput = 2;  // bad flags, unreadable folder or source, unwritable output
constexpr int kExitRejected = 3;  // the views cannot determine the camera (too few, degenerate)

std::atomic<bool> g_stop{false};
extern "C" void onSignal(int) {
  g_stop = true;
}

struct LiveOptions {
  std::string source;             // service source URI
  std::size_t views = 20;         // stop after this many views
  calib::SelectorOptions select;  // when a view is taken
  int exposure_us = 0;            // v4l2 exposure, 0: the service default
  int gain = -1;                  // v4l2 gain, -1: the service default
  std::string save_dir;           // where the views' images go; empty: nowhere
};

// Frames from the source until enough views are taken, the source ends, 'q' + Enter or Ctrl-C.
// Enter takes the next frame with the board as a view (if it moved enough).
std::vector<calib::View> liveViews(const LiveOptions& o, const calib::BoardSpec& board,
                                   cv::Size& image_size) {
  app::SourceOptions so;
  so.loop = false;
  if (o.exposure_us > 0) so.exposure_us = o.exposure_us;
  if (o.gain >= 0) so.gain = o.gain;
  auto source = app::openServiceSource(o.source, so);  // throws SourceError
  std::atomic<int> asked{0};
  // Keys: a line on stdin; EOF (no terminal, e.g. CI) just ends the key reader.
  std::thread keys([&asked] {
    for (std::string line; std::getline(std::cin, line);) {
      if (line == "q") {
        g_stop = true;
        break;
      }
      ++asked;
    }
  });
  keys.detach();  // blocked in getline until the process ends
  std::fprintf(stderr,
               "irpos-calibrate: show the board; views are taken when it is found and has moved "
               "(Enter: take one now, q + Enter: finish)\n");
  calib::ViewSelector selector(o.select);
  std::vector<calib::View> views;
  while (!g_stop && views.size() < o.views) {
    std::optional<app::Frame> frame = source->next();
    if (!frame) {
      if (source->state() == app::SourceState::kEnded) break;
      continue;  // a live camera is being reopened
    }
    const auto corners = calib::findBoard(frame->image, board, /*fast=*/true);
    if (!corners) continue;
    const bool key = asked.load() > 0;
    if (!selector.offer(*corners, frame->stamp_ns, key)) continue;
    if (key) --asked;
    image_size = frame->image.size();
    const std::string name = "frame " + std::to_string(frame->sequence);
    views.push_back({name, *corners});
    std::fprintf(stderr, "view %zu/%zu: %s\n", views.size(), o.views, name.c_str());
    if (!o.save_dir.empty()) {
      std::filesystem::create_directories(o.save_dir);
      const auto path =
          std::filesystem::path(o.save_dir) / ("view_" + std::to_string(frame->sequence) + ".png");
      if (!cv::imwrite(path.string(), frame->image)) {
        spdlog::warn("cannot write '{}'", path.string());
      }
    }
  }
  return views;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "irpos-calibrate: chessboard calibration of the camera; writes the calibration "
      "YAML that irpos-service --calibration reads"};
  std::string images, output;
  LiveOptions live;
  std::string board_text = "9x6";
  double square_mm = 25;
  calib::CalibrationOptions co;
  bool k3 = false, manual = false, progress = false, quiet = false;
  auto* in_group = cli.add_option_group("input", "where the views come from (one of them)");
  auto* images_opt =
      in_group->add_option("-i,--images", images, "folder of images (png, jpg, bmp, pgm, tif)");
  auto* source_opt =
      in_group->add_option("-s,--source", live.source,
                           "live source as for irpos-service: v4l2:/dev/video0, file:, dir:");
  in_group->require_option(1);
  (void)images_opt;
  (void)source_opt;
  cli.add_option("-o,--output", output, "calibration YAML to write")->required();
  cli.add_option("-b,--board", board_text, "inner corners COLSxROWS (squares - 1), e.g. 9x6")
      ->capture_default_str();
  cli.add_option("--square-mm", square_mm, "side of one square, millimetres")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cli.add_option("--min-views", co.min_views, "fewer views are rejected")
      ->capture_default_str()
      ->check(CLI::Range(3, 1000));
  cli.add_option("--min-coverage", co.min_coverage,
                 "fraction of the image the boards must reach (10 x 10 cells)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cli.add_option("--min-board-fraction", co.min_board_fraction,
                 "the largest board must cover this fraction of the image")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cli.add_option("--min-tilt-deg", co.min_tilt_spread_deg,
                 "largest angle between two views' board normals, degrees")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 90.0));
  cli.add_flag("--k3", k3, "also estimate k3 (wide-angle lenses; needs many views)");
  cli.add_option("--views", live.views, "live: stop after this many views")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cli.add_option("--interval-s", live.select.interval_s,
                 "live: a view at most this often, seconds (source clock)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cli.add_flag("--manual", manual, "live: views only on Enter");
  cli.add_option("--min-move-px", live.select.min_move_px,
                 "live: the board must move this far (mean corner shift, px) between views")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--exposure-us", live.exposure_us, "live v4l2: manual exposure, microseconds")
      ->check(CLI::Range(1, 1000000));
  cli.add_option("--gain", live.gain, "live v4l2: manual gain")->check(CLI::NonNegativeNumber);
  cli.add_option("--save-views", live.save_dir, "live: also save the views' images here");
  cli.add_flag("--progress", progress, "folder: progress lines even when stderr is no terminal");
  cli.add_flag("-q,--quiet", quiet, "folder: no progress lines");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : kExitBadInput;
  }
  co.fix_k3 = !k3;
  if (manual) live.select.interval_s = -1;

  calib::BoardSpec board;
  try {
    board = calib::parseBoardSize(board_text, square_mm / 1000.0);
  } catch (const std::invalid_argument& e) {
    std::cerr << "irpos-calibrate: --board: " << e.what() << "\n";
    return kExitBadInput;
  }

  std::vector<calib::View> views;
  cv::Size image_size;
  try {
    if (!images.empty()) {
      tools::Progress bar(tools::progressMode(progress, quiet));
      bar.update(images, 0, 1);
      calib::FolderViews f = calib::loadFolderViews(images, board);
      bar.update(images, 1, 1);
      for (const auto& s : f.skipped) std::cerr << "skipped " << s.name << ": " << s.why << "\n";
      views = std::move(f.views);
      image_size = f.image_size;
    } else {
      std::signal(SIGINT, onSignal);
      std::signal(SIGTERM, onSignal);
      views = liveViews(live, board, image_size);
    }
  } catch (const std::exception& e) {
    std::cerr << "irpos-calibrate: " << e.what() << "\n";
    return kExitBadInput;
  }

  calib::CalibrationResult r;
  try {
    r = calib::calibrate(views, image_size, board, co);
  } catch (const calib::CalibrationRejected& e) {
    std::cerr << "irpos-calibrate: rejected: " << e.what() << "\n";
    return kExitRejected;
  }
  try {
    vision::saveCameraModel(r.camera, output);
    vision::loadCameraModel(output);  // what the service will do with it
  } catch (const std::exception& e) {
    std::cerr << "irpos-calibrate: " << e.what() << "\n";
    return kExitBadInput;
  }
  const auto& c = r.camera;
  std::printf("views: %zu, image %dx%d, coverage %.0f %%, tilt spread %.1f deg\n", views.size(),
              c.width_px, c.height_px, 100 * r.coverage, r.tilt_spread_deg);
  std::printf("RMS reprojection error: %.4f px\n", r.rms_px);
  for (std::size_t i = 0; i < views.size(); ++i) {
    std::printf("  %-32s %.4f px\n", views[i].name.c_str(), r.view_rms_px[i]);
  }
  std::printf("fx %.3f fy %.3f cx %.3f cy %.3f px; k1 %.6f k2 %.6f p1 %.6f p2 %.6f k3 %.6f\n",
              c.fx_px, c.fy_px, c.cx_px, c.cy_px, c.distortion[0], c.distortion[1], c.distortion[2],
              c.distortion[3], c.distortion[4]);
  std::printf("wrote %s (irpos-service --calibration %s)\n", output.c_str(), output.c_str());
  if (r.rms_px > 1.0) {
    std::fprintf(stderr,
                 "irpos-calibrate: warning: RMS %.2f px is high (expect < 0.5 px): look for "
                 "blurred or badly lit views in the list above and take them again\n",
                 r.rms_px);
  }
  return 0;
}
