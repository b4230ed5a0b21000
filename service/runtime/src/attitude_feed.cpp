#include "irpos/runtime/attitude_feed.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "irpos/dds/topics.hpp"

namespace irpos::runtime {
namespace {

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;
// A sensor's quaternion is unit up to float rounding; one far off is a corrupt message, not a
// rotation to normalise.
constexpr double kMaxNormError = 0.01;

}  // namespace

ImuMounting imuMounting(const app::ServiceConfig& config) {
  const Eigen::Vector3d& rpy = config.attitude.camera_from_body_rpy_deg;
  const Eigen::Quaterniond rotation =
      rpy.isZero()
          ? Eigen::Quaterniond(app::bodyEstimatorParams(config).mounting.body_from_camera.rotation)
          : body::bodyFromCameraRpy(rpy);
  return {rotation, config.attitude.sigma_deg * kRadPerDeg};
}

AttitudeConversion toAttitude(const dds::ImuSample& s, const ImuMounting& m,
                              std::int64_t steady_minus_system_ns) {
  const Eigen::Quaterniond& q = s.world_from_body;
  if (!q.coeffs().allFinite()) return {std::nullopt, "the orientation quaternion is not finite"};
  if (q.norm() < 1e-9) return {std::nullopt, "the orientation quaternion is zero"};
  if (std::abs(q.norm() - 1.0) > kMaxNormError) {
    return {std::nullopt, "the orientation quaternion is far from unit norm"};
  }
  const auto& cov = s.orientation_covariance;
  if (!std::all_of(cov.begin(), cov.end(), [](double v) { return std::isfinite(v); })) {
    return {std::nullopt, "orientation_covariance is not finite"};
  }
  if (cov[0] == -1.0) {
    return {std::nullopt, "orientation_covariance[0] = -1: the IMU has no orientation estimate"};
  }
  if (cov[0] < 0 || cov[4] < 0) {
    return {std::nullopt, "orientation_covariance has a negative roll or pitch variance"};
  }
  if (s.stamp_ns <= 0) return {std::nullopt, "header.stamp is not set"};

  vision::AttitudeObservation a;
  // Gravity is world -z; through the body into the camera optical frame.
  const Eigen::Vector3d gravity_body = q.normalized().conjugate() * Eigen::Vector3d(0, 0, -1);
  a.gravity_camera = (m.body_from_camera.conjugate() * gravity_body).normalized();
  a.stamp_ns = s.stamp_ns + steady_minus_system_ns;
  const bool unknown = std::all_of(cov.begin(), cov.end(), [](double v) { return v == 0.0; });
  // Gravity's direction is set by roll and pitch; the larger of their variances bounds it.
  a.sigma_rad = unknown ? m.default_sigma_rad : std::sqrt(std::max(cov[0], cov[4]));
  return {a, {}};
}

AttitudeFeed::AttitudeFeed(ImuMounting mounting, std::string topic)
    : mounting_(mounting), topic_(std::move(topic)) {}

void AttitudeFeed::offer(const dds::ImuSample& sample) {
  // The offset between the clocks at receipt: the sample is a few milliseconds old at most, far
  // less than a jump of the system clock would ever be (NTP slews).
  const auto now_steady = std::chrono::steady_clock::now().time_since_epoch();
  const auto now_system = std::chrono::system_clock::now().time_since_epoch();
  const std::int64_t offset_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(now_steady - now_system).count();
  const AttitudeConversion c = toAttitude(sample, mounting_, offset_ns);
  if (!c.attitude) {
    if (rejected_.fetch_add(1) == 0) {
      spdlog::warn(
          "attitude: dropped a sensor_msgs/Imu on {}: {} (further drops are only counted: "
          "status attitude_rejected)",
          topic_, c.problem);
    }
    return;
  }
  {
    std::scoped_lock lock(mutex_);
    latest_ = c.attitude;
  }
  if (samples_.fetch_add(1) == 0) spdlog::info("attitude: first IMU sample on {}", topic_);
}

std::optional<vision::AttitudeObservation> AttitudeFeed::latest() const {
  std::scoped_lock lock(mutex_);
  return latest_;
}

AttitudeCounters AttitudeFeed::counters() const {
  return {samples_.load(), rejected_.load(), 0};
}

std::string attitudeDdsTopic(const app::ServiceConfig& c) {
  if (c.attitude.topic.empty()) return dds::topicNames(c.dds.ns, c.dds.vehicle).imu;
  return dds::ddsTopicOf(c.attitude.topic, "attitude.topic:");
}

}  // namespace irpos::runtime
