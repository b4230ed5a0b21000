// Test helper for the irpos-calibrate command-line test: writes chessboard images rendered with
// a known camera into a folder (or, with --replay, a replay folder for the dir: source).
//   irpos-calib-render-views OUT [good|parallel|few] [--replay]
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "irpos/replay/replay.hpp"
#include "render_board.hpp"

int main(int argc, char** argv) {
  using namespace irpos;
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s OUT good|parallel|few [--replay]\n", argv[0]);
    return 2;
  }
  const std::string out = argv[1], kind = argv[2];
  const bool as_replay = argc > 3 && std::string(argv[3]) == "--replay";
  vision::CameraModel cam = vision::CameraModel::reference();
  cam.fx_px = 352.0;
  cam.fy_px = 349.0;
  cam.distortion = {-0.27, 0.075, 0.0, 0.0, 0.0};
  const calib::BoardSpec board;
  auto poses = kind == "parallel" ? calib::testing::parallelPoses(cam, board)
                                  : calib::testing::goodPoses(cam, board);
  if (kind == "few") poses.resize(5);
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  std::optional<replay::ReplayWriter> writer;
  if (as_replay) writer.emplace(out);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const cv::Mat img = calib::testing::renderBoard(cam, board, poses[i], i);
    if (writer) {
      writer->write(img, i, static_cast<std::int64_t>(i) * 100'000'000);  // 10 fps
    } else {
      cv::imwrite(out + "/view_" + std::to_string(100 + i) + ".png", img);
    }
  }
  std::printf("wrote %zu %s views (fx 352, fy 349, k1 -0.27) to %s\n", poses.size(), kind.c_str(),
              out.c_str());
  return 0;
}
