// The fix topic's QoS seen from another process: a killed irpos-service (no goodbye on the wire)
// is noticed through liveliness or the deadline, and a late joiner gets fresh samples only.
#include "irpos/dds/qos.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <thread>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "irpos/testing/child_process.hpp"
#include "irpos/testing/dds_reader.hpp"
#include "irpos/testing/temp_dir.hpp"
#include "irpos_msgs/msg/FixPubSubTypes.h"

namespace irpos::testing {
namespace {

using namespace std::chrono_literals;

std::vector<std::string> serviceArgs(const std::string& xml) {
  return {IRPOS_SERVICE_EXE,
          "--source",
          "sim:figure_eight",
          "--domain-id",
          std::to_string(testDomain()),
          "--xml-profiles",
          xml,
          "--log-level",
          "warn",
          "--no-dashboard"};
}

std::int64_t systemNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Design target 100 ms (the offered lease and deadline); asserted < 0.5 s for noisy CI machines.
TEST(Qos, KilledServiceNoticedByLivelinessOrDeadline) {
  TempDir dir;
  const std::string xml = writeFile(dir.path() / "loopback.xml", loopbackProfileXml());
  Collector<irpos_msgs::msg::Fix> fixes;
  Reader reader(testDomain());
  fdds::DataReaderQos q = Reader::rosQos();
  q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = irpos::dds::qosDuration(0.1);
  q.deadline().period = irpos::dds::qosDuration(0.1);
  reader.subscribe(new irpos_msgs::msg::FixPubSubType(), "rt/irpos/fix", &fixes, q);
  ChildProcess service(serviceArgs(xml));
  ASSERT_TRUE(fixes.waitFor([&] { return fixes.alive >= 1 && fixes.samples.size() >= 30; }, 15s))
      << "no live writer with samples";

  service.kill(SIGKILL);
  const auto killed = Clock::now();
  ASSERT_FALSE(service.running());
  ASSERT_TRUE(fixes.waitFor(
      [&] {
        return fixes.liveliness_lost_at.has_value() ||
               (!fixes.deadline_missed.empty() && fixes.deadline_missed.back() > killed);
      },
      5s))
      << "neither liveliness lost nor a deadline missed within 5 s of the kill";
  std::this_thread::sleep_for(300ms);  // let the slower of the two events come too, to print it
  std::lock_guard lock(fixes.mutex);
  auto after = [&](Clock::time_point t) {
    return std::chrono::duration<double>(t - killed).count();
  };
  double first = 1e9;
  if (fixes.liveliness_lost_at) {
    std::printf("liveliness lost %.3f s after SIGKILL (lease 0.100 s)\n",
                after(*fixes.liveliness_lost_at));
    first = after(*fixes.liveliness_lost_at);
  }
  for (const auto& t : fixes.deadline_missed) {
    if (t <= killed) continue;  // a miss while alive (a slow frame) is not what we measure
    std::printf("deadline missed %.3f s after SIGKILL (period 0.100 s)\n", after(t));
    first = std::min(first, after(t));
    break;
  }
  std::printf("first notice %.3f s after SIGKILL (design target 0.100 s)\n", first);
  EXPECT_LT(first, 0.5);
}

// Volatile durability: a reader joining 1.5 s after the start gets no history, only poses
// captured around or after the moment it joined.
TEST(Qos, LateJoinerGetsOnlyFreshPoses) {
  TempDir dir;
  const std::string xml = writeFile(dir.path() / "loopback.xml", loopbackProfileXml());
  ChildProcess service(serviceArgs(xml));
  std::this_thread::sleep_for(1500ms);
  ASSERT_TRUE(service.running());

  Collector<geometry_msgs::msg::PoseStamped> poses;
  const std::int64_t joined_ns = systemNowNs();
  Reader reader(testDomain());
  reader.subscribe(new geometry_msgs::msg::PoseStampedPubSubType(), "rt/irpos/pose", &poses);
  ASSERT_TRUE(poses.waitFor([&] { return poses.samples.size() >= 5; }, 10s)) << "no poses";
  std::lock_guard lock(poses.mutex);
  const std::int64_t first_ns = stampNs(poses.samples.front().header().stamp());
  const double age_s = static_cast<double>(joined_ns - first_ns) * 1e-9;
  std::printf("first pose stamped %.3f s %s the join\n", std::abs(age_s),
              age_s > 0 ? "before" : "after");
  EXPECT_LT(age_s, 0.2) << "the first pose is an old sample";
  for (std::size_t i = 1; i < poses.samples.size(); ++i) {  // and they come in capture order
    EXPECT_GT(stampNs(poses.samples[i].header().stamp()),
              stampNs(poses.samples[i - 1].header().stamp()));
  }
}

}  // namespace
}  // namespace irpos::testing
