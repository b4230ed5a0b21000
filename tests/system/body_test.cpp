// irpos-service's body outputs (issue #14) seen from another process: with a non-trivial
// vehicle.body_from_camera, each irpos/body sample is the same frame's irpos/fix moved through
// the mounting (computed here by hand), and PX4's vehicle_visual_odometry is that body pose in
// NED (matched by timestamp_sample). UDPv4 on loopback only, a domain of its own.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "irpos/testing/child_process.hpp"
#include "irpos/testing/dds_reader.hpp"
#include "irpos/testing/temp_dir.hpp"
#include "irpos_msgs/msg/BodyStatePubSubTypes.h"
#include "irpos_msgs/msg/FixPubSubTypes.h"
#include "logged_service.hpp"
#include "px4_msgs/msg/VehicleOdometryPubSubTypes.h"

namespace irpos::testing {
namespace {

using namespace std::chrono_literals;

// Camera yawed 90 deg left (looking along body +y), 20 cm to the left of the body origin.
constexpr const char* kYaml =
    "vehicle:\n  body_frame_id: drone\n  body_from_camera: {rpy_deg: [0, 0, 90], offset_m: [0, "
    "0.2, 0]}\npx4: {enable: true, namespace: px4_7}\n";

TEST(BodySystem, BodyIsTheFixThroughTheMountingAndPx4HasItInNed) {
  TempDir dir;
  const std::uint32_t domain = testDomain();
  const std::string xml = writeFile(dir.path() / "loopback.xml", loopbackProfileXml());
  const std::string yaml = writeFile(dir.path() / "irpos.yaml", kYaml);
  Collector<irpos_msgs::msg::Fix> fixes;
  Collector<irpos_msgs::msg::BodyState> bodies;
  Collector<px4_msgs::msg::VehicleOdometry> px4;
  Reader reader(domain);
  reader.subscribe(new irpos_msgs::msg::FixPubSubType(), "rt/irpos/fix", &fixes);
  reader.subscribe(new irpos_msgs::msg::BodyStatePubSubType(), "rt/irpos/body", &bodies);
  reader.subscribe(new px4_msgs::msg::VehicleOdometryPubSubType(),
                   "rt/px4_7/fmu/in/vehicle_visual_odometry", &px4);
  const std::filesystem::path log = dir.path() / "service.log";
  ChildProcess service(std::vector<std::string>{
      "/bin/sh", "-c", "exec \"$0\" \"$@\" > '" + log.string() + "' 2>&1", IRPOS_SERVICE_EXE,
      "--config", yaml, "--source", "sim:figure_eight", "--domain-id", std::to_string(domain),
      "--xml-profiles", xml, "--no-dashboard"});
  ASSERT_TRUE(px4.waitFor([&] { return px4.samples.size() >= 60; }, 20s)) << "no PX4 samples:\n"
                                                                          << readLog(log);
  stopCleanly(service, log);

  std::lock_guard lf(fixes.mutex);
  std::lock_guard lb(bodies.mutex);
  std::lock_guard lp(px4.mutex);
  std::map<std::uint64_t, const irpos_msgs::msg::Fix*> fix_of;
  for (const auto& f : fixes.samples) fix_of[f.frame_sequence()] = &f;
  // body_from_camera by hand: the forward camera's axes (optical x = -y, y = -z, z = +x), then
  // yawed +90 about body z: optical z = +y, optical x = +x, optical y = -z.
  Eigen::Matrix3d r_bc;
  r_bc.col(0) = Eigen::Vector3d(1, 0, 0);
  r_bc.col(1) = Eigen::Vector3d(0, 0, -1);
  r_bc.col(2) = Eigen::Vector3d(0, 1, 0);
  const Eigen::Vector3d offset(0, 0.2, 0);
  std::map<std::uint64_t, Eigen::Vector3d> body_at_us;  // valid body positions by stamp
  std::size_t compared = 0;
  for (const auto& b : bodies.samples) {
    const auto it = fix_of.find(b.frame_sequence());
    if (it == fix_of.end()) continue;
    const irpos_msgs::msg::Fix& f = *it->second;
    EXPECT_EQ(b.status(), f.status());
    EXPECT_EQ(b.child_frame_id(), "drone");
    if (f.status() != irpos_msgs::msg::Fix_Constants::STATUS_OK) {
      EXPECT_EQ(b.quality(), -1);
      continue;
    }
    const Eigen::Quaterniond q_wc(f.orientation().w(), f.orientation().x(), f.orientation().y(),
                                  f.orientation().z());
    const Eigen::Matrix3d r_wb = q_wc.toRotationMatrix() * r_bc.transpose();
    const Eigen::Vector3d p_c(f.position().x(), f.position().y(), f.position().z());
    const Eigen::Vector3d p_b = p_c - r_wb * offset;
    const Eigen::Vector3d got(b.pose().pose().position().x(), b.pose().pose().position().y(),
                              b.pose().pose().position().z());
    EXPECT_LT((got - p_b).norm(), 1e-9) << "frame " << b.frame_sequence();
    const Eigen::Quaterniond q_wb(
        b.pose().pose().orientation().w(), b.pose().pose().orientation().x(),
        b.pose().pose().orientation().y(), b.pose().pose().orientation().z());
    EXPECT_LT(q_wb.angularDistance(Eigen::Quaterniond(r_wb)), 1e-9);
    EXPECT_GE(b.quality(), 0);
    const std::uint64_t us = static_cast<std::uint64_t>(b.header().stamp().sec()) * 1'000'000u +
                             b.header().stamp().nanosec() / 1000u;
    body_at_us[us] = got;
    ++compared;
  }
  EXPECT_GT(compared, 50u);
  std::size_t px4_compared = 0;
  for (const auto& m : px4.samples) {
    const auto it = body_at_us.find(m.timestamp_sample());
    if (it == body_at_us.end()) continue;
    const Eigen::Vector3d& enu = it->second;
    EXPECT_NEAR(m.position()[0], enu.y(), 1e-5);  // north
    EXPECT_NEAR(m.position()[1], enu.x(), 1e-5);  // east
    EXPECT_NEAR(m.position()[2], -enu.z(), 1e-5);
    EXPECT_EQ(m.pose_frame(), px4_msgs::msg::VehicleOdometry_Constants::POSE_FRAME_FRD);
    EXPECT_GE(m.timestamp(), m.timestamp_sample());
    ++px4_compared;
  }
  EXPECT_GT(px4_compared, 50u);
  std::printf("%zu body samples checked against their fixes, %zu PX4 samples against those\n",
              compared, px4_compared);
}

}  // namespace
}  // namespace irpos::testing
