#include "render_board.hpp"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace irpos::calib::testing {
namespace {

constexpr int kSuper = 4;      // supersampling factor
constexpr int kShift = 4;      // fillPoly fractional bits
constexpr int kEdgeSteps = 8;  // points per square edge, so edges bend with the distortion
constexpr double kWall = 70;   // grey levels
constexpr double kPaper = 215;
constexpr double kInk = 25;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

cv::Mat distortion(const vision::CameraModel& c) {
  return cv::Mat(c.distortion, true);
}

// The outline of the board-frame rectangle [x0, x1] x [y0, y1], edges subdivided.
std::vector<cv::Point3d> outline(double x0, double y0, double x1, double y1) {
  std::vector<cv::Point3d> p;
  const auto edge = [&](double ax, double ay, double bx, double by) {
    for (int i = 0; i < kEdgeSteps; ++i) {
      const double t = static_cast<double>(i) / kEdgeSteps;
      p.emplace_back(ax + t * (bx - ax), ay + t * (by - ay), 0.0);
    }
  };
  edge(x0, y0, x1, y0);
  edge(x1, y0, x1, y1);
  edge(x1, y1, x0, y1);
  edge(x0, y1, x0, y0);
  return p;
}

std::vector<cv::Point2d> project(const vision::CameraModel& cam, const BoardPose& pose,
                                 const std::vector<cv::Point3d>& points) {
  std::vector<cv::Point2d> image;
  cv::projectPoints(points, pose.rvec, pose.tvec, cv::Mat(cam.cameraMatrix()), distortion(cam),
                    image);
  return image;
}

// Fills a projected polygon in the supersampled image; pixel centres stay where they belong:
// original pixel x covers supersampled pixels kSuper*x .. kSuper*x + kSuper - 1.
void fill(cv::Mat& big, const std::vector<cv::Point2d>& poly, double value) {
  std::vector<cv::Point> p;
  for (const auto& q : poly) {
    p.emplace_back(cvRound((q.x * kSuper + (kSuper - 1) / 2.0) * (1 << kShift)),
                   cvRound((q.y * kSuper + (kSuper - 1) / 2.0) * (1 << kShift)));
  }
  cv::fillPoly(big, std::vector<std::vector<cv::Point>>{p}, cv::Scalar(value), cv::LINE_8, kShift);
}

// The paper's extent in the board frame: the squares plus a square of white around them (the
// quiet zone the detector needs).
struct Extent {
  double x0, y0, x1, y1;
};
Extent paper(const BoardSpec& b) {
  const double s = b.square_m;
  return {-2.0 * s, -2.0 * s, (b.cols + 1.0) * s, (b.rows + 1.0) * s};
}

bool inside(const vision::CameraModel& cam, const BoardSpec& b, const BoardPose& pose) {
  cv::Matx33d rot;
  cv::Rodrigues(pose.rvec, rot);
  const Extent e = paper(b);
  const auto pts = outline(e.x0, e.y0, e.x1, e.y1);
  for (const auto& p : pts) {
    const cv::Vec3d pc = rot * cv::Vec3d(p.x, p.y, p.z) + pose.tvec;
    if (pc[2] < 0.05) return false;
  }
  for (const auto& q : project(cam, pose, pts)) {
    if (q.x < 3 || q.y < 3 || q.x > cam.width_px - 4 || q.y > cam.height_px - 4) return false;
  }
  return true;
}

// A pose with the board centre seen near pixel (u, v) at `distance`, rotated by rx, ry, rz
// degrees; moved towards the image centre (and away) until the paper is inside the image.
BoardPose poseAt(const vision::CameraModel& cam, const BoardSpec& b, double u, double v,
                 double distance, double rx, double ry, double rz) {
  const cv::Matx33d rot = [&] {
    cv::Matx33d x, y, z;
    cv::Rodrigues(cv::Vec3d(rx * kDegToRad, 0, 0), x);
    cv::Rodrigues(cv::Vec3d(0, ry * kDegToRad, 0), y);
    cv::Rodrigues(cv::Vec3d(0, 0, rz * kDegToRad), z);
    return z * y * x;
  }();
  BoardPose pose;
  cv::Rodrigues(rot, pose.rvec);
  const cv::Vec3d centre_board((b.cols - 1) * b.square_m / 2, (b.rows - 1) * b.square_m / 2, 0);
  for (int attempt = 0; attempt < 60; ++attempt) {
    cv::Vec3d ray((u - cam.cx_px) / cam.fx_px, (v - cam.cy_px) / cam.fy_px, 1);
    ray = ray / cv::norm(ray);
    pose.tvec = ray * distance - rot * centre_board;
    if (inside(cam, b, pose)) return pose;
    u += 0.06 * (cam.cx_px - u);
    v += 0.06 * (cam.cy_px - v);
    distance *= 1.02;
  }
  return pose;  // the caller's check (every test asserts the board is found) says so
}

}  // namespace

