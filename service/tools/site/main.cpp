// irpos-site: where over a flight area a fix is possible (issue #16's planning tool). Given a
// room and a site map, for a grid of positions at the flight heights and camera headings asked
// for, whether all three LEDs of some LED set are in the camera's image within --max-range-m;
// prints the percentages and writes the top view as a PNG (green: a fix at every sampled
// heading and height, red: at none). README, "Site map: planning coverage".
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <string>
#include <vector>

#include "irpos/app/site_map.hpp"
#include "irpos/common/exit_codes.hpp"
#include "irpos/plan/coverage.hpp"
#include "irpos/sim/scenario.hpp"

namespace {

using irpos::common::kExitBadConfig;

Eigen::Vector3d vec(const std::vector<double>& v) {
  return {v.at(0), v.at(1), v.at(2)};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "irpos-site: where over a flight area a fix is possible (all three LEDs of some "
      "set in the image within range), as a PNG top view and percentages"};
  std::string site_path, scenario, calibration, png;
  std::vector<double> room_min, room_max;
  irpos::plan::CoverageParams p;
  int px_per_cell = 8;
  bool json = false;
  app.add_option("--site", site_path, "site map YAML (README, 'Site map')");
  app.add_option("--scenario", scenario,
                 "instead of --site and the room: a simulator site scenario's map and flight "
                 "volume (hall, look_alike, handover)");
  app.add_option("--room-min", room_min, "room's lowest corner x y z, world frame, metres")
      ->expected(3);
  app.add_option("--room-max", room_max, "room's highest corner x y z, world frame, metres")
      ->expected(3);
  app.add_option("--cell-m", p.cell_m, "grid spacing in x and y, metres")->capture_default_str();
  app.add_option("--height-m", p.heights_m,
                 "camera heights (world z) sampled, metres (default: the room's middle)");
  app.add_option("--heading-min-deg", p.heading_min_deg,
                 "camera headings from (optical axis about world z, from +x towards +y)")
      ->capture_default_str();
  app.add_option("--heading-max-deg", p.heading_max_deg, "camera headings to, degrees")
      ->capture_default_str();
  app.add_option("--heading-step-deg", p.heading_step_deg, "heading step, degrees")
      ->capture_default_str();
  app.add_option("--pitch-deg", p.pitch_deg, "optical axis above the horizontal, degrees")
      ->capture_default_str();
  app.add_option("--max-range-m", p.max_range_m, "farthest an LED may be, metres")
      ->capture_default_str();
  app.add_option("--margin-px", p.margin_px, "LEDs at least this far inside the image, pixels")
      ->capture_default_str();
  app.add_option("--calibration", calibration,
                 "camera calibration file (default: the reference camera, 752x480, 95 deg)");
  app.add_option("--png", png, "write the top view here (PNG)");
  app.add_option("--px-per-cell", px_per_cell, "PNG pixels a cell")->capture_default_str();
  app.add_flag("--json", json, "print the figures as JSON");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadConfig;
  }

  irpos::vision::SiteMap site;
  std::vector<std::string> problems;
  if (!scenario.empty()) {
    const auto spec = irpos::sim::scenarioSite(scenario);
    if (!spec) {
      problems.push_back("--scenario: '" + scenario +
                         "' is no site scenario (hall, look_alike, "
                         "handover)");
    } else {
      site = spec->map;
      p.room_min_m = room_min.empty() ? spec->volume_min_m : vec(room_min);
      p.room_max_m = room_max.empty() ? spec->volume_max_m : vec(room_max);
    }
    if (!site_path.empty()) problems.push_back("--site: give either --site or --scenario");
  } else if (site_path.empty()) {
    problems.push_back("--site: missing (or --scenario)");
  } else {
    for (const std::string& s : irpos::app::loadSiteMap(site_path, site)) problems.push_back(s);
    if (room_min.empty()) problems.push_back("--room-min: missing (x y z, metres)");
    if (room_max.empty()) problems.push_back("--room-max: missing (x y z, metres)");
    if (!room_min.empty()) p.room_min_m = vec(room_min);
    if (!room_max.empty()) p.room_max_m = vec(room_max);
  }
  if (px_per_cell < 1 || px_per_cell > 256) {
    problems.push_back("--px-per-cell: " + std::to_string(px_per_cell) + " must be 1..256");
  }
  irpos::vision::CameraModel camera = irpos::vision::CameraModel::reference();
  if (!calibration.empty()) {
    try {
      camera = irpos::vision::loadCameraModel(calibration);
    } catch (const std::exception& e) {
      problems.push_back("--calibration: " + calibration + ": " + e.what());
    }
  }
  for (const std::string& s : irpos::plan::validate(p)) problems.push_back(s);
  if (!problems.empty()) {
    for (const std::string& s : problems) spdlog::error("{}", s);
    return kExitBadConfig;
  }

  const irpos::plan::CoverageMap map = irpos::plan::coverage(site, camera, p);
  if (!png.empty()) {
    const cv::Mat image = irpos::plan::coverageImage(map, site, px_per_cell);
    bool written = false;
    try {
      written = cv::imwrite(png, image);
    } catch (const cv::Exception& e) {
      spdlog::error("--png: {}: {}", png, e.what());
    }
    if (!written) {
      spdlog::error("--png: cannot write {}", png);
      return 1;
    }
  }
  if (json) {
    const nlohmann::json j{{"cells", {map.nx, map.ny}},
                           {"cell_m", map.cell_m},
                           {"heights_m", map.heights_m},
                           {"headings", map.headings_deg.size()},
                           {"sets", site.sets.size()},
                           {"possible_percent", map.possible_percent},
                           {"full_cells_percent", map.full_cells_percent},
                           {"any_cells_percent", map.any_cells_percent},
                           {"png", png}};
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf(
        "coverage: %d x %d cells of %.2f m, %zu heights, %zu headings, %zu LED sets\n"
        "  a fix possible at %.2f %% of positions x headings\n"
        "  cells with a fix at every heading and height: %.2f %%, at some: %.2f %%\n",
        map.nx, map.ny, map.cell_m, map.heights_m.size(), map.headings_deg.size(), site.sets.size(),
        map.possible_percent, map.full_cells_percent, map.any_cells_percent);
    if (!png.empty()) std::printf("  top view: %s\n", png.c_str());
  }
  return 0;
}
