#include "draw.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace irpos::sim {

namespace {

constexpr double kCutoffDn = 0.2;  // contributions below this are invisible under the noise

cv::Rect imageRect(const cv::Mat& m) {
  return {0, 0, m.cols, m.rows};
}

// Pixel box (inclusive centres) of a circle of radius r, clipped to the image.
cv::Rect box(const cv::Mat& m, const cv::Point2d& c, double r) {
  const int x0 = static_cast<int>(std::ceil(c.x - r));
  const int x1 = static_cast<int>(std::floor(c.x + r));
  const int y0 = static_cast<int>(std::ceil(c.y - r));
  const int y1 = static_cast<int>(std::floor(c.y + r));
  if (x1 < x0 || y1 < y0) return {};
  return cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1) & imageRect(m);
}

}  // namespace

cv::Rect addGaussian(cv::Mat& signal, const cv::Point2d& centre, double amp, double sigma) {
  if (amp <= kCutoffDn || sigma <= 0) return {};
  const double reach = sigma * std::sqrt(2.0 * std::log(amp / kCutoffDn));
  const cv::Rect r = box(signal, centre, reach);
  if (r.empty()) return r;
  // Separable: exp(-(dx^2 + dy^2)/2s^2) = ex(dx) * ey(dy), so only w + h exponentials.
  const double k = -0.5 / (sigma * sigma);
  std::vector<float> ex(static_cast<std::size_t>(r.width));
  for (int j = 0; j < r.width; ++j) {
    const double dx = r.x + j - centre.x;
    ex[static_cast<std::size_t>(j)] = static_cast<float>(std::exp(k * dx * dx));
  }
  for (int i = 0; i < r.height; ++i) {
    const double dy = r.y + i - centre.y;
    const auto ey = static_cast<float>(amp * std::exp(k * dy * dy));
    float* row = signal.ptr<float>(r.y + i) + r.x;
    for (int j = 0; j < r.width; ++j) row[j] += ey * ex[static_cast<std::size_t>(j)];
  }
  return r;
}

cv::Rect addDisc(cv::Mat& signal, const cv::Point2d& centre, double radius, double peak,
                 double edge) {
  const cv::Rect r = box(signal, centre, radius + 4.0 * edge + 1.0);
  const double k = 1.0 / (std::sqrt(2.0) * edge);
  for (int y = r.y; y < r.y + r.height; ++y) {
    float* row = signal.ptr<float>(y);
    for (int x = r.x; x < r.x + r.width; ++x) {
      const double d = std::hypot(x - centre.x, y - centre.y);
      row[x] += static_cast<float>(peak * 0.5 * std::erfc((d - radius) * k));
    }
  }
  return r;
}

cv::Rect addPolygon(cv::Mat& signal, const std::vector<cv::Point2d>& outline, double level,
                    double edge) {
  if (outline.size() < 3) return {};
  const double pad = 4.0 * edge + 1.0;
  double x0 = outline[0].x, x1 = x0, y0 = outline[0].y, y1 = y0;
  for (const auto& p : outline) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  const cv::Rect r = cv::Rect(cv::Point(static_cast<int>(std::floor(x0 - pad)),
                                        static_cast<int>(std::floor(y0 - pad))),
                              cv::Point(static_cast<int>(std::ceil(x1 + pad)) + 1,
                                        static_cast<int>(std::ceil(y1 + pad)) + 1)) &
                     imageRect(signal);
  if (r.empty()) return r;
  // Rasterise with 4 fractional bits; points far outside are clipped by fillPoly itself.
  constexpr int kShift = 4;
  std::vector<cv::Point> pts;
  pts.reserve(outline.size());
  for (const auto& p : outline) {
    pts.emplace_back(static_cast<int>(std::lround((p.x - r.x) * (1 << kShift))),
                     static_cast<int>(std::lround((p.y - r.y) * (1 << kShift))));
  }
  // Anti-aliased filling needs an 8-bit mask; it then becomes the float level.
  cv::Mat mask8 = cv::Mat::zeros(r.size(), CV_8U);
  cv::fillPoly(mask8, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(255), cv::LINE_AA,
               kShift);
  cv::Mat mask;
  mask8.convertTo(mask, CV_32F, level / 255.0);
  if (edge > 0) cv::GaussianBlur(mask, mask, cv::Size(), edge, edge, cv::BORDER_REPLICATE);
  cv::Mat dst = signal(r);
  dst += mask;
  return r;
}

