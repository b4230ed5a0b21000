// file:<video>: a video file through OpenCV (FFmpeg), paced at its frame rate, ending at its
// last frame.
#include <filesystem>

#include "sources_detail.hpp"

namespace irpos::app::detail {
namespace {

std::unique_ptr<FrameSource> openFile(const std::string& uri, const std::string& path,
                                      const SourceOptions& o) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw SourceError(uri + ": no such file '" + path + "'");
  }
  // FFmpeg first: the catch-all also tries GStreamer and image sequences, which log noisily.
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  if (!cap.isOpened()) cap.open(path, cv::CAP_ANY);
  if (!cap.isOpened()) {
    throw SourceError(uri + ": '" + path + "' cannot be opened as a video (format or codec)");
  }
  return captureSource(uri, std::move(cap), false, o.realtime);
}

}  // namespace

SourceScheme fileScheme() {
  return {.name = "file",
          .target = "<video>",
          .help = "video file, converted to mono, at its frame rate",
          .default_target = "",
          .live = false,
          .truth = false,
          .open = openFile,
          .check = nullptr,
          .calibration = nullptr};
}

}  // namespace irpos::app::detail
