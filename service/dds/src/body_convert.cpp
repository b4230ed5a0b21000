#include "irpos/dds/body_convert.hpp"

#include <limits>

#include "irpos/body/ned.hpp"
#include "irpos/dds/convert.hpp"

namespace irpos::dds {
namespace {

namespace pc = px4_msgs::msg::VehicleOdometry_Constants;

static_assert(kUnknownOrientationVariance == body::kUnknownOrientationVariance);

std_msgs::msg::Header header(const std::string& frame_id, const builtin_interfaces::msg::Time& t) {
  std_msgs::msg::Header h;
  h.stamp(t);
  h.frame_id(frame_id);
  return h;
}

geometry_msgs::msg::Vector3 vector3(const Eigen::Vector3d& v) {
  geometry_msgs::msg::Vector3 out;
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
  return out;
}

geometry_msgs::msg::Pose pose(const body::BodyPose& b) {
  geometry_msgs::msg::Pose out;
  out.position().x(b.position_m.x());
  out.position().y(b.position_m.y());
  out.position().z(b.position_m.z());
  const Eigen::Quaterniond q = b.orientation.normalized();
  out.orientation().x(q.x());
  out.orientation().y(q.y());
  out.orientation().z(q.z());
  out.orientation().w(q.w());
  return out;
}

geometry_msgs::msg::PoseWithCovariance poseWithCovariance(const body::BodyPose& b) {
  geometry_msgs::msg::PoseWithCovariance out;
  out.pose(pose(b));
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c)
      out.covariance()[static_cast<std::size_t>(6 * r + c)] = b.covariance(r, c);
  }
  return out;
}

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

void put(std::array<float, 3>& out, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) out[static_cast<std::size_t>(i)] = static_cast<float>(v[i]);
}

}  // namespace

irpos_msgs::msg::BodyState toBodyStateMsg(const body::BodyEstimate& e, const BodyFrames& frames,
                                          const builtin_interfaces::msg::Time& stamp) {
  irpos_msgs::msg::BodyState m;
  m.header(header(frames.world, stamp));
  m.child_frame_id(frames.body);
  m.frame_sequence(e.frame_sequence);
  m.status(toStatusCode(e.status));
  m.reset_counter(e.reset_counter);
  m.quality(e.valid() ? e.quality : body::kInvalidQuality);
  m.pose(poseWithCovariance(e.pose));
  m.velocity(vector3(e.velocity_mps));
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      m.velocity_covariance()[static_cast<std::size_t>(3 * r + c)] = e.velocity_cov(r, c);
  }
  m.velocity_valid(e.velocity_valid);
  return m;
}

nav_msgs::msg::Odometry toOdometryMsg(const body::BodyEstimate& e, const BodyFrames& frames,
                                      const builtin_interfaces::msg::Time& stamp) {
  nav_msgs::msg::Odometry m;
  m.header(header(frames.world, stamp));
  m.child_frame_id(frames.body);
  m.pose(poseWithCovariance(e.pose));
  std::array<double, 36>& cov = m.twist().covariance();
  cov.fill(0.0);
  if (e.velocity_valid) {
    m.twist().twist().linear(vector3(e.velocityInBody()));
    const Eigen::Matrix3d c = e.velocityCovInBody();
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) cov[static_cast<std::size_t>(6 * r + k)] = c(r, k);
    }
  } else {
    for (int i = 0; i < 3; ++i) cov[static_cast<std::size_t>(7 * i)] = kUnknownOrientationVariance;
  }
  for (int i = 3; i < 6; ++i) cov[static_cast<std::size_t>(7 * i)] = kUnknownOrientationVariance;
  return m;
}

geometry_msgs::msg::PoseWithCovarianceStamped toBodyPoseMsg(
    const body::BodyEstimate& e, const BodyFrames& frames,
    const builtin_interfaces::msg::Time& stamp) {
  geometry_msgs::msg::PoseWithCovarianceStamped m;
  m.header(header(frames.world, stamp));
  m.pose(poseWithCovariance(e.pose));
  return m;
}

tf2_msgs::msg::TFMessage toTfMessage(const body::BodyEstimate& e, const BodyFrames& frames,
                                     const builtin_interfaces::msg::Time& stamp) {
  geometry_msgs::msg::TransformStamped t;
  t.header(header(frames.world, stamp));
  t.child_frame_id(frames.body);
  const geometry_msgs::msg::Pose p = pose(e.pose);
  t.transform().translation().x(p.position().x());
  t.transform().translation().y(p.position().y());
  t.transform().translation().z(p.position().z());
  t.transform().rotation(p.orientation());
  tf2_msgs::msg::TFMessage m;
  m.transforms().push_back(t);
  return m;
}

px4_msgs::msg::VehicleOdometry toVehicleOdometryMsg(const body::BodyEstimate& e, Px4PoseFrame frame,
                                                    std::uint64_t timestamp_us,
                                                    std::uint64_t sample_us) {
  px4_msgs::msg::VehicleOdometry m;
  m.timestamp(timestamp_us);
  m.timestamp_sample(sample_us);
  const bool ned = frame == Px4PoseFrame::Ned;
  m.pose_frame(ned ? pc::POSE_FRAME_NED : pc::POSE_FRAME_FRD);
  put(m.position(), body::enuToNed(e.pose.position_m));
  const Eigen::Quaterniond q = body::enuFluToNedFrd(e.pose.orientation);
  m.q({static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
       static_cast<float>(q.z())});
  m.velocity_frame(ned ? pc::VELOCITY_FRAME_NED : pc::VELOCITY_FRAME_FRD);
  m.angular_velocity({kNaN, kNaN, kNaN});
  put(m.position_variance(),
      body::enuToNed(Eigen::Matrix3d(e.pose.covariance.topLeftCorner<3, 3>())).diagonal());
  if (e.pose.orientation_covariance_known) {
    put(m.orientation_variance(),
        body::enuToNed(Eigen::Matrix3d(e.pose.covariance.bottomRightCorner<3, 3>())).diagonal());
  } else {
    m.orientation_variance({kNaN, kNaN, kNaN});
  }
  if (e.velocity_valid) {
    put(m.velocity(), body::enuToNed(e.velocity_mps));
    put(m.velocity_variance(), body::enuToNed(e.velocity_cov).diagonal());
  } else {
    m.velocity({kNaN, kNaN, kNaN});
    m.velocity_variance({kNaN, kNaN, kNaN});
  }
  m.reset_counter(e.reset_counter);
  m.quality(e.valid() ? e.quality : body::kInvalidQuality);
  return m;
}

}  // namespace irpos::dds
