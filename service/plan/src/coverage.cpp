#include "irpos/plan/coverage.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace irpos::plan {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
// The most (cell, height, heading) samples one map may have: about a second of work per 10^7,
// so a cell size typed in millimetres is refused instead of running for hours.
constexpr double kMaxSamples = 1e8;

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

int cellsAlong(double lo, double hi, double cell) {
  return std::max(1, static_cast<int>(std::ceil((hi - lo) / cell - 1e-9)));
}

std::vector<double> headingsOf(const CoverageParams& p) {
  std::vector<double> out;
  const double span = p.heading_max_deg - p.heading_min_deg;
  const bool whole_turn = span >= 360.0 - 1e-9;
  for (int k = 0;; ++k) {
    const double h = p.heading_min_deg + k * p.heading_step_deg;
    if (whole_turn ? h >= p.heading_min_deg + 360.0 - 1e-9 : h > p.heading_max_deg + 1e-9) break;
    out.push_back(h);
  }
  return out;
}

bool inView(const vision::LedSet& set, const vision::CameraModel& camera,
            const vision::Pose& world_from_camera, double max_range_m, double margin_px,
            double view_angle_rad) {
  const vision::Pose camera_from_world = world_from_camera.inverse();
  for (const Eigen::Vector3d& led : set.leds.imageOrder()) {
    const Eigen::Vector3d p = camera_from_world * (set.world_from_set * led);
    const double range = p.norm();
    if (!(range <= max_range_m) || p.z() <= 0) return false;
    // Off the widest ray the lens model is extrapolated and may fold back into the image.
    if (std::acos(std::clamp(p.z() / range, -1.0, 1.0)) > view_angle_rad) return false;
    const auto px = vision::project(camera, p);
    if (!px) return false;
    if (px->x < margin_px || px->y < margin_px || px->x > camera.width_px - 1 - margin_px ||
        px->y > camera.height_px - 1 - margin_px) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::vector<std::string> validate(const CoverageParams& p) {
  std::vector<std::string> e;
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(p.room_min_m[a]) || !std::isfinite(p.room_max_m[a])) {
      e.push_back(std::string("room.") + axes[a] + ": not a finite number");
    } else if (a < 2 ? !(p.room_max_m[a] > p.room_min_m[a]) : p.room_max_m[a] < p.room_min_m[a]) {
      e.push_back(std::string("room.") + axes[a] + ": max " + num(p.room_max_m[a]) +
                  (a < 2 ? " must be above min " : " must not be below min ") +
                  num(p.room_min_m[a]));
    }
  }
  if (!(p.cell_m > 0) || !std::isfinite(p.cell_m)) {
    e.push_back("cell_m: " + num(p.cell_m) + " must be a positive number of metres");
  }
  for (std::size_t k = 0; k < p.heights_m.size(); ++k) {
    if (!std::isfinite(p.heights_m[k])) {
      e.push_back("heights_m[" + std::to_string(k) + "]: not a finite number");
    }
  }
  if (!(p.heading_step_deg > 0) || !std::isfinite(p.heading_step_deg)) {
    e.push_back("heading_step_deg: " + num(p.heading_step_deg) + " must be positive");
  }
  if (!std::isfinite(p.heading_min_deg) || !std::isfinite(p.heading_max_deg) ||
      p.heading_max_deg < p.heading_min_deg || p.heading_max_deg - p.heading_min_deg > 360) {
    e.push_back("heading_max_deg: " + num(p.heading_max_deg) + " must be from heading_min_deg (" +
                num(p.heading_min_deg) + ") to a whole turn above it");
  }
  if (!(std::abs(p.pitch_deg) < 90)) {
    e.push_back("pitch_deg: " + num(p.pitch_deg) + " must be within (-90, 90)");
  }
  if (!(p.max_range_m > 0) || !std::isfinite(p.max_range_m)) {
    e.push_back("max_range_m: " + num(p.max_range_m) + " must be a positive number of metres");
  }
  if (!(p.margin_px >= 0) || !std::isfinite(p.margin_px)) {
    e.push_back("margin_px: " + num(p.margin_px) + " must be 0 or more pixels");
  }
  if (e.empty()) {
    const double samples =
        static_cast<double>(cellsAlong(p.room_min_m.x(), p.room_max_m.x(), p.cell_m)) *
        cellsAlong(p.room_min_m.y(), p.room_max_m.y(), p.cell_m) *
        static_cast<double>(std::max<std::size_t>(1, p.heights_m.size())) *
        static_cast<double>(headingsOf(p).size());
    if (samples > kMaxSamples) {
      e.push_back("cell_m: " + num(p.cell_m) + " gives " + num(samples) +
                  " samples (cells x heights x headings), more than " + num(kMaxSamples) +
                  ": use larger cells or fewer headings");
    }
  }
  return e;
}

Eigen::Quaterniond cameraOrientation(double heading_deg, double pitch_deg) {
  const double h = heading_deg * kDegToRad, t = pitch_deg * kDegToRad;
  const Eigen::Vector3d forward(std::cos(t) * std::cos(h), std::cos(t) * std::sin(h), std::sin(t));
  const Eigen::Vector3d right(std::sin(h), -std::cos(h), 0);  // level: image rows horizontal
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d r;
  r.col(0) = right;
  r.col(1) = down;
  r.col(2) = forward;
  return Eigen::Quaterniond(r).normalized();
}

