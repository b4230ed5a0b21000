// A running Dashboard on an ephemeral port, fed with synthetic frames, and its web root.
#pragma once

#include <opencv2/imgproc.hpp>

#include "irpos/dashboard/dashboard.hpp"
#include "test_client.hpp"

namespace irpos::dashboard::test {

// A web root in a scratch folder, with a secret file beside it (outside the root).
class WebRoot {
 public:
  WebRoot() {
    base_ = std::filesystem::temp_directory_path() /
            ("irpos_dash_" + std::to_string(getpid()) + "_" + std::to_string(counter()++));
    std::filesystem::create_directories(base_ / "web/vendor");
    std::ofstream(base_ / "web/index.html") << "<!doctype html><title>irpos</title>";
    std::ofstream(base_ / "web/app.js") << "console.log('irpos');";
    std::ofstream(base_ / "web/vendor/style.css") << "body{}";
    std::ofstream(base_ / "secret.txt") << "SECRET-OUTSIDE-ROOT";
  }
  ~WebRoot() {
    std::error_code ec;
    std::filesystem::remove_all(base_, ec);
  }
  std::string root() const { return (base_ / "web").string(); }
  std::string secretPath() const { return (base_ / "secret.txt").string(); }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  std::filesystem::path base_;
};

// Synthetic fixes: position (seq / 100, 1, 2), every one Ok.
inline Eigen::Vector3d positionOf(std::uint64_t seq) {
  return {static_cast<double>(seq) / 100.0, 1.0, 2.0};
}

// Options of the server tests: two io threads, 30 fps, status every 200 ms.
inline DashboardOptions fastOptions() {
  DashboardOptions o;
  o.io_threads = 2;
  o.max_fps = 30;
  o.status_period = 200ms;
  return o;
}

// A Dashboard on an ephemeral port and a thread publishing a 752x480 frame every `period`.
class Server {
 public:
  explicit Server(DashboardOptions options = {}, std::chrono::microseconds period = 10ms)
      : image_(480, 752, CV_8UC1, cv::Scalar(12)) {
    options.port = 0;
    if (options.web_root.empty()) options.web_root = web_.root();
    for (const auto& p : {cv::Point(300, 240), cv::Point(375, 230), cv::Point(450, 240)}) {
      cv::circle(image_, p, 4, cv::Scalar(250), cv::FILLED);
      vision::Blob b;
      b.centroid_px = p;
      b.radius_px = 4;
      blobs_.push_back(b);
    }
    SceneInfo scene;
    scene.version = "0.1.0";
    scene.source = "sim:figure_eight";
    scene.simulator = true;
    scene.width_px = 752;
    scene.height_px = 480;
    scene.channels = channels::contextFor(app::ServiceConfig{}, {});
    dashboard_ = std::make_unique<Dashboard>(options, scene);
    period_ = period;
  }
  ~Server() {
    stopPublishing();
    dashboard_->stop();
  }

  Dashboard& dashboard() { return *dashboard_; }
  std::uint16_t port() const { return dashboard_->port(); }
  const WebRoot& web() const { return web_; }
  std::uint64_t published() const { return seq_.load(); }

  // Publishes one frame now (from the calling thread, as the vision thread would).
  void publishOne() {
    const std::uint64_t seq = ++seq_;
    vision::Fix fix;
    fix.status = vision::FixStatus::Ok;
    fix.sequence = seq;
    fix.position_m = positionOf(seq);
    fix.image_points_px = {cv::Point2d(450, 240), cv::Point2d(375, 230), cv::Point2d(300, 240)};
    fix.timings.total_us = 300;
    const auto now = std::chrono::system_clock::now().time_since_epoch();
    dashboard_->publish({image_, fix, blobs_,
                         std::chrono::duration_cast<std::chrono::nanoseconds>(now).count(),
                         nullptr});
  }
  void startPublishing() {
    running_ = true;
    thread_ = std::thread([this] {
      while (running_) {
        publishOne();
        std::this_thread::sleep_for(period_);
      }
    });
  }
  void stopPublishing() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }

 private:
  WebRoot web_;
  cv::Mat image_;
  std::vector<vision::Blob> blobs_;
  std::unique_ptr<Dashboard> dashboard_;
  std::chrono::microseconds period_{10000};
  std::atomic<std::uint64_t> seq_{0};
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace irpos::dashboard::test
