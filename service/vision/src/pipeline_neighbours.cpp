// Neighbour rivals of a chosen triple (docs/vision.md, "Neighbour rivals"): the triples that share
// two of its blobs are resected whatever their rank, and one that gives another plausible pose,
// or a merged blob where the third LED may hide, makes the frame AMBIGUOUS.
#include "irpos/vision/pipeline.hpp"
#include "pipeline_detail.hpp"

namespace irpos::vision {

std::optional<std::string_view> Pipeline::neighbourRival(
    const Fix& chosen, const std::array<int, 3>& abc, bool recent,
    const std::optional<AttitudeObservation>& attitude,
    const std::function<Fix(const std::array<int, 3>&)>& candidate,
    AmbiguityMemory::Explanation* rival_pose) const {
  const auto& cfg = config_;
  if (cfg.triplet.max_neighbour_rivals <= 0) return std::nullopt;
  const std::vector<NeighbourTriple> neighbours =
      neighbourTriples(blobs_, abc, cfg.triplet, cfg.camera.fx_px,
                       static_cast<std::size_t>(cfg.triplet.max_neighbour_rivals));
  for (const NeighbourTriple& n : neighbours) {
    // Without the attitude a position-only test is the flight volume alone, which nearly any
    // triangle of blobs passes: no evidence (measured: distractors at 2 m, seeds 1 / 7, 6 / 2 of
    // 598 right fixes refused by a lamp beside an LED). So merged blobs need the attitude.
    if (n.merged && !attitude) continue;
    Fix x = candidate(n.abc);
    bool marginal = false;
    detail::ResectedTriple pose;
    const bool posed = resolvePose(x, recent, pose);
    // A merged blob is two sources: only its position is tested (its size and shape are not an
    // LED's by construction).
    const bool only_photometry = posed && judgePose(x, pose, recent, attitude, &marginal, n.merged);
    // The same rival rule as locate()'s (rivalKind).
    bool rival = detail::rivalKind(x, marginal, only_photometry, attitude.has_value()) !=
                 detail::RivalKind::None;
    bool merged = n.merged;
    if (!rival && !merged && attitude && posed && x.status == FixStatus::Implausible) {
      // Larger than the blob it replaces and refused by a blob check: an LED merged with a
      // neighbour (a stray beside it) is larger than the LED alone and fails the size checks
      // for that reason (stray_leds_static, seed 7, 6-7 m: B with a stray 5 px off, r 4.1 px
      // against 3.1 for the stand-in, refused by the learned photometry). Its position is tested.
      if (blobs_[static_cast<std::size_t>(n.added)].radius_px >
          blobs_[static_cast<std::size_t>(n.replaced)].radius_px) {
        // The same pose judged again, as a position only: the resection and the pose do not
        // depend on the checks, so it is not resected again (judgePose sets the verdict anew;
        // a pose outside the flight volume had no pose to judge, `posed`, and stays none).
        const bool as_merged_photometry = judgePose(x, pose, recent, attitude, &marginal, true);
        rival = detail::rivalKind(x, marginal, as_merged_photometry, attitude.has_value()) !=
                detail::RivalKind::None;
        merged = true;
      }
    }
    if (!rival) continue;
    // No strayContradiction here, unlike locate()'s ranked triples: there a pose the stray map
    // contradicts becomes a marginal rejection, and rivalKind makes that a Pose rival as it makes
    // a valid pose one, so the verdict would be the same (a rival) either way.
    if (samePose(x.position_m, chosen.position_m, chosen.range_m, cfg.rivals)) continue;
    *rival_pose = {x.position_m, x.position_sigma_m, x.range_m};
    return merged ? "an LED of the chosen triple may be unresolved in a merged blob that gives "
                    "another plausible pose"
                  : "a triple sharing two blobs with the chosen one gives another plausible pose";
  }
  return std::nullopt;
}

}  // namespace irpos::vision
