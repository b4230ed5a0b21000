// A Kalman filter over the body positions of valid fixes: the body velocity and its covariance.
// Only the velocity is an output: the published position stays the raw fix (a flight controller
// fuses raw fixes better than our smoothed ones).
//
// Model: constant acceleration driven by white jerk, per world axis (the "constant-velocity"
// filter of issue #14 one order up). State x = (p, v, a) in the world frame (9), jerk spectral
// density q (m^2/s^5): F = [I dt I dt^2/2 I; 0 I dt I; 0 0 I], Q = q [dt^5/20, dt^4/8, dt^3/6;
// dt^4/8, dt^3/3, dt^2/2; dt^3/6, dt^2/2, dt] (each times I). Measurement: the body position with
// the fix's covariance (plus a floor, so an over-confident fix cannot lock the filter).
// Why not a finite difference: the difference of two fixes 1/60 s apart turns 5 mm of noise into
// 0.4 m/s. Why not constant velocity: a MAV turning at 2 m/s^2 makes a constant-velocity filter
// lag; tuned on the recorded figure_eight fixes (docs/accuracy.md, "Body velocity") the best
// constant-velocity filter had 0.108 m/s RMS, this one 0.048 m/s.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "irpos/vision/plausibility.hpp"

namespace irpos::body {

struct VelocityFilterParams {
  // Jerk spectral density, m^2/s^5: how fast the acceleration may change. Larger follows
  // manoeuvres faster, smaller smooths more (tuned on figure_eight, docs/accuracy.md).
  double jerk_psd_m2ps5 = 10.0;
  // Measurement noise floor, metres (1-sigma added in quadrature to the fix's own covariance).
  double position_floor_m = 0.002;
  // Initial velocity and acceleration 1-sigma at a (re)start: the vehicle may be moving (and
  // turning) when tracking begins. m/s, m/s^2.
  double initial_speed_sigma_mps = 3.0;
  double initial_accel_sigma_mps2 = 5.0;
  // Innovation gate: a fix whose squared Mahalanobis distance to the prediction exceeds this (chi^2
  // with 3 degrees of freedom; 30 is p < 2e-6 for a consistent filter) is a scene jump: restart.
  double gate_chi2 = 30.0;
  // The velocity is called valid (velocityValid()) only once the 1-sigma of its least certain
  // direction (the square root of the velocity covariance's largest eigenvalue) is at most this,
  // m/s. A track's first fixes know little about the velocity (it starts from rest, 1-sigma
  // initial_speed_sigma_mps): the covariance says so, but a flight controller that weighs vision
  // velocity by a fixed noise (ArduPilot's VISO_VEL_M_NSE) or only looks at a valid flag would
  // fuse those first estimates as good ones. 0.5 m/s is a quarter of a lab MAV's 2 m/s and
  // above the steady state of the farthest fixes (0.21-0.27 m/s at 14 m): it drops a track's
  // first frames and the far, poorly seen stretches, not the ordinary flight
  // (docs/accuracy.md, "Body velocity").
  double valid_sigma_mps = 0.5;
  // A gap between valid fixes longer than this restarts the filter (seconds): the vision core's
  // loss timeout, after which its next fix starts a new track anyway. irpos-service passes
  // vision.loss_timeout_s.
  double stale_timeout_s = vision::PlausibilityParams{}.loss_timeout_s;
};

// Why update() restarted the filter (None: it went on).
enum class Restart : std::uint8_t {
  None = 0,
  First = 1,    // the first fix ever: a start, not a restart (reset_counter stays)
  Stale = 2,    // longer than stale_timeout_s since the last valid fix
  Jump = 3,     // innovation outside the gate: the scene jumped
  Told = 4,     // the caller said the frames do not continue (source discontinuity, reset())
  BadTime = 5,  // the stamp went backwards or did not advance
};

class VelocityFilter {
 public:
  explicit VelocityFilter(VelocityFilterParams params = {});

  // One valid fix: body position (world, m), its 3x3 covariance (m^2), its stamp (ns, the
  // source's clock). Returns whether (and why) the filter restarted on it.
  Restart update(const Eigen::Vector3d& position_m, const Eigen::Matrix3d& position_cov_m2,
                 std::int64_t stamp_ns);
  // Forget the track: the next update() restarts it (Restart::Told).
  void reset();

  // Velocity after the last update, world frame, m/s, and its covariance, (m/s)^2: always the
  // filter's, valid or not.
  Eigen::Vector3d velocity() const { return x_.segment<3>(3); }
  Eigen::Matrix3d velocityCovariance() const { return p_.block<3, 3>(3, 3); }
  // Valid once two fixes of one track are in and the velocity's largest 1-sigma is at most
  // valid_sigma_mps.
  bool velocityValid() const;
  // How many times the filter restarted (not counting the first start).
  std::uint64_t restarts() const { return restarts_; }

 private:
  void start(const Eigen::Vector3d& position_m, const Eigen::Matrix3d& r, std::int64_t stamp_ns);

  VelocityFilterParams params_;
  using Vector9d = Eigen::Matrix<double, 9, 1>;
  using Matrix9d = Eigen::Matrix<double, 9, 9>;
  Vector9d x_ = Vector9d::Zero();  // (p, v, a), world frame
  Matrix9d p_ = Matrix9d::Zero();  // state covariance
  std::int64_t last_stamp_ns_ = 0;
  int fixes_in_track_ = 0;   // fixes since the last (re)start, saturating at 2
  bool started_ = false;     // a track has ever been started
  bool told_reset_ = false;  // reset() since the last update
  std::uint64_t restarts_ = 0;
};

}  // namespace irpos::body
