// ServicePublisher -> the test reader (tests/support: a second participant, UDPv4 on 127.0.0.1
// only, unicast discovery to 127.0.0.1: lo has no multicast here), with the types registered under
// the literal ROS 2 names a third-party program uses.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "geometry_msgs/msg/PoseWithCovarianceStampedPubSubTypes.h"
#include "irpos/dds/publisher.hpp"
#include "irpos/dds/qos.hpp"
#include "irpos/testing/dds_reader.hpp"
#include "irpos/testing/sanitizers.hpp"
#include "irpos_msgs/msg/FixPubSubTypes.h"
#include "irpos_msgs/msg/SiteMapPubSubTypes.h"
#include "irpos_msgs/msg/StatusPubSubTypes.h"

namespace irpos::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using namespace std::chrono_literals;
// Longest any wait may take: discovery and the first sample, well under 1 s on loopback, much
// more on a loaded machine under a sanitizer (kSlowdown).
constexpr auto kTimeout =
    std::chrono::duration_cast<std::chrono::milliseconds>(5s * irpos::testing::kSlowdown);

// A domain and vehicle name of this process alone, so parallel ctest runs never cross-talk
// (computed once: a forked child keeps its parent's).
const pid_t kTestPid = getpid();
std::uint32_t testDomain() {
  return 1 + static_cast<std::uint32_t>(kTestPid) % 200;
}
std::string testVehicle() {
  return "t" + std::to_string(kTestPid);
}

PublisherConfig loopbackConfig() {
  PublisherConfig c;
  c.participant.domain_id = testDomain();
  c.vehicle = testVehicle();
  c.participant.udp_only = true;
  // On 127.0.0.1 like the test reader: a participant on every interface announces only the LAN
  // address, which a reader restricted to lo cannot send to.
  c.participant.interface_whitelist = {"127.0.0.1"};
  c.participant.initial_peers = {"127.0.0.1"};
  return c;
}

vision::Fix validFix(std::uint64_t seq) {
  vision::Fix f;
  f.status = vision::FixStatus::Ok;
  f.sequence = seq;
  f.stamp_ns = static_cast<std::int64_t>(seq) * 16'666'667;
  f.position_m = {3.0, 0.5, -0.25};
  f.orientation = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  f.position_cov_m2 = Eigen::Matrix3d::Identity() * 1e-4;
  return f;
}

