// ServicePublisher's body topics (issue #14) -> the test reader, with the types registered under
// the literal ROS 2 names: irpos/body every frame, irpos/odom and /tf for valid fixes only.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <mutex>
#include <thread>

#include "irpos/dds/publisher.hpp"
#include "irpos/testing/dds_reader.hpp"
#include "irpos/testing/sanitizers.hpp"

namespace irpos::dds {
namespace {

using namespace std::chrono_literals;
// Longest any wait may take: discovery and the first sample, well under 1 s on loopback, much
// more on a loaded machine under a sanitizer (kSlowdown).
constexpr auto kTimeout =
    std::chrono::duration_cast<std::chrono::milliseconds>(5s * irpos::testing::kSlowdown);

PublisherConfig loopbackConfig() {
  const pid_t pid = getpid();
  PublisherConfig c;
  c.participant.domain_id = 1 + static_cast<std::uint32_t>(pid) % 200;
  c.vehicle = "b" + std::to_string(pid);
  c.participant.udp_only = true;
  c.participant.interface_whitelist = {"127.0.0.1"};
  c.participant.initial_peers = {"127.0.0.1"};
  c.body.body_frame_id = "uav/base_link";
  c.body.tf = true;
  return c;
}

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

body::BodyEstimate estimate(vision::FixStatus status, std::uint64_t seq) {
  body::BodyEstimate e;
  e.status = status;
  e.frame_sequence = seq;
  e.pose.position_m = {4, 1, 1.5};
  e.velocity_mps = {0.5, 0, 0};
  e.velocity_valid = status == vision::FixStatus::Ok;
  e.quality = status == vision::FixStatus::Ok ? 90 : -1;
  e.reset_counter = 2;
  return e;
}

TEST(BodyLoopback, BodyEveryFrameOdomAndTfForValidFixes) {
  const PublisherConfig config = loopbackConfig();
  testing::Collector<irpos_msgs::msg::BodyState> bodies;
  testing::Collector<nav_msgs::msg::Odometry> odoms;
  testing::Collector<tf2_msgs::msg::TFMessage> tfs;
  testing::Reader reader(config.participant.domain_id);
  ServicePublisher pub(config);
  EXPECT_EQ(pub.topics().body, "rt/" + config.vehicle + "/irpos/body");
  reader.subscribeAs(new irpos_msgs::msg::BodyStatePubSubType(), std::string(kBodyStateTypeName),
                     pub.topics().body, &bodies);
  reader.subscribeAs(new nav_msgs::msg::OdometryPubSubType(), std::string(kOdometryTypeName),
                     pub.topics().odom, &odoms);
  reader.subscribeAs(new tf2_msgs::msg::TFMessagePubSubType(), std::string(kTfMessageTypeName),
                     std::string(kTfTopic), &tfs);
  ASSERT_TRUE(waitMatched(bodies, [&] { return pub.subscriptions().body; })) << "body";
  ASSERT_TRUE(waitMatched(odoms, [&] { return pub.subscriptions().odom; })) << "odom";
  ASSERT_TRUE(waitMatched(tfs, [&] { return pub.subscriptions().tf; })) << "tf";

  ASSERT_TRUE(pub.publishBody(estimate(vision::FixStatus::NoLeds, 1), 1'000'000'000));
  ASSERT_TRUE(pub.publishBody(estimate(vision::FixStatus::Ok, 2), 2'000'000'000));
  ASSERT_TRUE(bodies.waitFor([&] { return bodies.samples.size() >= 2; }, kTimeout));
  ASSERT_TRUE(odoms.waitFor([&] { return odoms.samples.size() >= 1; }, kTimeout));
  ASSERT_TRUE(tfs.waitFor([&] { return tfs.samples.size() >= 1; }, kTimeout));
  std::this_thread::sleep_for(200ms);  // an odom or tf wrongly sent for frame 1 arrives by now

  std::lock_guard lb(bodies.mutex);
  std::lock_guard lo(odoms.mutex);
  std::lock_guard lt(tfs.mutex);
  ASSERT_EQ(bodies.samples.size(), 2u);
  EXPECT_EQ(bodies.samples[0].frame_sequence(), 1u);
  EXPECT_EQ(bodies.samples[0].quality(), -1);
  EXPECT_EQ(bodies.samples[1].quality(), 90);
  EXPECT_EQ(bodies.samples[1].reset_counter(), 2);
  EXPECT_EQ(bodies.samples[1].child_frame_id(), "uav/base_link");
  EXPECT_EQ(bodies.samples[1].header().frame_id(), "world");
  ASSERT_EQ(odoms.samples.size(), 1u);
  EXPECT_EQ(odoms.samples[0].header().stamp().sec(), 2);
  EXPECT_EQ(odoms.samples[0].child_frame_id(), "uav/base_link");
  EXPECT_EQ(odoms.samples[0].twist().twist().linear().x(), 0.5);
  ASSERT_EQ(tfs.samples.size(), 1u);
  ASSERT_EQ(tfs.samples[0].transforms().size(), 1u);
  EXPECT_EQ(tfs.samples[0].transforms()[0].transform().translation().x(), 4.0);
  EXPECT_EQ(pub.subscriptions().px4, 0) << "px4 off by default";
}

}  // namespace
}  // namespace irpos::dds
