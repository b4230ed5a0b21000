// The body figures of irpos-eval (BodyFigures): a body::BodyEstimator over every processed frame,
// compared with the truth body pose and velocity afterwards.
#pragma once

#include <cstddef>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "evaluation.hpp"
#include "irpos/body/estimator.hpp"

namespace irpos::eval {

// The columns of BodyTrack::writeCsv: scenario, frame index, capture stamp (ns), true range
// (m, empty if unknown), fix valid (0/1), velocity valid (0/1), restart code (body::Restart),
// velocity estimate (world, m/s), true velocity (empty where it cannot be formed), the
// velocity's 1-sigma per axis (sqrt of the covariance's diagonal, m/s), body position error (m).
inline constexpr const char* kBodyCsvHeader =
    "scenario,index,stamp_ns,range_m,fix_valid,velocity_valid,restart,vx,vy,vz,vx_true,vy_true,"
    "vz_true,sigma_vx,sigma_vy,sigma_vz,position_error_m\n";

class BodyTrack {
 public:
  explicit BodyTrack(const body::EstimatorParams& params);

  // Frame `index` of the source, in order (unreadable frames left out), with its fix and its true
  // range (camera to its LED set), if known.
  void add(std::size_t index, const FrameSample& sample, const vision::Fix& fix,
           std::optional<double> range_m);
  // What the last add() did to the filter (Restart::None before the first).
  body::Restart lastRestart() const {
    return entries_.empty() ? body::Restart::None : entries_.back().estimate.restart;
  }
  // Per distance group (FrameSample::group_distance_m), over the frames whose true range is at
  // most max_range_m (<= 0: every frame; a frame of unknown range then does not count).
  std::map<double, BodyFigures> figures(double max_range_m = 0) const;
  // One CSV row per frame (kBodyCsvHeader), `scenario` in the first column.
  void writeCsv(std::FILE* out, const std::string& scenario) const;

 private:
  struct Entry {
    std::size_t index = 0;                   // frame index in the source
    double group = 0;                        // distance group
    std::int64_t stamp_ns = 0;               // capture stamp
    bool continues = true;                   // continues the previous frame
    std::optional<Eigen::Vector3d> truth_m;  // truth body position, if known
    std::optional<double> range_m;           // true range, if known
    body::BodyEstimate estimate;
  };
  // The true velocity at entries_[k]: the central difference of its neighbours' truth, when both
  // continue and are known.
  std::optional<Eigen::Vector3d> trueVelocity(std::size_t k) const;

  body::BodyEstimator estimator_;
  std::vector<Entry> entries_;
};

}  // namespace irpos::eval
