#include "body_track.hpp"

#include <algorithm>
#include <cmath>

namespace irpos::eval {

BodyTrack::BodyTrack(const body::EstimatorParams& params) : estimator_(params) {}

void BodyTrack::add(std::size_t index, const FrameSample& s, const vision::Fix& fix) {
  Entry e;
  e.index = index;
  e.group = s.group_distance_m;
  e.stamp_ns = s.info.stamp_ns;
  e.continues = s.continues_previous && (entries_.empty() || entries_.back().index + 1 == index);
  if (s.world_from_camera) {
    const vision::Pose world_from_body =
        *s.world_from_camera * estimator_.params().mounting.body_from_camera.inverse();
    e.truth_m = world_from_body.translation;
  }
  e.estimate = estimator_.update(fix, !e.continues);
  entries_.push_back(std::move(e));
}

std::map<double, BodyFigures> BodyTrack::figures() const {
  struct Sums {
    BodyFigures f;
    double sq_v = 0, sq_p = 0;
    std::size_t positions = 0;
  };
  std::map<double, Sums> sums;
  for (std::size_t k = 0; k < entries_.size(); ++k) {
    const Entry& e = entries_[k];
    Sums& s = sums[e.group];
    if (e.estimate.restart != body::Restart::None && e.estimate.restart != body::Restart::First) {
      ++s.f.restarts;
    }
    if (!e.estimate.valid() || !e.truth_m) continue;
    s.sq_p += (e.estimate.pose.position_m - *e.truth_m).squaredNorm();
    ++s.positions;
    if (!e.estimate.velocity_valid || k == 0 || k + 1 == entries_.size()) continue;
    const Entry& before = entries_[k - 1];
    const Entry& after = entries_[k + 1];
    if (!e.continues || !after.continues || !before.truth_m || !after.truth_m) continue;
    const double dt = static_cast<double>(after.stamp_ns - before.stamp_ns) * 1e-9;
    if (!(dt > 0)) continue;
    const Eigen::Vector3d v_true = (*after.truth_m - *before.truth_m) / dt;
    const double err = (e.estimate.velocity_mps - v_true).norm();
    s.sq_v += err * err;
    s.f.velocity_max_mps = std::max(s.f.velocity_max_mps, err);
    ++s.f.velocity_frames;
  }
  std::map<double, BodyFigures> out;
  for (auto& [group, s] : sums) {
    if (s.f.velocity_frames > 0) {
      s.f.velocity_rms_mps = std::sqrt(s.sq_v / static_cast<double>(s.f.velocity_frames));
    }
    if (s.positions > 0) s.f.position_rms_m = std::sqrt(s.sq_p / static_cast<double>(s.positions));
    out[group] = s.f;
  }
  return out;
}

}  // namespace irpos::eval
