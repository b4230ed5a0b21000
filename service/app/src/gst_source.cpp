// gst:<pipeline>: a camera through a GStreamer pipeline ending in appsink, by OpenCV's GStreamer
// backend: network cameras (rtspsrc), CSI cameras whose driver is a GStreamer element
// (nvarguscamerasrc, libcamerasrc), anything V4L2 cannot open directly. Live like v4l2: the
// service keeps the latest frame and reopens the pipeline with backoff when it ends or fails.
#include <opencv2/videoio/registry.hpp>

#include "sources_detail.hpp"

namespace irpos::app::detail {

namespace {

std::vector<std::string> checkPipeline(const std::string& pipeline) {
  std::vector<std::string> problems;
  if (!cv::videoio_registry::hasBackend(cv::CAP_GSTREAMER)) {
    problems.emplace_back("this OpenCV has no GStreamer backend (cv::CAP_GSTREAMER)");
  }
  // OpenCV takes the frames from the pipeline's appsink: without one it opens nothing, and says
  // so only in GStreamer's own log.
  if (pipeline.find("appsink") == std::string::npos) {
    problems.emplace_back(
        "the pipeline has no appsink (end it with '! appsink', which OpenCV "
        "takes the frames from)");
  }
  return problems;
}

std::unique_ptr<FrameSource> openPipeline(const std::string& uri, const std::string& pipeline,
                                          const SourceOptions& o) {
  if (const auto problems = checkPipeline(pipeline); !problems.empty()) {
    throw SourceError(uri + ": " + problems.front());
  }
  cv::VideoCapture cap(pipeline, cv::CAP_GSTREAMER);
  if (!cap.isOpened()) {
    throw SourceError(uri +
                      ": the GStreamer pipeline does not start (an element or plugin missing, a "
                      "camera absent or busy; GStreamer's log above says which)");
  }
  return captureSource(uri, std::move(cap), true, o.realtime, o.stall_timeout);
}

}  // namespace

SourceScheme gstScheme() {
  return {.name = "gst",
          .target = "<pipeline>",
          .help =
              "GStreamer pipeline ending in appsink (network and CSI cameras), converted to "
              "mono; reopened with backoff like v4l2",
          .default_target = "",
          .live = true,
          .truth = false,
          .open = openPipeline,
          .check = checkPipeline,
          .calibration = nullptr};
}

}  // namespace irpos::app::detail