cv::Mat renderBoard(const vision::CameraModel& cam, const BoardSpec& b, const BoardPose& pose,
                    std::uint64_t seed, double noise_dn) {
  cv::Mat big(cam.height_px * kSuper, cam.width_px * kSuper, CV_8UC1, cv::Scalar(kWall));
  const Extent e = paper(b);
  fill(big, project(cam, pose, outline(e.x0, e.y0, e.x1, e.y1)), kPaper);
  const double s = b.square_m;
  // Squares (cols + 1) x (rows + 1); inner corner (0, 0) is where the first four meet.
  for (int r = -1; r < b.rows; ++r) {
    for (int c = -1; c < b.cols; ++c) {
      if (((r + c) & 1) != 0) continue;
      fill(big, project(cam, pose, outline(c * s, r * s, (c + 1) * s, (r + 1) * s)), kInk);
    }
  }
  cv::Mat small;
  cv::resize(big, small, cv::Size(cam.width_px, cam.height_px), 0, 0, cv::INTER_AREA);
  cv::Mat noisy;
  small.convertTo(noisy, CV_32F);
  cv::Mat noise(noisy.size(), CV_32F);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0, noise_dn);
  noisy += noise;
  cv::Mat out;
  noisy.convertTo(out, CV_8U);  // rounds and saturates
  return out;
}

std::vector<BoardPose> goodPoses(const vision::CameraModel& cam, const BoardSpec& b) {
  const double w = cam.width_px, h = cam.height_px;
  struct Spot {
    double u, v, rx, ry, rz;
  };
  // Centre, edges and corners; each tilted differently (the corners towards the centre).
  const std::vector<Spot> spots{
      {0.5, 0.5, 0, 0, 0},       {0.5, 0.5, 35, 0, 5},     {0.5, 0.5, 0, -35, -5},
      {0.15, 0.15, -20, 0, 4},   {0.85, 0.15, 0, -20, -4}, {0.15, 0.85, 0, 20, -3},
      {0.85, 0.85, 20, 0, 3},    {0.5, 0.12, -30, 0, 0},   {0.5, 0.88, 30, 0, 3},
      {0.1, 0.5, 0, 30, 90},     {0.9, 0.5, 0, -30, 90},   {0.3, 0.3, 20, 15, 10},
      {0.7, 0.7, -20, -15, -10}, {0.7, 0.3, 10, -30, 0},   {0.3, 0.7, -10, 30, 0}};
  std::vector<BoardPose> poses;
  for (std::size_t i = 0; i < spots.size(); ++i) {
    const Spot& s = spots[i];
    poses.push_back(poseAt(cam, b, s.u * w, s.v * h, 0.34 + 0.02 * static_cast<double>(i % 4), s.rx,
                           s.ry, s.rz));
  }
  return poses;
}

std::vector<BoardPose> parallelPoses(const vision::CameraModel& cam, const BoardSpec& b) {
  std::vector<BoardPose> poses;
  for (int i = 0; i < 12; ++i) {
    const double u = (0.2 + 0.6 * (i % 4) / 3.0) * cam.width_px;
    const double v = (0.25 + 0.5 * (i / 4) / 2.0) * cam.height_px;
    poses.push_back(poseAt(cam, b, u, v, 0.4, 0, 0, 0));
  }
  return poses;
}

std::vector<BoardPose> farPoses(const vision::CameraModel& cam, const BoardSpec& b) {
  std::vector<BoardPose> poses;
  for (int i = 0; i < 12; ++i) {
    const double u = (0.3 + 0.4 * (i % 4) / 3.0) * cam.width_px;
    const double v = (0.35 + 0.3 * (i / 4) / 2.0) * cam.height_px;
    poses.push_back(poseAt(cam, b, u, v, 0.9, (i % 3 - 1) * 10.0, (i % 2) * 20.0 - 10, 0));
  }
  return poses;
}

}  // namespace irpos::calib::testing
