// irpos-service in its own process -> a Fast DDS reader here, over UDPv4 on loopback: every frame
// gets a fix, fixes match the simulator's ground truth, poses repeat the valid fixes, and the
// type names are the ROS 2 ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <thread>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "irpos/sim/scenario.hpp"
#include "irpos/testing/child_process.hpp"
#include "irpos/testing/dds_reader.hpp"
#include "irpos/testing/temp_dir.hpp"
#include "irpos_msgs/msg/FixPubSubTypes.h"
#include "irpos_msgs/msg/SiteMapPubSubTypes.h"

namespace irpos::testing {
namespace {

using namespace std::chrono_literals;
using FixMsg = irpos_msgs::msg::Fix;
using PoseMsg = geometry_msgs::msg::PoseStamped;

// What one run of the service on a sim scenario delivered to the reader.
struct ServiceRun {
  std::vector<FixMsg> fixes;
  std::vector<PoseMsg> poses;
  std::map<std::string, std::string> types;  // topic -> type name of the discovered writers
  std::optional<int> exit_status;            // after SIGINT
};

// Starts irpos-service on `scenario`, collects fix and pose for `duration` after both readers
// matched, then stops it with SIGINT (the child guard kills it on any early return).
ServiceRun runService(const std::string& scenario, std::chrono::milliseconds duration) {
  ServiceRun run;
  TempDir dir;
  const std::string xml = writeFile(dir.path() / "loopback.xml", loopbackProfileXml());
  const std::uint32_t domain = testDomain();
  Collector<FixMsg> fixes;
  Collector<PoseMsg> poses;
  Reader reader(domain);
  reader.subscribe(new irpos_msgs::msg::FixPubSubType(), "rt/irpos/fix", &fixes);
  reader.subscribe(new geometry_msgs::msg::PoseStampedPubSubType(), "rt/irpos/pose", &poses);
  ChildProcess service({IRPOS_SERVICE_EXE, "--source", "sim:" + scenario, "--domain-id",
                        std::to_string(domain), "--xml-profiles", xml, "--log-level", "warn",
                        "--no-dashboard"});
  const bool matched = fixes.waitFor([&] { return fixes.matched > 0; }, 10s) &&
                       poses.waitFor([&] { return poses.matched > 0; }, 5s);
  EXPECT_TRUE(matched) << "irpos-service never matched the readers";
  if (!matched) return run;
  std::this_thread::sleep_for(duration);
  service.kill(SIGINT);
  run.exit_status = service.waitExit(5s);
  std::scoped_lock lock(fixes.mutex, poses.mutex);
  run.fixes = fixes.samples;
  run.poses = poses.samples;
  run.types = reader.discovery.types();
  return run;
}

void expectCleanExit(const ServiceRun& run) {
  ASSERT_TRUE(run.exit_status.has_value()) << "irpos-service did not stop within 5 s of SIGINT";
  EXPECT_TRUE(WIFEXITED(*run.exit_status) && WEXITSTATUS(*run.exit_status) == 0)
      << "wait status " << *run.exit_status;
}

// Checks every pose against the fix of the same stamp; returns how many matched a valid fix.
std::size_t expectPosesRepeatValidFixes(const ServiceRun& run) {
  std::map<std::int64_t, const FixMsg*> by_stamp;
  for (const auto& f : run.fixes) by_stamp[stampNs(f.header().stamp())] = &f;
  const std::int64_t first = stampNs(run.fixes.front().header().stamp());
  const std::int64_t last = stampNs(run.fixes.back().header().stamp());
  std::size_t matched = 0;
  for (const auto& p : run.poses) {
    const std::int64_t stamp = stampNs(p.header().stamp());
    if (stamp < first || stamp > last) continue;  // outside what the fix reader saw
    const auto it = by_stamp.find(stamp);
    if (it == by_stamp.end()) {
      ADD_FAILURE() << "pose stamped " << stamp << " has no fix";
      continue;
    }
    const FixMsg& f = *it->second;
    EXPECT_EQ(f.status(), irpos_msgs::msg::Fix_Constants::STATUS_OK)
        << "pose published for frame " << f.frame_sequence() << " without a fix";
    EXPECT_EQ(p.pose().position(), f.position()) << "frame " << f.frame_sequence();
    EXPECT_EQ(p.pose().orientation(), f.orientation()) << "frame " << f.frame_sequence();
    ++matched;
  }
  return matched;
}

TEST(CrossProcess, FigureEightEveryFrameMatchesGroundTruth) {
  const ServiceRun run = runService("figure_eight", 3s);
  expectCleanExit(run);
  ASSERT_GE(run.fixes.size(), 100u) << "too few fixes in 3 s at 60 fps";

  // (a) No frame lost between the first and the last fix received.
  std::set<std::uint64_t> seqs;
  for (const auto& f : run.fixes) seqs.insert(f.frame_sequence());
  const double span = static_cast<double>(*seqs.rbegin() - *seqs.begin() + 1);
  const double received = static_cast<double>(seqs.size()) / span;
  std::printf("fixes: %zu over frames %llu..%llu, %.2f %% of the sequence received\n",
              run.fixes.size(), static_cast<unsigned long long>(*seqs.begin()),
              static_cast<unsigned long long>(*seqs.rbegin()), 100 * received);
  EXPECT_GE(received, 0.99);
  EXPECT_EQ(seqs.size(), run.fixes.size()) << "a frame sequence number came twice";

  // (b) Positions against ground truth: the frame counter indexes the looping scenario.
  const auto scenario = sim::makeScenario("figure_eight");
  std::size_t valid = 0;
  double worst = 0;  // largest error as a fraction of range
  for (const auto& f : run.fixes) {
    if (f.status() != irpos_msgs::msg::Fix_Constants::STATUS_OK) continue;
    ++valid;
    const auto truth = scenario->truth(f.frame_sequence() % scenario->frameCount());
    const Eigen::Vector3d got(f.position().x(), f.position().y(), f.position().z());
    const double rel = (got - truth.world_from_camera.translation).norm() / truth.range_m;
    worst = std::max(worst, rel);
    EXPECT_LT(rel, 0.01) << "frame " << f.frame_sequence() << ": error " << 100 * rel
                         << " % of range";
  }
  std::printf("valid fixes: %zu of %zu, worst position error %.3f %% of range\n", valid,
              run.fixes.size(), 100 * worst);
  EXPECT_GE(valid, run.fixes.size() * 9 / 10) << "figure_eight should give a fix nearly always";

  // (c) The poses are the valid fixes again.
  const std::size_t poses = expectPosesRepeatValidFixes(run);
  std::printf("poses: %zu received, %zu matched to fixes\n", run.poses.size(), poses);
  EXPECT_GE(poses, valid * 9 / 10);

  // (d) ROS 2 type names on the wire.
  EXPECT_EQ(run.types.count("rt/irpos/fix") ? run.types.at("rt/irpos/fix") : "",
            "irpos_msgs::msg::dds_::Fix_");
  EXPECT_EQ(run.types.count("rt/irpos/pose") ? run.types.at("rt/irpos/pose") : "",
            "geometry_msgs::msg::dds_::PoseStamped_");
  EXPECT_EQ(run.types.count("rt/irpos/pose_cov") ? run.types.at("rt/irpos/pose_cov") : "",
            "geometry_msgs::msg::dds_::PoseWithCovarianceStamped_");
  EXPECT_EQ(run.types.count("rt/irpos/status") ? run.types.at("rt/irpos/status") : "",
            "irpos_msgs::msg::dds_::Status_");
}

// An LED hidden for a third of each 3 s cycle: those frames get a Fix with a non-OK status and
// no pose.
TEST(CrossProcess, OcclusionNoFixFramesGetFixButNoPose) {
  const ServiceRun run = runService("occlusion", 3500ms);
  expectCleanExit(run);
  ASSERT_GE(run.fixes.size(), 100u);
  std::size_t no_fix = 0;
  for (const auto& f : run.fixes) {
    if (f.status() != irpos_msgs::msg::Fix_Constants::STATUS_OK) ++no_fix;
  }
  std::printf("occlusion: %zu fixes, %zu without a fix, %zu poses\n", run.fixes.size(), no_fix,
              run.poses.size());
  EXPECT_GT(no_fix, 0u) << "no frame without a fix in a whole occlusion cycle";
  EXPECT_LE(run.poses.size(), run.fixes.size() - no_fix + 20)  // + the poses before the fixes
      << "more poses than valid fixes";
  expectPosesRepeatValidFixes(run);  // fails for any pose of a non-OK fix
}

// irpos-service with --site writes the map once at start on the latched rt/irpos/site: a reader
// that joins while the service is already giving fixes (transient-local, as a ground station
// started later would ask) gets every set of the file.
TEST(CrossProcess, SiteMapReachesAReaderJoiningWhileTheServiceRuns) {
  TempDir dir;
  const std::string xml = writeFile(dir.path() / "loopback.xml", loopbackProfileXml());
  const std::string site = writeFile(dir.path() / "site.yaml",
                                     "sets:\n"
                                     "  - id: 1\n"
                                     "    translation_m: [0.3, 7.5, 0.5]\n"
                                     "  - id: 2\n"
                                     "    translation_m: [15, 14.7, 2.6]\n"
                                     "    yaw_deg: -90\n"
                                     "    leds:\n"
                                     "      right_m: [0, -0.6, 0]\n"
                                     "      front_m: [0.4, 0, 0.3]\n"
                                     "      left_m: [0, 0.6, 0]\n");
  const std::uint32_t domain = testDomain();
  Collector<FixMsg> fixes;
  Reader reader(domain);
  reader.subscribe(new irpos_msgs::msg::FixPubSubType(), "rt/irpos/fix", &fixes);
  ChildProcess service({IRPOS_SERVICE_EXE, "--source", "sim:figure_eight", "--domain-id",
                        std::to_string(domain), "--xml-profiles", xml, "--log-level", "warn",
                        "--no-dashboard", "--site", site});
  ASSERT_TRUE(fixes.waitFor([&] { return fixes.samples.size() >= 10; }, 15s))
      << "irpos-service gave no fixes";

  Collector<irpos_msgs::msg::SiteMap> sites;
  Reader late(domain);
  fdds::DataReaderQos qos = Reader::rosQos();
  qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  late.subscribe(new irpos_msgs::msg::SiteMapPubSubType(), "rt/irpos/site", &sites, qos);
  ASSERT_TRUE(sites.waitFor([&] { return !sites.samples.empty(); }, 10s))
      << "a reader joining late got no site map";
  service.kill(SIGINT);
  EXPECT_TRUE(service.waitExit(5s).has_value());
  std::lock_guard lock(sites.mutex);
  const irpos_msgs::msg::SiteMap& m = sites.samples.front();
  EXPECT_EQ(m.header().frame_id(), "irpos_tripod");
  ASSERT_EQ(m.sets().size(), 2u);
  EXPECT_EQ(m.sets()[0].id(), 1);
  EXPECT_EQ(m.sets()[1].id(), 2);
  EXPECT_NEAR(m.sets()[1].leds_world()[1].x(), 15.0, 1e-9);  // the mast's front LED
  EXPECT_NEAR(m.sets()[1].leds_world()[1].y(), 14.3, 1e-9);
  EXPECT_NEAR(m.sets()[1].leds_world()[1].z(), 2.9, 1e-9);
  EXPECT_EQ(late.discovery.types()["rt/irpos/site"], "irpos_msgs::msg::dds_::SiteMap_");
}

}  // namespace
}  // namespace irpos::testing
