// Where over a flight area a fix is possible (issue #16's planning tool, irpos-site): for the
// points of a grid in the room, at the flight heights and camera headings asked for, whether all
// three LEDs of some LED set fall inside the camera's image at a range of at most max_range_m.
//
// Pure geometry, no rendering and no pipeline: an LED is seen from every side and never hidden
// (walls, people, the vehicle's own frame are not modelled), and what the vision pipeline then
// makes of a view (LEDs merged at a steep angle, look-alikes, which set it is) is not either. So
// the map is an upper bound: where it says no, no fix is possible; where it says yes, the
// accuracy tables (docs/accuracy.md) tell how good one is at that range.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "irpos/vision/camera_model.hpp"
#include "irpos/vision/site.hpp"

namespace irpos::plan {

struct CoverageParams {
  Eigen::Vector3d room_min_m = Eigen::Vector3d(0, 0, 0);  // the area to plan, world frame, m
  Eigen::Vector3d room_max_m = Eigen::Vector3d(10, 10, 3);
  double cell_m = 0.5;  // grid spacing in x and y, metres (cells centred in the room)
  // Camera heights (world z) sampled at each cell, metres; empty: the room's middle height.
  std::vector<double> heights_m;
  // Camera headings: the optical axis's direction about world z, from +x towards +y, degrees.
  // Sampled from heading_min_deg in steps of heading_step_deg up to heading_max_deg (once only
  // when the range is a whole turn).
  double heading_min_deg = -180;
  double heading_max_deg = 180;
  double heading_step_deg = 5;
  double pitch_deg = 0;     // optical axis above the horizontal, degrees (image rows level)
  double max_range_m = 15;  // the farthest an LED may be from the camera, metres
  double margin_px = 2;     // LED images at least this far inside the image border, pixels
};

// Every problem of `params`, each starting with its key ("cell_m: ..."); empty if usable.
std::vector<std::string> validate(const CoverageParams& params);

// world_from_camera of a camera (optical frame: x right, y down, z forward) whose optical axis
// points at `heading_deg` about world z and `pitch_deg` above the horizontal, image x level.
Eigen::Quaterniond cameraOrientation(double heading_deg, double pitch_deg);

// Whether all three LEDs of `set` are in the image of `camera` at `world_from_camera`: each in
// front of it, at most `max_range_m` away, within the camera's widest ray (maxViewAngleRad: the
// lens model is not used beyond the image, where it may fold back) and projected at least
// `margin_px` inside the image.
bool setInView(const vision::LedSet& set, const vision::CameraModel& camera,
               const vision::Pose& world_from_camera, double max_range_m, double margin_px);

// The result over the grid.
struct CoverageMap {
  int nx = 0;                        // cells along x
  int ny = 0;                        // cells along y
  Eigen::Vector2d origin_m{0, 0};    // centre of cell (0, 0), world x and y, metres
  double cell_m = 0;                 // cell size, metres
  std::vector<double> heights_m;     // the heights sampled, metres
  std::vector<double> headings_deg;  // the headings sampled, degrees
  // Per cell, row-major (index j * nx + i for x cell i, y cell j): the fraction of its
  // (height, heading) samples at which a fix is possible, 0..1.
  std::vector<double> fraction;
  double possible_percent = 0;    // of all (cell, height, heading) samples: a fix possible, %
  double full_cells_percent = 0;  // cells where a fix is possible at every height and heading, %
  double any_cells_percent = 0;   // cells where a fix is possible at some height and heading, %

  Eigen::Vector2d cellCentre(int i, int j) const {
    return origin_m + cell_m * Eigen::Vector2d(static_cast<double>(i), static_cast<double>(j));
  }
  double at(int i, int j) const { return fraction[static_cast<std::size_t>(j * nx + i)]; }
};

// Throws std::invalid_argument naming every problem of `params` (validate) or the camera.
CoverageMap coverage(const vision::SiteMap& site, const vision::CameraModel& camera,
                     const CoverageParams& params);

// The top view as an 8-bit BGR image, world +y up: `px_per_cell` pixels a cell, coloured by its
// fraction from red (no fix at any sampled heading and height) through yellow to green (a fix at
// every one), each set's LEDs as white dots.
cv::Mat coverageImage(const CoverageMap& map, const vision::SiteMap& site, int px_per_cell = 8);

}  // namespace irpos::plan
