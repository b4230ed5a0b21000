#include "irpos/dds/convert.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace irpos::dds {

namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

// The wire codes are defined twice (IDL constants, FixStatus): keep them equal at compile time.
namespace fc = irpos_msgs::msg::Fix_Constants;
using vision::FixStatus;
static_assert(fc::STATUS_OK == static_cast<std::uint8_t>(FixStatus::Ok));
static_assert(fc::STATUS_NO_LEDS == static_cast<std::uint8_t>(FixStatus::NoLeds));
static_assert(fc::STATUS_SATURATED == static_cast<std::uint8_t>(FixStatus::Saturated));
static_assert(fc::STATUS_NO_TRIPLET == static_cast<std::uint8_t>(FixStatus::NoTriplet));
static_assert(fc::STATUS_AMBIGUOUS == static_cast<std::uint8_t>(FixStatus::Ambiguous));
static_assert(fc::STATUS_NO_SOLUTION == static_cast<std::uint8_t>(FixStatus::NoSolution));
static_assert(fc::STATUS_IMPLAUSIBLE == static_cast<std::uint8_t>(FixStatus::Implausible));
static_assert(fc::STATUS_BAD_INPUT == static_cast<std::uint8_t>(FixStatus::BadInput));
static_assert(fc::STATUS_TOO_MANY_BLOBS == static_cast<std::uint8_t>(FixStatus::TooManyBlobs));

std_msgs::msg::Header header(std::string_view frame_id, const builtin_interfaces::msg::Time& t) {
  std_msgs::msg::Header h;
  h.stamp(t);
  h.frame_id(std::string(frame_id));
  return h;
}

geometry_msgs::msg::Point point(const Eigen::Vector3d& p) {
  geometry_msgs::msg::Point out;
  out.x(p.x());
  out.y(p.y());
  out.z(p.z());
  return out;
}

// A unit quaternion on the wire: a reader normalising (1e300, 1e300, 0, 0) itself overflows to
// inf and gets 0/0/0/0. Scaled by the largest component first (stableNormalized), so it cannot
// overflow; one that is no rotation at all (zero, NaN, inf) goes as it is, for readers to see.
geometry_msgs::msg::Quaternion quaternion(const Eigen::Quaterniond& q) {
  Eigen::Vector4d c = q.coeffs();  // x, y, z, w; a unit one goes bit for bit as it is
  if (c.allFinite() && !(std::abs(c.squaredNorm() - 1.0) < 1e-12) && c.stableNorm() > 0) {
    c = c.stableNormalized();
  }
  geometry_msgs::msg::Quaternion out;
  out.x(c.x());
  out.y(c.y());
  out.z(c.z());
  out.w(c.w());
  return out;
}

geometry_msgs::msg::Pose pose(const vision::Pose& p) {
  geometry_msgs::msg::Pose out;
  out.position(point(p.translation));
  out.orientation(quaternion(p.rotation));
  return out;
}

geometry_msgs::msg::Pose pose(const vision::Fix& fix) {
  geometry_msgs::msg::Pose out;
  out.position(point(fix.position_m));
  out.orientation(quaternion(fix.orientation));
  return out;
}

}  // namespace

builtin_interfaces::msg::Time toTime(std::int64_t stamp_ns) {
  std::int64_t sec = stamp_ns / kNsPerS;
  std::int64_t nsec = stamp_ns % kNsPerS;
  if (nsec < 0) {  // C++ truncates towards zero; ROS wants nanosec >= 0
    nsec += kNsPerS;
    --sec;
  }
  builtin_interfaces::msg::Time t;
  if (sec > std::numeric_limits<std::int32_t>::max()) {
    t.sec(std::numeric_limits<std::int32_t>::max());
    t.nanosec(static_cast<std::uint32_t>(kNsPerS - 1));
  } else if (sec < std::numeric_limits<std::int32_t>::min()) {
    t.sec(std::numeric_limits<std::int32_t>::min());
    t.nanosec(0);
  } else {
    t.sec(static_cast<std::int32_t>(sec));
    t.nanosec(static_cast<std::uint32_t>(nsec));
  }
  return t;
}

std::int64_t toNanoseconds(const builtin_interfaces::msg::Time& stamp) {
  return static_cast<std::int64_t>(stamp.sec()) * kNsPerS + stamp.nanosec();
}

std::uint8_t toStatusCode(vision::FixStatus status) {
  return static_cast<std::uint8_t>(status);
}

irpos_msgs::msg::Fix toFixMsg(const vision::Fix& fix, std::string_view frame_id,
                              const builtin_interfaces::msg::Time& stamp) {
  irpos_msgs::msg::Fix m;
  m.header(header(frame_id, stamp));
  m.frame_sequence(fix.sequence);
  m.status(toStatusCode(fix.status));
  m.detail(std::string(fix.detail));
  m.position(point(fix.position_m));
  m.orientation(quaternion(fix.orientation));
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m.position_covariance()[3 * r + c] = fix.position_cov_m2(r, c);
  }
  m.residual_px(fix.residual_px);
  m.range_m(fix.range_m);
  for (std::size_t i = 0; i < fix.image_points_px.size(); ++i) {
    m.image_points_px()[2 * i] = fix.image_points_px[i].x;
    m.image_points_px()[2 * i + 1] = fix.image_points_px[i].y;
  }
  m.blob_count(fix.blob_count < 0 ? 0u : static_cast<std::uint32_t>(fix.blob_count));
  m.tracking(fix.tracking);
  const vision::StageTimings& t = fix.timings;
  m.threshold_us(static_cast<float>(t.threshold_us));
  m.blobs_us(static_cast<float>(t.blobs_us));
  m.triplet_us(static_cast<float>(t.triplet_us));
  m.undistort_us(static_cast<float>(t.undistort_us));
  m.resection_us(static_cast<float>(t.resection_us));
  m.pose_us(static_cast<float>(t.pose_us));
  m.plausibility_us(static_cast<float>(t.plausibility_us));
  m.total_us(static_cast<float>(t.total_us));
  m.source_stamp_ns(fix.stamp_ns);
  m.led_set(fix.led_set);
  m.joint_led_set(fix.joint_led_set);
  m.leds_in_pose(fix.leds_in_pose);
  return m;
}