bool setInView(const vision::LedSet& set, const vision::CameraModel& camera,
               const vision::Pose& world_from_camera, double max_range_m, double margin_px) {
  return inView(set, camera, world_from_camera, max_range_m, margin_px,
                vision::maxViewAngleRad(camera));
}

CoverageMap coverage(const vision::SiteMap& site, const vision::CameraModel& camera,
                     const CoverageParams& p) {
  std::vector<std::string> problems = validate(p);
  if (const auto why = vision::validate(camera)) problems.push_back("camera: " + *why);
  if (!problems.empty()) {
    std::string all;
    for (const std::string& s : problems) all += (all.empty() ? "" : "; ") + s;
    throw std::invalid_argument(all);
  }
  CoverageMap m;
  m.cell_m = p.cell_m;
  m.nx = cellsAlong(p.room_min_m.x(), p.room_max_m.x(), p.cell_m);
  m.ny = cellsAlong(p.room_min_m.y(), p.room_max_m.y(), p.cell_m);
  // Cells centred in the room: the grid's overhang (if the room is no whole number of cells) is
  // split between both sides.
  const Eigen::Vector2d mid = (p.room_min_m + p.room_max_m).head<2>() / 2;
  m.origin_m = mid - p.cell_m * Eigen::Vector2d(m.nx - 1.0, m.ny - 1.0) / 2;
  m.heights_m = p.heights_m;
  if (m.heights_m.empty()) m.heights_m = {(p.room_min_m.z() + p.room_max_m.z()) / 2};
  m.headings_deg = headingsOf(p);
  std::vector<Eigen::Quaterniond> orientations;
  for (const double h : m.headings_deg) orientations.push_back(cameraOrientation(h, p.pitch_deg));

  const double view_angle = vision::maxViewAngleRad(camera);
  const double per_cell = static_cast<double>(m.heights_m.size() * orientations.size());
  m.fraction.assign(static_cast<std::size_t>(m.nx * m.ny), 0.0);
  double possible = 0;
  int full = 0, any = 0;
  for (int j = 0; j < m.ny; ++j) {
    for (int i = 0; i < m.nx; ++i) {
      const Eigen::Vector2d c = m.cellCentre(i, j);
      int count = 0;
      for (const double z : m.heights_m) {
        for (const Eigen::Quaterniond& q : orientations) {
          const vision::Pose pose{q, Eigen::Vector3d(c.x(), c.y(), z)};
          for (const vision::LedSet& set : site.sets) {
            if (inView(set, camera, pose, p.max_range_m, p.margin_px, view_angle)) {
              ++count;
              break;
            }
          }
        }
      }
      m.fraction[static_cast<std::size_t>(j * m.nx + i)] = count / per_cell;
      possible += count;
      if (count == static_cast<int>(per_cell)) ++full;
      if (count > 0) ++any;
    }
  }
  const double cells = static_cast<double>(m.nx * m.ny);
  m.possible_percent = 100.0 * possible / (cells * per_cell);
  m.full_cells_percent = 100.0 * full / cells;
  m.any_cells_percent = 100.0 * any / cells;
  return m;
}

cv::Mat coverageImage(const CoverageMap& map, const vision::SiteMap& site, int px_per_cell) {
  if (px_per_cell < 1) throw std::invalid_argument("px_per_cell must be at least 1");
  cv::Mat image(map.ny * px_per_cell, map.nx * px_per_cell, CV_8UC3);
  for (int j = 0; j < map.ny; ++j) {
    for (int i = 0; i < map.nx; ++i) {
      const double f = map.at(i, j);
      // BGR: red (0) -> yellow (0.5) -> green (1).
      const cv::Scalar colour = f <= 0.5 ? cv::Scalar(0, std::round(510 * f), 255)
                                         : cv::Scalar(0, 255, std::round(255 * (2 - 2 * f)));
      const int row = (map.ny - 1 - j) * px_per_cell;  // world +y up
      image(cv::Rect(i * px_per_cell, row, px_per_cell, px_per_cell)).setTo(colour);
    }
  }
  // The map's lower left corner in the world, and world metres to image pixels.
  const Eigen::Vector2d corner = map.origin_m - Eigen::Vector2d::Constant(map.cell_m / 2);
  const double scale = px_per_cell / map.cell_m;
  for (const vision::LedSet& set : site.sets) {
    for (const Eigen::Vector3d& led : set.leds.imageOrder()) {
      const Eigen::Vector3d w = set.world_from_set * led;
      const cv::Point at(
          static_cast<int>(std::floor((w.x() - corner.x()) * scale)),
          image.rows - 1 - static_cast<int>(std::floor((w.y() - corner.y()) * scale)));
      cv::circle(image, at, std::max(1, px_per_cell / 4), cv::Scalar(255, 255, 255), cv::FILLED);
    }
  }
  return image;
}

}  // namespace irpos::plan