// Waits until both sides know each other: volatile samples written before the writer has
// matched the reader are never sent, and the reader matching first says nothing about that.
template <class Msg>
bool waitMatched(testing::Collector<Msg>& c, const std::function<int()>& writer_matched) {
  if (!c.waitFor([&] { return c.matched >= 1; }, kTimeout)) return false;
  const auto until = std::chrono::steady_clock::now() + kTimeout;
  while (writer_matched() < 1) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

TEST(Loopback, PoseOnlyForValidFixesFixAlwaysAndStatus) {
  testing::Collector<geometry_msgs::msg::PoseStamped> poses;
  testing::Collector<geometry_msgs::msg::PoseWithCovarianceStamped> pose_covs;
  testing::Collector<irpos_msgs::msg::Fix> fixes;
  testing::Collector<irpos_msgs::msg::Status> statuses;
  testing::Reader reader(testDomain());
  ServicePublisher pub(loopbackConfig());
  ASSERT_EQ(pub.topics().pose, "rt/" + testVehicle() + "/irpos/pose");
  reader.subscribeAs(new geometry_msgs::msg::PoseStampedPubSubType(),
                     "geometry_msgs::msg::dds_::PoseStamped_", pub.topics().pose, &poses);
  reader.subscribeAs(new geometry_msgs::msg::PoseWithCovarianceStampedPubSubType(),
                     "geometry_msgs::msg::dds_::PoseWithCovarianceStamped_", pub.topics().pose_cov,
                     &pose_covs);
  reader.subscribeAs(new irpos_msgs::msg::FixPubSubType(), "irpos_msgs::msg::dds_::Fix_",
                     pub.topics().fix, &fixes);
  reader.subscribeAs(new irpos_msgs::msg::StatusPubSubType(), "irpos_msgs::msg::dds_::Status_",
                     pub.topics().status, &statuses);
  ASSERT_TRUE(waitMatched(poses, [&] { return pub.subscriptions().pose; })) << "pose";
  ASSERT_TRUE(waitMatched(pose_covs, [&] { return pub.subscriptions().pose_cov; })) << "pose_cov";
  ASSERT_TRUE(waitMatched(fixes, [&] { return pub.subscriptions().fix; })) << "fix";
  ASSERT_TRUE(waitMatched(statuses, [&] { return pub.subscriptions().status; })) << "status";

  vision::Fix bad;
  bad.status = vision::FixStatus::NoTriplet;
  bad.sequence = 1;
  bad.detail = "no triple";
  ASSERT_TRUE(pub.publish(bad, 1'000'000'000));
  ASSERT_TRUE(pub.publish(validFix(2), 2'500'000'000));
  ServiceStatus st;
  st.camera_state = "streaming";
  st.frames_dropped = 4;
  st.version = "0.1.0";
  ASSERT_TRUE(pub.publishStatus(st));

  ASSERT_TRUE(fixes.waitFor([&] { return fixes.samples.size() >= 2; }, kTimeout))
      << "fixes missing";
  ASSERT_TRUE(poses.waitFor([&] { return poses.samples.size() >= 1; }, kTimeout)) << "pose missing";
  ASSERT_TRUE(pose_covs.waitFor([&] { return pose_covs.samples.size() >= 1; }, kTimeout))
      << "pose_cov";
  ASSERT_TRUE(statuses.waitFor([&] { return statuses.samples.size() >= 1; }, kTimeout)) << "status";
  std::this_thread::sleep_for(200ms);  // a wrongly published pose for `bad` would arrive by now

  std::lock_guard lock_f(fixes.mutex);
  std::lock_guard lock_p(poses.mutex);
  std::lock_guard lock_c(pose_covs.mutex);
  std::lock_guard lock_s(statuses.mutex);
  ASSERT_EQ(fixes.samples.size(), 2u);
  EXPECT_EQ(fixes.samples[0].frame_sequence(), 1u);
  EXPECT_EQ(fixes.samples[0].status(), irpos_msgs::msg::Fix_Constants::STATUS_NO_TRIPLET);
  EXPECT_EQ(fixes.samples[0].detail(), "no triple");
  EXPECT_EQ(fixes.samples[1].status(), irpos_msgs::msg::Fix_Constants::STATUS_OK);
  EXPECT_EQ(fixes.samples[1].source_stamp_ns(), 2 * 16'666'667);
  EXPECT_EQ(fixes.samples[1].position_covariance()[4], 1e-4);
  ASSERT_EQ(poses.samples.size(), 1u);
  const auto& p = poses.samples[0];
  EXPECT_EQ(p.header().frame_id(), "world");
  EXPECT_EQ(p.header().stamp().sec(), 2);
  EXPECT_EQ(p.header().stamp().nanosec(), 500'000'000u);
  EXPECT_EQ(p.pose().position().x(), 3.0);
  EXPECT_EQ(p.pose().position().z(), -0.25);
  EXPECT_EQ(p.pose().orientation().w(), 0.5);
  EXPECT_EQ(p.pose().orientation().y(), -0.5);
  ASSERT_EQ(pose_covs.samples.size(), 1u);
  EXPECT_EQ(pose_covs.samples[0].pose().pose(), p.pose());
  EXPECT_EQ(pose_covs.samples[0].pose().covariance()[7], 1e-4);
  EXPECT_EQ(pose_covs.samples[0].pose().covariance()[35], kUnknownOrientationVariance);
  ASSERT_EQ(statuses.samples.size(), 1u);
  EXPECT_EQ(statuses.samples[0].camera_state(), "streaming");
  EXPECT_EQ(statuses.samples[0].frames_dropped(), 4u);
  EXPECT_EQ(statuses.samples[0].version(), "0.1.0");
  EXPECT_GT(statuses.samples[0].header().stamp().sec(), 1'700'000'000);  // stamped with now
}

// A type registered under another name must not match: the type name is part of the contract.
// irpos/site is latched: a reader made after the map was written (transient-local, as a late
// ROS 2 node or rviz would ask) still gets it, once; a volatile reader matches too.
TEST(Loopback, SiteMapReachesAReaderThatJoinsLater) {
  ServicePublisher pub(loopbackConfig());
  ASSERT_EQ(pub.topics().site, "rt/" + testVehicle() + "/irpos/site");
  vision::SiteMap site;
  site.sets.resize(2);
  site.sets[0].id = 3;
  site.sets[1].id = 7;
  site.sets[1].world_from_set.translation = {12, 4, 1.5};
  ASSERT_TRUE(pub.publishSite(site));
  std::this_thread::sleep_for(300ms);  // the writer has no reader when the map goes out

  testing::Collector<irpos_msgs::msg::SiteMap> late;
  testing::Reader reader(testDomain());
  fdds::DataReaderQos qos = testing::Reader::rosQos();
  qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  reader.subscribeAs(new irpos_msgs::msg::SiteMapPubSubType(), "irpos_msgs::msg::dds_::SiteMap_",
                     pub.topics().site, &late, qos);
  ASSERT_TRUE(late.waitFor([&] { return !late.samples.empty(); }, kTimeout))
      << "a late reader got no site map";
  std::this_thread::sleep_for(200ms);  // a second copy would arrive by now
  std::lock_guard lock(late.mutex);
  ASSERT_EQ(late.samples.size(), 1u);
  const irpos_msgs::msg::SiteMap& m = late.samples[0];
  EXPECT_EQ(m.header().frame_id(), "world");
  ASSERT_EQ(m.sets().size(), 2u);
  EXPECT_EQ(m.sets()[0].id(), 3);
  EXPECT_EQ(m.sets()[1].id(), 7);
  EXPECT_EQ(m.sets()[1].pose().position().x(), 12.0);
  EXPECT_EQ(m.sets()[1].leds_world()[1].x(), 12.5);  // the front LED, 0.5 m along x
  EXPECT_EQ(pub.subscriptions().site, 1);
}

TEST(Loopback, WrongTypeNameDoesNotMatch) {
  testing::Collector<geometry_msgs::msg::PoseStamped> poses;
  testing::Reader reader(testDomain());
  ServicePublisher pub(loopbackConfig());
  reader.subscribeAs(new geometry_msgs::msg::PoseStampedPubSubType(),
                     "geometry_msgs::msg::PoseStamped", pub.topics().pose, &poses);
  std::this_thread::sleep_for(1500ms);  // discovery on loopback takes well under this
  std::lock_guard lock(poses.mutex);
  EXPECT_EQ(poses.matched, 0);
}

// The fix writer's 100 ms automatic liveliness lease: a reader learns within about a lease that
// a killed publisher (no goodbye on the wire) is gone.
TEST(Loopback, LivelinessLostSoonAfterPublisherIsKilled) {
  const pid_t child = fork();  // before any DDS entity exists in this process
  ASSERT_GE(child, 0);
  if (child == 0) {
    ServicePublisher pub(loopbackConfig());
    for (std::uint64_t i = 0; i < 50 * 30; ++i) {  // 30 s at most, killed long before
      pub.publish(validFix(i));
      std::this_thread::sleep_for(20ms);
    }
    _exit(0);
  }
  testing::Collector<irpos_msgs::msg::Fix> fixes;
  {
    testing::Reader reader(testDomain());
    fdds::DataReaderQos q = testing::Reader::rosQos();
    q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = irpos::dds::qosDuration(0.1);
    reader.subscribeAs(new irpos_msgs::msg::FixPubSubType(), "irpos_msgs::msg::dds_::Fix_",
                       topicNames("irpos", testVehicle()).fix, &fixes, q);
    const bool alive =
        fixes.waitFor([&] { return fixes.alive >= 1 && !fixes.samples.empty(); }, kTimeout);
    kill(child, SIGKILL);
    const auto killed = std::chrono::steady_clock::now();
    waitpid(child, nullptr, 0);
    ASSERT_TRUE(alive) << "publisher never became alive";
    ASSERT_TRUE(fixes.waitFor([&] { return fixes.liveliness_lost_at.has_value(); }, kTimeout))
        << "liveliness kept";
    std::lock_guard lock(fixes.mutex);
    const auto after = std::chrono::duration<double>(*fixes.liveliness_lost_at - killed).count();
    std::printf("liveliness lost %.3f s after the kill\n", after);
    EXPECT_LT(after, 0.5);
  }
}

}  // namespace
}  // namespace irpos::dds
