// v4l2:/dev/videoN: a camera through OpenCV's V4L2 backend with manual exposure and gain. Live:
// the service keeps the latest frame and reopens the camera with backoff when it disappears.
#include <spdlog/spdlog.h>

#include <filesystem>

#include "sources_detail.hpp"

namespace irpos::app::detail {
namespace {

std::unique_ptr<FrameSource> openV4l2(const std::string& uri, const std::string& device,
                                      const SourceOptions& o) {
  std::error_code ec;
  if (!std::filesystem::exists(device, ec)) {
    throw SourceError(uri + ": no such device '" + device + "'");
  }
  cv::VideoCapture cap(device, cv::CAP_V4L2);
  if (!cap.isOpened()) {
    throw SourceError(uri + ": '" + device +
                      "' cannot be opened (busy, no permission, or not a capture device)");
  }
  // Raw frames (GREY or YUYV), converted to mono here, instead of a round trip through BGR.
  cap.set(cv::CAP_PROP_CONVERT_RGB, 0);
  // The V4L2 backend passes these through: auto exposure 1 = V4L2_EXPOSURE_MANUAL, exposure in
  // the UVC unit of 100 us.
  const auto set = [&](int prop, double value, const char* what) {
    if (!cap.set(prop, value)) spdlog::warn("{}: the camera refused {} = {}", uri, what, value);
  };
  set(cv::CAP_PROP_AUTO_EXPOSURE, 1, "manual exposure");
  set(cv::CAP_PROP_EXPOSURE, o.exposure_us / 100.0, "exposure (100 us units)");
  set(cv::CAP_PROP_GAIN, o.gain, "gain");
  return captureSource(uri, std::move(cap), true, o.realtime, o.stall_timeout);
}

}  // namespace

SourceScheme v4l2Scheme() {
  return {.name = "v4l2",
          .target = "/dev/videoN",
          .help =
              "camera, manual exposure and gain; reopened with backoff (0.1 .. 5 s) if it "
              "disappears",
          .default_target = "",
          .live = true,
          .truth = false,
          .open = openV4l2,
          .check = nullptr,
          .calibration = nullptr};
}

}  // namespace irpos::app::detail
