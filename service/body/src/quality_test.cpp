#include "irpos/body/quality.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace irpos::body {
namespace {

Eigen::Matrix3d isotropic(double sigma_m) {
  return Eigen::Matrix3d::Identity() * sigma_m * sigma_m;
}

TEST(Quality, LogScaleBetweenFiveMillimetresAndHalfAMetre) {
  EXPECT_EQ(quality(isotropic(0.001), 0.2), 100);  // better than best: 100
  EXPECT_EQ(quality(isotropic(0.005), 0.2), 100);
  EXPECT_EQ(quality(isotropic(0.05), 0.2), 50);
  EXPECT_EQ(quality(isotropic(0.5), 0.2), 0);
  EXPECT_EQ(quality(isotropic(2.0), 0.2), 0);
  // Anisotropic: sigma is the RMS over the three axes.
  EXPECT_EQ(quality(Eigen::Vector3d(0.0025 * 3, 0, 0).asDiagonal(), 0.2), 50);
}

TEST(Quality, APoorResidualLowersIt) {
  EXPECT_EQ(quality(isotropic(0.005), 0.5), 100);
  EXPECT_EQ(quality(isotropic(0.005), 1.75), 50);
  EXPECT_EQ(quality(isotropic(0.005), 3.0), 0);
  EXPECT_EQ(quality(isotropic(0.05), 1.75), 25);
}

TEST(Quality, NonFiniteIsZero) {
  EXPECT_EQ(quality(isotropic(std::nan("")), 0.1), 0);
  EXPECT_EQ(quality(isotropic(0.01), std::nan("")), 0);
  EXPECT_EQ(kInvalidQuality, -1);
}

}  // namespace
}  // namespace irpos::body
