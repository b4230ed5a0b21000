#include "irpos/body/estimator.hpp"

namespace irpos::body {

Eigen::Matrix3d BodyEstimate::velocityCovInBody() const {
  const Eigen::Matrix3d r = pose.orientation.toRotationMatrix();  // world_from_body
  return r.transpose() * velocity_cov * r;
}

BodyEstimator::BodyEstimator(EstimatorParams params) : params_(params), filter_(params.filter) {}

BodyEstimate BodyEstimator::update(const vision::Fix& fix, bool discontinuity) {
  if (discontinuity) filter_.reset();
  BodyEstimate e;
  e.frame_sequence = fix.sequence;
  e.source_stamp_ns = fix.stamp_ns;
  e.status = fix.status;
  e.pose = bodyPose(fix, params_.mounting);
  if (fix.valid()) {
    e.restart =
        filter_.update(e.pose.position_m, e.pose.covariance.topLeftCorner<3, 3>(), fix.stamp_ns);
    e.quality = quality(fix.position_cov_m2, fix.residual_px, params_.quality);
  }
  e.velocity_mps = filter_.velocity();
  e.velocity_cov = filter_.velocityCovariance();
  e.velocity_valid = fix.valid() && filter_.velocityValid();
  e.reset_counter = static_cast<std::uint8_t>(filter_.restarts() & 0xffu);
  return e;
}

}  // namespace irpos::body
