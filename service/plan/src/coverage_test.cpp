#include "irpos/plan/coverage.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace irpos::plan {
namespace {

// The default tripod at the origin, front arm along +x (into the room), LEDs at height 0.
vision::SiteMap tripodAtTheWall() {
  vision::SiteMap site;
  site.sets.resize(1);
  site.sets[0].id = 1;
  return site;
}

// A corridor one cell wide along x from 2 m to 30 m, at the LEDs' height.
CoverageParams corridor(double heading_min_deg, double heading_max_deg, double step_deg = 5) {
  CoverageParams p;
  p.room_min_m = {2, -0.25, 0};
  p.room_max_m = {30, 0.25, 0};
  p.cell_m = 0.5;
  p.heading_min_deg = heading_min_deg;
  p.heading_max_deg = heading_max_deg;
  p.heading_step_deg = step_deg;
  return p;
}

// A camera without distortion: the image edge is where the pinhole puts it.
vision::CameraModel pinhole() {
  vision::CameraModel c = vision::CameraModel::reference();
  c.distortion.clear();
  return c;
}

TEST(Coverage, CameraOrientationLooksAlongTheHeading) {
  const Eigen::Quaterniond q = cameraOrientation(90, 0);  // towards +y
  EXPECT_TRUE((q * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE((q * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitX(), 1e-12));   // right
  EXPECT_TRUE((q * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));  // down
  const Eigen::Vector3d up30 = cameraOrientation(0, 30) * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(up30.z(), 0.5, 1e-12);
}

// Facing the set, the corridor is covered exactly where the farthest LED (a side LED, 0.5 m off
// the axis) is within 15 m: x <= sqrt(15^2 - 0.5^2) = 14.9917 m, the cells at 2.25 .. 14.75 m.
TEST(Coverage, FacingOneSetAtTheWallCoversUpTo15Metres) {
  const CoverageMap m =
      coverage(tripodAtTheWall(), vision::CameraModel::reference(), corridor(180, 180));
  ASSERT_EQ(m.nx, 56);
  ASSERT_EQ(m.ny, 1);
  ASSERT_EQ(m.headings_deg.size(), 1u);
  EXPECT_DOUBLE_EQ(m.cellCentre(0, 0).x(), 2.25);
  for (int i = 0; i < m.nx; ++i) {
    const double x = m.cellCentre(i, 0).x();
    EXPECT_EQ(m.at(i, 0), x <= 14.99 ? 1.0 : 0.0) << "x = " << x;
  }
  EXPECT_NEAR(m.possible_percent, 100.0 * 26 / 56, 1e-9);
  EXPECT_NEAR(m.full_cells_percent, 100.0 * 26 / 56, 1e-9);
  EXPECT_NEAR(m.any_cells_percent, 100.0 * 26 / 56, 1e-9);
  // A shorter range moves the edge: 10 m covers x <= sqrt(100 - 0.25) = 9.987, cells to 9.75.
  CoverageParams shorter = corridor(180, 180);
  shorter.max_range_m = 10;
  EXPECT_NEAR(
      coverage(tripodAtTheWall(), vision::CameraModel::reference(), shorter).possible_percent,
      100.0 * 16 / 56, 1e-9);
}

TEST(Coverage, TurnedAwayFromTheSetNothingIsCovered) {
  const CoverageMap m =
      coverage(tripodAtTheWall(), vision::CameraModel::reference(), corridor(0, 0));
  EXPECT_EQ(m.possible_percent, 0.0);
  EXPECT_EQ(m.any_cells_percent, 0.0);
}

// A whole turn in 90° steps samples -180, -90, 0, 90 (180 is -180 again): only the heading
// towards the wall sees the set (the others are 90° or more off it, the camera's widest ray is
// 58°), so a covered cell has a quarter of its headings and none has all.
TEST(Coverage, AWholeTurnCountsEachHeadingOnce) {
  const CoverageMap m =
      coverage(tripodAtTheWall(), vision::CameraModel::reference(), corridor(-180, 180, 90));
  ASSERT_EQ(m.headings_deg, (std::vector<double>{-180, -90, 0, 90}));
  EXPECT_EQ(m.at(0, 0), 0.25);
  EXPECT_NEAR(m.possible_percent, 100.0 * 26 / 56 / 4, 1e-9);
  EXPECT_EQ(m.full_cells_percent, 0.0);
  EXPECT_NEAR(m.any_cells_percent, 100.0 * 26 / 56, 1e-9);
  // Part of a turn keeps both ends.
  EXPECT_EQ(coverage(tripodAtTheWall(), vision::CameraModel::reference(), corridor(0, 90, 45))
                .headings_deg,
            (std::vector<double>{0, 45, 90}));
}

// Camera at the origin looking along +x; a tripod turned to face it at x = 10, moved sideways by
// y. World +y is image left: an LED at (x, Y) projects to u = cx - fx Y / x (pinhole). At y =
// 10.3 the LEDs are at (10, 10.8), (9.5, 10.3) and (10, 9.8): u = 2.9, 1.45 and 20.0 px, all in
// the image (but not 3 px inside it); at y = 10.5 the first is at u = 375.5 - 345 * 1.1 = -4 px.
TEST(Coverage, SetInViewEndsAtTheImageBorder) {
  vision::LedSet set;
  set.world_from_set.rotation = Eigen::Quaterniond(0, 0, 0, 1);  // yaw 180: facing -x
  const vision::Pose camera{cameraOrientation(0, 0), Eigen::Vector3d::Zero()};
  set.world_from_set.translation = {10, 10.3, 0};
  EXPECT_TRUE(setInView(set, pinhole(), camera, 15, 0));
  EXPECT_FALSE(setInView(set, pinhole(), camera, 15, 3)) << "1.45 px is inside a 3 px margin";
  set.world_from_set.translation = {10, 10.5, 0};
  EXPECT_FALSE(setInView(set, pinhole(), camera, 15, 0));
  // Range: the side LEDs of a set straight ahead at x are sqrt(x^2 + 0.25) away.
  set.world_from_set.translation = {14.99, 0, 0};
  EXPECT_TRUE(setInView(set, pinhole(), camera, 15, 0));
  set.world_from_set.translation = {15.0, 0, 0};
  EXPECT_FALSE(setInView(set, pinhole(), camera, 15, 0));
  // Behind the camera: never, whatever the projection would say.
  set.world_from_set.translation = {-5, 0, 0};
  EXPECT_FALSE(setInView(set, pinhole(), camera, 15, 0));
}

// Two sets at both ends (x = 0 and 32 m), each facing into the corridor, and the camera looking
// either way (two headings): each cell within 15 m of one set has a fix at one of its two
// headings; the cells 15-17 m from the near end are out of reach of both.
TEST(Coverage, TwoSetsAtBothEndsLeaveOnlyTheMiddleUncovered) {
  vision::SiteMap site = tripodAtTheWall();
  vision::LedSet far;
  far.id = 2;
  far.world_from_set.rotation = Eigen::Quaterniond(0, 0, 0, 1);  // facing -x
  far.world_from_set.translation = {32, 0, 0};
  site.sets.push_back(far);
  const CoverageMap m = coverage(site, vision::CameraModel::reference(), corridor(0, 180, 180));
  ASSERT_EQ(m.headings_deg.size(), 2u);
  // Set 1 seen (heading 180) for x <= 14.99, set 2 (heading 0) for 32 - x <= 14.99: x >= 17.01.
  for (int i = 0; i < m.nx; ++i) {
    const double x = m.cellCentre(i, 0).x();
    const double want = (x <= 14.99 ? 0.5 : 0.0) + (x >= 17.01 ? 0.5 : 0.0);
    EXPECT_EQ(m.at(i, 0), want) << "x = " << x;
  }
}

TEST(Coverage, BadParametersAreNamed) {
  CoverageParams p;
  p.cell_m = 0;
  p.room_max_m.x() = -1;
  p.heading_step_deg = -5;
  p.pitch_deg = 90;
  p.max_range_m = NAN;
  const std::vector<std::string> e = validate(p);
  const auto has = [&](const std::string& key) {
    for (const std::string& s : e) {
      if (s.rfind(key, 0) == 0) return true;
    }
    return false;
  };
  EXPECT_TRUE(has("cell_m:"));
  EXPECT_TRUE(has("room.x:"));
  EXPECT_TRUE(has("heading_step_deg:"));
  EXPECT_TRUE(has("pitch_deg:"));
  EXPECT_TRUE(has("max_range_m:"));
  EXPECT_THROW(coverage(tripodAtTheWall(), vision::CameraModel::reference(), p),
               std::invalid_argument);
  CoverageParams huge;
  huge.cell_m = 0.001;  // 10^8 cells in the 10 x 10 m default room, 72 headings each
  ASSERT_EQ(validate(huge).size(), 1u);
  EXPECT_NE(validate(huge)[0].find("samples"), std::string::npos) << validate(huge)[0];
  EXPECT_TRUE(validate(CoverageParams{}).empty());
}

// The top view: one block per cell, green where every sample has a fix, red where none has,
// the LEDs white; world +y is up.
TEST(Coverage, ImageColoursEachCellByItsFraction) {
  const CoverageMap m =
      coverage(tripodAtTheWall(), vision::CameraModel::reference(), corridor(180, 180));
  const cv::Mat image = coverageImage(m, tripodAtTheWall(), 4);
  ASSERT_EQ(image.cols, 56 * 4);
  ASSERT_EQ(image.rows, 4);
  EXPECT_EQ(image.at<cv::Vec3b>(2, 2), cv::Vec3b(0, 255, 0));           // x = 2.25: covered
  EXPECT_EQ(image.at<cv::Vec3b>(2, 55 * 4 + 2), cv::Vec3b(0, 0, 255));  // x = 29.75: not
  CoverageMap half = m;
  half.fraction.assign(half.fraction.size(), 0.5);
  EXPECT_EQ(coverageImage(half, {}, 4).at<cv::Vec3b>(1, 1), cv::Vec3b(0, 255, 255));  // yellow
  vision::SiteMap inside = tripodAtTheWall();
  inside.sets[0].world_from_set.translation = {10, 0, 0};
  const cv::Mat marked = coverageImage(m, inside, 4);
  // The front LED at (10.5, 0): column (10.5 - 2) * 8 px/m = 68, row 3 - (0 + 0.25) * 8 = 1.
  EXPECT_EQ(marked.at<cv::Vec3b>(1, 68), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(image.at<cv::Vec3b>(1, 68), cv::Vec3b(0, 255, 0)) << "no LED there in the first map";
}

}  // namespace
}  // namespace irpos::plan