vision::Fix fromFixMsg(const irpos_msgs::msg::Fix& m) {
  vision::Fix f;
  f.status = m.status() <= fc::STATUS_TOO_MANY_BLOBS ? static_cast<FixStatus>(m.status())
                                                     : FixStatus::BadInput;
  f.sequence = m.frame_sequence();
  f.stamp_ns = m.source_stamp_ns();
  f.position_m = {m.position().x(), m.position().y(), m.position().z()};
  f.orientation = Eigen::Quaterniond(m.orientation().w(), m.orientation().x(), m.orientation().y(),
                                     m.orientation().z());
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) f.position_cov_m2(r, c) = m.position_covariance()[3 * r + c];
  }
  f.residual_px = m.residual_px();
  f.range_m = m.range_m();
  for (std::size_t i = 0; i < f.image_points_px.size(); ++i) {
    f.image_points_px[i] = {m.image_points_px()[2 * i], m.image_points_px()[2 * i + 1]};
  }
  f.blob_count = m.blob_count() > static_cast<std::uint32_t>(std::numeric_limits<int>::max())
                     ? std::numeric_limits<int>::max()
                     : static_cast<int>(m.blob_count());
  f.tracking = m.tracking();
  f.led_set = m.led_set();
  f.joint_led_set = m.joint_led_set();
  f.leds_in_pose = m.leds_in_pose();
  return f;
}

geometry_msgs::msg::PoseStamped toPoseStamped(const vision::Fix& fix, std::string_view frame_id,
                                              const builtin_interfaces::msg::Time& stamp) {
  geometry_msgs::msg::PoseStamped m;
  m.header(header(frame_id, stamp));
  m.pose(pose(fix));
  return m;
}

geometry_msgs::msg::PoseWithCovarianceStamped toPoseWithCovarianceStamped(
    const vision::Fix& fix, std::string_view frame_id, const builtin_interfaces::msg::Time& stamp,
    double orientation_variance_rad2) {
  geometry_msgs::msg::PoseWithCovarianceStamped m;
  m.header(header(frame_id, stamp));
  m.pose().pose(pose(fix));
  std::array<double, 36>& cov = m.pose().covariance();
  cov.fill(0.0);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) cov[6 * r + c] = fix.position_cov_m2(r, c);
  }
  for (int i = 3; i < 6; ++i) cov[6 * i + i] = orientation_variance_rad2;
  return m;
}

irpos_msgs::msg::SiteMap toSiteMapMsg(const vision::SiteMap& site, std::string_view frame_id,
                                      const builtin_interfaces::msg::Time& stamp) {
  irpos_msgs::msg::SiteMap m;
  m.header(header(frame_id, stamp));
  for (std::size_t i = 0; i < site.sets.size(); ++i) {
    const vision::LedSet& set = site.sets[i];
    if (set.id < 0 || set.id > vision::kMaxLedSetId) {
      throw std::invalid_argument("sets[" + std::to_string(i) + "].id: " + std::to_string(set.id) +
                                  " is outside 0.." + std::to_string(vision::kMaxLedSetId));
    }
    irpos_msgs::msg::LedSet out;
    out.id(static_cast<std::uint8_t>(set.id));
    out.pose(pose(set.world_from_set));
    const auto leds = set.leds.imageOrder();
    for (std::size_t k = 0; k < leds.size(); ++k) {
      out.leds()[k] = point(leds[k]);
      out.leds_world()[k] = point(set.world_from_set * leds[k]);
    }
    m.sets().push_back(out);
  }
  return m;
}

irpos_msgs::msg::Status toStatusMsg(const ServiceStatus& status, std::string_view frame_id,
                                    const builtin_interfaces::msg::Time& stamp) {
  irpos_msgs::msg::Status m;
  m.header(header(frame_id, stamp));
  m.frames_in_hz(status.frames_in_hz);
  m.frames_out_hz(status.frames_out_hz);
  m.frames_dropped(status.frames_dropped);
  m.camera_state(status.camera_state);
  m.last_error(status.last_error);
  m.processing_p50_us(status.processing_p50_us);
  m.processing_p90_us(status.processing_p90_us);
  m.processing_p99_us(status.processing_p99_us);
  m.uptime_s(status.uptime_s);
  m.version(status.version);
  m.recorder_frames_written(status.recorder_frames_written);
  m.recorder_frames_dropped(status.recorder_frames_dropped);
  m.attitude_samples(status.attitude_samples);
  m.attitude_rejected(status.attitude_rejected);
  m.attitude_frames(status.attitude_frames);
  return m;
}

}  // namespace irpos::dds
