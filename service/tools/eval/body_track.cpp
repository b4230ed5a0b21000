#include "body_track.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace irpos::eval {

BodyTrack::BodyTrack(const body::EstimatorParams& params) : estimator_(params) {}

void BodyTrack::add(std::size_t index, const FrameSample& s, const vision::Fix& fix,
                    std::optional<double> range_m) {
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
  e.range_m = range_m;
  e.estimate = estimator_.update(fix, !e.continues);
  entries_.push_back(std::move(e));
}

std::optional<Eigen::Vector3d> BodyTrack::trueVelocity(std::size_t k) const {
  if (k == 0 || k + 1 >= entries_.size()) return std::nullopt;
  const Entry& e = entries_[k];
  const Entry& before = entries_[k - 1];
  const Entry& after = entries_[k + 1];
  if (!e.continues || !after.continues || !before.truth_m || !after.truth_m) return std::nullopt;
  const double dt = static_cast<double>(after.stamp_ns - before.stamp_ns) * 1e-9;
  if (!(dt > 0)) return std::nullopt;
  return Eigen::Vector3d((*after.truth_m - *before.truth_m) / dt);
}

std::map<double, BodyFigures> BodyTrack::figures(double max_range_m) const {
  struct Sums {
    BodyFigures f;
    double sq_v = 0, sq_p = 0, nees = 0;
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
    if (max_range_m > 0 && !(e.range_m && *e.range_m <= max_range_m)) continue;
    s.sq_p += (e.estimate.pose.position_m - *e.truth_m).squaredNorm();
    ++s.positions;
    if (!e.estimate.velocity_valid) {
      ++s.f.velocity_invalid_frames;
      continue;
    }
    const std::optional<Eigen::Vector3d> v_true = trueVelocity(k);
    if (!v_true) continue;
    const Eigen::Vector3d err = e.estimate.velocity_mps - *v_true;
    s.sq_v += err.squaredNorm();
    s.nees += err.dot(e.estimate.velocity_cov.ldlt().solve(err));
    s.f.velocity_max_mps = std::max(s.f.velocity_max_mps, err.norm());
    ++s.f.velocity_frames;
  }
  std::map<double, BodyFigures> out;
  for (auto& [group, s] : sums) {
    if (s.f.velocity_frames > 0) {
      const auto n = static_cast<double>(s.f.velocity_frames);
      s.f.velocity_rms_mps = std::sqrt(s.sq_v / n);
      s.f.velocity_nees = s.nees / n;
    }
    s.f.max_range_m = max_range_m > 0 ? max_range_m : 0;
    if (s.positions > 0) s.f.position_rms_m = std::sqrt(s.sq_p / static_cast<double>(s.positions));
    out[group] = s.f;
  }
  return out;
}

void BodyTrack::writeCsv(std::FILE* out, const std::string& scenario) const {
  for (std::size_t k = 0; k < entries_.size(); ++k) {
    const Entry& e = entries_[k];
    const body::BodyEstimate& b = e.estimate;
    std::fprintf(out, "%s,%zu,%lld,", scenario.c_str(), e.index,
                 static_cast<long long>(e.stamp_ns));
    if (e.range_m) std::fprintf(out, "%.4f", *e.range_m);
    std::fprintf(out, ",%d,%d,%d,%.5f,%.5f,%.5f,", b.valid() ? 1 : 0, b.velocity_valid ? 1 : 0,
                 static_cast<int>(b.restart), b.velocity_mps.x(), b.velocity_mps.y(),
                 b.velocity_mps.z());
    if (const auto v = trueVelocity(k)) {
      std::fprintf(out, "%.5f,%.5f,%.5f,", v->x(), v->y(), v->z());
    } else {
      std::fprintf(out, ",,,");
    }
    const Eigen::Vector3d sigma = b.velocity_cov.diagonal().cwiseMax(0).cwiseSqrt();
    std::fprintf(out, "%.5f,%.5f,%.5f,", sigma.x(), sigma.y(), sigma.z());
    if (b.valid() && e.truth_m) std::fprintf(out, "%.5f", (b.pose.position_m - *e.truth_m).norm());
    std::fprintf(out, "\n");
  }
}

}  // namespace irpos::eval
