#include "irpos/body/velocity_filter.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace irpos::body {

VelocityFilter::VelocityFilter(VelocityFilterParams params) : params_(params) {}

bool VelocityFilter::velocityValid() const {
  if (fixes_in_track_ < 2) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(velocityCovariance(),
                                                           Eigen::EigenvaluesOnly);
  const double largest = eig.eigenvalues().maxCoeff();  // ascending; NaN fails below
  const double limit = params_.valid_sigma_mps;
  return largest <= limit * limit;
}

void VelocityFilter::reset() {
  told_reset_ = started_;
  fixes_in_track_ = 0;
}

void VelocityFilter::start(const Eigen::Vector3d& position_m, const Eigen::Matrix3d& r,
                           std::int64_t stamp_ns) {
  x_.setZero();
  x_.head<3>() = position_m;
  p_.setZero();
  p_.topLeftCorner<3, 3>() = r;
  const double sv = params_.initial_speed_sigma_mps;
  const double sa = params_.initial_accel_sigma_mps2;
  p_.block<3, 3>(3, 3) = Eigen::Matrix3d::Identity() * sv * sv;
  p_.block<3, 3>(6, 6) = Eigen::Matrix3d::Identity() * sa * sa;
  last_stamp_ns_ = stamp_ns;
  fixes_in_track_ = 1;
  told_reset_ = false;
}

Restart VelocityFilter::update(const Eigen::Vector3d& position_m,
                               const Eigen::Matrix3d& position_cov_m2, std::int64_t stamp_ns) {
  const double floor2 = params_.position_floor_m * params_.position_floor_m;
  const Eigen::Matrix3d r = position_cov_m2 + Eigen::Matrix3d::Identity() * floor2;
  Restart why = Restart::None;
  const double dt = static_cast<double>(stamp_ns - last_stamp_ns_) * 1e-9;
  if (!started_) {
    why = Restart::First;
  } else if (told_reset_) {
    why = Restart::Told;
  } else if (!(dt > 0)) {
    why = Restart::BadTime;
  } else if (dt > params_.stale_timeout_s) {
    why = Restart::Stale;
  }
  if (why != Restart::None) {
    if (why != Restart::First) ++restarts_;
    started_ = true;
    start(position_m, r, stamp_ns);
    return why;
  }

  // Predict.
  const Eigen::Matrix3d i3 = Eigen::Matrix3d::Identity();
  Matrix9d f = Matrix9d::Identity();
  f.block<3, 3>(0, 3) = i3 * dt;
  f.block<3, 3>(0, 6) = i3 * (dt * dt / 2);
  f.block<3, 3>(3, 6) = i3 * dt;
  const double q = params_.jerk_psd_m2ps5;
  const double t2 = dt * dt, t3 = t2 * dt, t4 = t3 * dt, t5 = t4 * dt;
  Matrix9d qm;
  qm << i3 * (t5 / 20), i3 * (t4 / 8), i3 * (t3 / 6),  //
      i3 * (t4 / 8), i3 * (t3 / 3), i3 * (t2 / 2),     //
      i3 * (t3 / 6), i3 * (t2 / 2), i3 * dt;
  qm *= q;
  const Vector9d x = f * x_;
  const Matrix9d p = f * p_ * f.transpose() + qm;

  // Gate, then update (H = [I 0]).
  const Eigen::Vector3d y = position_m - x.head<3>();
  const Eigen::Matrix3d s = p.topLeftCorner<3, 3>() + r;
  const Eigen::LDLT<Eigen::Matrix3d> s_ldlt(s);
  const double d2 = y.dot(s_ldlt.solve(y));
  if (!(d2 <= params_.gate_chi2)) {  // also NaN
    ++restarts_;
    start(position_m, r, stamp_ns);
    return Restart::Jump;
  }
  const Eigen::Matrix<double, 9, 3> pht = p.leftCols<3>();
  const Eigen::Matrix<double, 9, 3> k = s_ldlt.solve(pht.transpose()).transpose();
  x_ = x + k * y;
  // Joseph form: stays symmetric and positive definite with rounding.
  Matrix9d ikh = Matrix9d::Identity();
  ikh.leftCols<3>() -= k;
  p_ = ikh * p * ikh.transpose() + k * r * k.transpose();
  p_ = 0.5 * (p_ + p_.transpose()).eval();
  last_stamp_ns_ = stamp_ns;
  if (fixes_in_track_ < 2) ++fixes_in_track_;
  return Restart::None;
}

}  // namespace irpos::body
