// file:<video>: a video file through OpenCV (FFmpeg), paced at its frame rate, ending at its
// last frame.
#include <algorithm>
#include <filesystem>
#include <opencv2/videoio/registry.hpp>

#include "sources_detail.hpp"

namespace irpos::app::detail {

std::vector<cv::VideoCaptureAPIs> fileBackends(const std::vector<cv::VideoCaptureAPIs>& stream) {
  std::vector<cv::VideoCaptureAPIs> out;
  if (std::find(stream.begin(), stream.end(), cv::CAP_FFMPEG) != stream.end()) {
    out.push_back(cv::CAP_FFMPEG);
  }
  for (const auto api : stream) {
    if (api != cv::CAP_FFMPEG && api != cv::CAP_V4L2 && api != cv::CAP_GPHOTO2) out.push_back(api);
  }
  return out;
}

namespace {

std::unique_ptr<FrameSource> openFile(const std::string& uri, const std::string& path,
                                      const SourceOptions& o) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw SourceError(uri + ": no such file '" + path + "'");
  }
  // FFmpeg first (the others log noisily on what they cannot read); no camera driver
  // (fileBackends says why).
  cv::VideoCapture cap;
  for (const auto api : fileBackends(cv::videoio_registry::getStreamBackends())) {
    if (cap.open(path, api)) break;
  }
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
