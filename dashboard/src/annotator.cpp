#include "annotator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>

#include "messages.hpp"

namespace irpos::dashboard {
namespace {

const cv::Scalar kBlobColour{255, 200, 0};    // BGR: light blue, every blob
const cv::Scalar kOkColour{80, 220, 80};      // green: triplet of a valid fix
const cv::Scalar kBadColour{0, 140, 255};     // orange: triplet without a valid fix
const cv::Scalar kTextColour{255, 255, 255};  // white text on a dark band

cv::Point toPixel(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
}

}  // namespace

bool hasTriplet(vision::FixStatus s) {
  using vision::FixStatus;
  return s == FixStatus::Ok || s == FixStatus::Ambiguous || s == FixStatus::NoSolution ||
         s == FixStatus::Implausible;
}

Annotation toAnnotation(const vision::Fix& fix, double fps) {
  return {fix.status, fix.image_points_px, fix.threshold_dn, fix.background_dn, fix.sequence, fps};
}

void annotate(const cv::Mat& image, const std::vector<vision::Blob>& blobs, const Annotation& info,
              cv::Mat& out) {
  if (image.channels() == 1) {
    cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  } else {
    image.copyTo(out);
  }
  for (const auto& b : blobs) {
    const int r = std::max(5, static_cast<int>(std::lround(b.radius_px * 1.5 + 3)));
    cv::circle(out, toPixel(b.centroid_px), r, kBlobColour, 1, cv::LINE_AA);
  }
  if (hasTriplet(info.status)) {
    static constexpr std::array<const char*, 3> kLabels{"R", "F", "L"};  // A, B, C
    const cv::Scalar colour = info.status == vision::FixStatus::Ok ? kOkColour : kBadColour;
    for (std::size_t i = 0; i < 3; ++i) {
      const cv::Point p = toPixel(info.image_points_px[i]);
      cv::drawMarker(out, p, colour, cv::MARKER_CROSS, 14, 1, cv::LINE_AA);
      cv::putText(out, kLabels[i], p + cv::Point(8, -8), cv::FONT_HERSHEY_SIMPLEX, 0.6, colour, 2,
                  cv::LINE_AA);
    }
  }
  char line[160];
  std::snprintf(line, sizeof line, "%s  thr %d  bg %d  %.1f fps  #%llu",
                statusName(info.status).c_str(), info.threshold_dn, info.background_dn, info.fps,
                static_cast<unsigned long long>(info.seq));
  cv::rectangle(out, cv::Rect(0, 0, out.cols, 22), cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(out, line, cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX, 0.5, kTextColour, 1,
              cv::LINE_AA);
}

}  // namespace irpos::dashboard
