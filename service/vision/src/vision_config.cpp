// validate(VisionConfig) and the status names: the configuration side of the pipeline.
#include <cmath>

#include "irpos/vision/pipeline.hpp"

namespace irpos::vision {

std::string_view toString(FixStatus s) {
  switch (s) {
    case FixStatus::Ok:
      return "OK";
    case FixStatus::NoLeds:
      return "NO_LEDS";
    case FixStatus::Saturated:
      return "SATURATED";
    case FixStatus::NoTriplet:
      return "NO_TRIPLET";
    case FixStatus::Ambiguous:
      return "AMBIGUOUS";
    case FixStatus::NoSolution:
      return "NO_SOLUTION";
    case FixStatus::Implausible:
      return "IMPLAUSIBLE";
    case FixStatus::BadInput:
      return "BAD_INPUT";
    case FixStatus::TooManyBlobs:
      return "TOO_MANY_BLOBS";
  }
  return "UNKNOWN";
}

std::string validate(const VisionConfig& c) {
  std::string why;
  const auto add = [&](const std::string& section, const std::string& text) {
    if (!text.empty()) why += section + ": " + text + "\n";
  };
  if (const auto cam = validate(c.camera)) add("camera", *cam);
  add("threshold", validate(c.threshold));
  add("triplet", validate(c.triplet));
  add("plausibility", validate(c.plausibility));
  add("orientation", validate(c.orientation));
  add("rivals", validate(c.rivals));
  add("photometry", validate(c.photometry));
  add("stray_map", validate(c.stray_map));
  const auto leds = c.leds.imageOrder();
  for (const auto& p : leds) {
    if (!p.allFinite()) add("leds", "positions must be finite");
  }
  if ((leds[0] - leds[2]).norm() < 1e-3) add("leds", "left and right LED coincide");
  if (std::abs(c.world_from_tripod.rotation.norm() - 1.0) > 1e-6 ||
      !c.world_from_tripod.translation.allFinite()) {
    add("world_from_tripod", "rotation must be a unit quaternion, translation finite");
  }
  if (c.newton.max_iterations < 1 || c.newton.damped_iterations < 0 ||
      !(c.newton.damping > 0 && c.newton.damping <= 1)) {
    add("newton", "need max_iterations >= 1, damped_iterations >= 0, 0 < damping <= 1");
  }
  if (c.blobs.max_runs < 1 || c.blobs.max_blobs < 3) add("blobs", "max_runs >= 1, max_blobs >= 3");
  if (!(c.centroid_sigma_px > 0)) add("centroid_sigma_px", "must be > 0");
  if (!(c.centroid_halo_fraction >= 0 && c.centroid_halo_fraction < 1)) {
    add("centroid_halo_fraction", "must be in [0, 1)");
  }
  if (!(c.max_p3p_disagreement_m > 0)) add("max_p3p_disagreement_m", "must be > 0");
  if (!(c.led_height_above_floor_m >= 0)) add("led_height_above_floor_m", "must be >= 0");
  if (c.tracking.max_age_frames < 1 || !(c.tracking.margin_px > 0)) {
    add("tracking", "max_age_frames >= 1 and margin_px > 0");
  }
  if (c.tracking.audit_every_frames < 0) add("tracking.audit_every_frames", "must be >= 0");
  return why;
}

}  // namespace irpos::vision