void composite(const cv::Mat& signal, const cv::Mat& noise, const FixedPattern& pattern,
               const cv::Rect& rect, double pedestal_dn, double read_noise_dn, double shot_gain,
               cv::Mat& out) {
  const double read2 = read_noise_dn * read_noise_dn;
  const bool has_gain = !pattern.gain.empty();
  for (int y = rect.y; y < rect.y + rect.height; ++y) {
    const float* s = signal.ptr<float>(y);
    const float* n = noise.ptr<float>(y);
    const float* off = pattern.offset_dn.ptr<float>(y);
    const float* g = has_gain ? pattern.gain.ptr<float>(y) : nullptr;
    auto* o = out.ptr<std::uint8_t>(y);
    for (int x = rect.x; x < rect.x + rect.width; ++x) {
      const double lit = has_gain ? static_cast<double>(s[x] * g[x]) : static_cast<double>(s[x]);
      const double level = pedestal_dn + lit;
      const double sigma = std::sqrt(read2 + shot_gain * std::max(level, 0.0));
      o[x] = cv::saturate_cast<std::uint8_t>(level + static_cast<double>(off[x]) +
                                             sigma * static_cast<double>(n[x]));
    }
  }
}

cv::Rect addEllipticalGaussian(cv::Mat& signal, const cv::Point2d& centre, double amp, double su,
                               double sv, double dir_x, double dir_y) {
  if (amp <= kCutoffDn || su <= 0 || sv <= 0) return {};
  const double reach = std::max(su, sv) * std::sqrt(2.0 * std::log(amp / kCutoffDn));
  const cv::Rect r = box(signal, centre, reach);
  const double ku = -0.5 / (su * su), kv = -0.5 / (sv * sv);
  for (int y = r.y; y < r.y + r.height; ++y) {
    float* row = signal.ptr<float>(y);
    const double dy = y - centre.y;
    for (int x = r.x; x < r.x + r.width; ++x) {
      const double dx = x - centre.x;
      const double u = dx * dir_x + dy * dir_y, v = -dx * dir_y + dy * dir_x;
      row[x] += static_cast<float>(amp * std::exp(ku * u * u + kv * v * v));
    }
  }
  return r;
}

cv::Rect addMoffat(cv::Mat& signal, const cv::Point2d& centre, double amp, double alpha) {
  if (amp <= kCutoffDn || alpha <= 0) return {};
  // amp * (r / alpha)^-3 = cutoff far out.
  const double reach = alpha * std::cbrt(amp / kCutoffDn);
  const cv::Rect r = box(signal, centre, reach);
  const double k = 1.0 / (alpha * alpha);
  for (int y = r.y; y < r.y + r.height; ++y) {
    float* row = signal.ptr<float>(y);
    const double dy2 = (y - centre.y) * (y - centre.y);
    for (int x = r.x; x < r.x + r.width; ++x) {
      const double dx = x - centre.x;
      const double s = 1.0 + (dx * dx + dy2) * k;
      row[x] += static_cast<float>(amp / (s * std::sqrt(s)));
    }
  }
  return r;
}

void bloomColumns(cv::Mat& signal, const cv::Rect& rect, double pedestal_dn, double full_well_dn,
                  double fraction, std::vector<cv::Rect>& touched) {
  if (fraction <= 0 || rect.empty()) return;
  const auto cap = static_cast<float>(full_well_dn - pedestal_dn);  // signal at full well
  const int rows = signal.rows;
  for (int x = rect.x; x < rect.x + rect.width; ++x) {
    int y = rect.y;
    while (y < rect.y + rect.height) {
      if (signal.at<float>(y, x) <= cap) {
        ++y;
        continue;
      }
      const int top = y;
      double excess = 0;
      for (; y < rect.y + rect.height && signal.at<float>(y, x) > cap; ++y) {
        excess += static_cast<double>(signal.at<float>(y, x) - cap);
        signal.at<float>(y, x) = cap;
      }
      const int bottom = y - 1;
      // Half of the spilled charge goes up, half down; each pixel fills to full well.
      int lo = top, hi = bottom;
      for (const int dir : {-1, 1}) {
        double left = 0.5 * fraction * excess;
        int yy = dir < 0 ? top - 1 : bottom + 1;
        for (; left > 0 && yy >= 0 && yy < rows; yy += dir) {
          float& v = signal.at<float>(yy, x);
          const double room = std::max(0.0, static_cast<double>(cap - v));
          const double add = std::min(room, left);
          v += static_cast<float>(add);
          left -= add;
          if (room > 0) (dir < 0 ? lo : hi) = yy;
        }
      }
      if (lo < rect.y || hi >= rect.y + rect.height) touched.emplace_back(x, lo, 1, hi - lo + 1);
    }
  }
}

}  // namespace irpos::sim
