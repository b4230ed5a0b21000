// The body figures of irpos-eval (BodyFigures): a body::BodyEstimator over every processed frame,
// compared with the truth body pose and velocity afterwards.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <vector>

#include "evaluation.hpp"
#include "irpos/body/estimator.hpp"

namespace irpos::eval {

class BodyTrack {
 public:
  explicit BodyTrack(const body::EstimatorParams& params);

  // Frame `index` of the source, in order (unreadable frames left out), with its fix.
  void add(std::size_t index, const FrameSample& sample, const vision::Fix& fix);
  // Per distance group (FrameSample::group_distance_m).
  std::map<double, BodyFigures> figures() const;

 private:
  struct Entry {
    std::size_t index = 0;                   // frame index in the source
    double group = 0;                        // distance group
    std::int64_t stamp_ns = 0;               // capture stamp
    bool continues = true;                   // continues the previous frame
    std::optional<Eigen::Vector3d> truth_m;  // truth body position, if known
    body::BodyEstimate estimate;
  };
  body::BodyEstimator estimator_;
  std::vector<Entry> entries_;
};

}  // namespace irpos::eval
