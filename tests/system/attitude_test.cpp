// irpos-service reading the vehicle's attitude (attitude.enable) from an IMU in another process:
// this test's own Fast DDS participant publishes sensor_msgs/Imu at 100 Hz, stamped with the
// system clock (ROS time), as MAVROS would. Seen from here through the service's status and fix
// topics. UDPv4 on loopback only, a domain of its own. (Not Cyclone DDS: on a loopback-only
// host no Cyclone participant matched irpos-service's loopback.xml participant when tried, the
// interop test's pose reader neither; Fast DDS -> Cyclone is covered by service/dds interop_test.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <regex>
#include <string>

#include "irpos/testing/child_process.hpp"
#include "irpos/testing/dds_reader.hpp"
#include "irpos/testing/temp_dir.hpp"
#include "irpos_msgs/msg/FixPubSubTypes.h"
#include "irpos_msgs/msg/StatusPubSubTypes.h"
#include "logged_service.hpp"
#include "sensor_msgs/msg/ImuPubSubTypes.h"

namespace irpos::testing {
namespace {

using namespace std::chrono_literals;
using FixMsg = irpos_msgs::msg::Fix;
using StatusMsg = irpos_msgs::msg::Status;

constexpr const char* kDisagrees = "orientation disagrees with the vehicle's attitude";

std::size_t countMatches(const std::string& text, const std::string& pattern) {
  const std::regex re(pattern);
  return static_cast<std::size_t>(
      std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
}

// The service on sim:figure_eight with attitude.enable on `ros_topic`, and the IMU writer sending
// the quaternion `world_from_body` at 100 Hz; readers of the service's fix and status here.
class AttitudeRun {
 public:
  explicit AttitudeRun(const Eigen::Quaterniond& world_from_body)
      : domain_(testDomain()),
        ros_topic_("/attitude_test_" + std::to_string(getpid()) + "/imu"),
        reader_(domain_) {
    const std::string xml = writeFile(dir_.path() / "loopback.xml", loopbackProfileXml());
    const std::string yaml = writeFile(dir_.path() / "irpos.yaml",
                                       "attitude:\n  enable: true\n  topic: " + ros_topic_ + "\n");
    reader_.subscribe(new irpos_msgs::msg::FixPubSubType(), "rt/irpos/fix", &fixes);
    reader_.subscribe(new irpos_msgs::msg::StatusPubSubType(), "rt/irpos/status", &statuses);
    log = dir_.path() / "service.log";
    // As startLogged() (logged_service.hpp), built in place: a ChildProcess does not move.
    service_.emplace(std::vector<std::string>{
        "/bin/sh", "-c", "exec \"$0\" \"$@\" > '" + log.string() + "' 2>&1", IRPOS_SERVICE_EXE,
        "--config", yaml, "--source", "sim:figure_eight", "--domain-id", std::to_string(domain_),
        "--xml-profiles", xml, "--status-period", "0.2", "--no-dashboard"});
    imu_writer_ = reader_.advertise(new sensor_msgs::msg::ImuPubSubType(), "rt" + ros_topic_);
    imu_thread_ = std::jthread([this, world_from_body](std::stop_token stop) {
      sensor_msgs::msg::Imu m;
      m.header().frame_id("base_link");
      m.orientation().w(world_from_body.w());
      m.orientation().x(world_from_body.x());
      m.orientation().y(world_from_body.y());
      m.orientation().z(world_from_body.z());
      m.angular_velocity_covariance()[0] = -1;  // none, as an IMU without a gyro output
      m.linear_acceleration_covariance()[0] = -1;
      while (!stop.stop_requested()) {
        const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                     std::chrono::system_clock::now().time_since_epoch())
                                     .count();
        m.header().stamp().sec(static_cast<std::int32_t>(now / 1'000'000'000));
        m.header().stamp().nanosec(static_cast<std::uint32_t>(now % 1'000'000'000));
        imu_writer_->write(&m);
        std::this_thread::sleep_for(10ms);
      }
    });
  }
  ~AttitudeRun() {
    imu_thread_.request_stop();
    imu_thread_.join();
  }

  // The newest status, once `pred` holds for one (within `timeout`).
  std::optional<StatusMsg> waitForStatus(const std::function<bool(const StatusMsg&)>& pred,
                                         std::chrono::seconds timeout) {
    std::optional<StatusMsg> hit;
    statuses.waitFor(
        [&] {
          if (!statuses.samples.empty() && pred(statuses.samples.back())) {
            hit = statuses.samples.back();
          }
          return hit.has_value();
        },
        timeout);
    return hit;
  }
  // Fixes received so far.
  std::vector<FixMsg> fixesNow() {
    std::lock_guard lock(fixes.mutex);
    return fixes.samples;
  }
  void stop() { stopCleanly(*service_, log); }

  Collector<FixMsg> fixes;
  Collector<StatusMsg> statuses;
  std::filesystem::path log;

 private:
  TempDir dir_;
  std::uint32_t domain_;
  std::string ros_topic_;
  Reader reader_;
  std::optional<ChildProcess> service_;
  fdds::DataWriter* imu_writer_ = nullptr;  // owned by reader_'s participant
  std::jthread imu_thread_;                 // writes the IMU samples until destroyed
};

TEST(Attitude, UpsideDownImuTurnsEveryFixDown) {
  // 180 deg about body x: the vehicle is upside down; no figure_eight pose agrees with that.
  AttitudeRun run(Eigen::Quaterniond(0, 1, 0, 0));
  const auto first =
      run.waitForStatus([](const StatusMsg& s) { return s.attitude_frames() > 0; }, 15s);
  ASSERT_TRUE(first) << "no status showed a frame with the IMU's attitude:\n" << readLog(run.log);
  const std::size_t before = run.fixesNow().size();
  const auto later = run.waitForStatus(
      [&](const StatusMsg& s) { return s.attitude_frames() >= first->attitude_frames() + 60; },
      10s);
  ASSERT_TRUE(later) << readLog(run.log);
  const std::vector<FixMsg> fixes = run.fixesNow();
  std::size_t valid = 0, disagree = 0;
  for (std::size_t i = before; i < fixes.size(); ++i) {
    valid += fixes[i].status() == irpos_msgs::msg::Fix_Constants::STATUS_OK ? 1 : 0;
    disagree += fixes[i].detail() == kDisagrees ? 1 : 0;
  }
  const std::size_t n = fixes.size() - before;
  std::printf(
      "%zu fixes while the IMU said upside down: %zu valid, %zu disagree; status: %llu "
      "samples, %llu rejected, %llu frames\n",
      n, valid, disagree, static_cast<unsigned long long>(later->attitude_samples()),
      static_cast<unsigned long long>(later->attitude_rejected()),
      static_cast<unsigned long long>(later->attitude_frames()));
  EXPECT_GT(n, 30u);
  // A frame whose attitude was late (> 50 ms, a loaded host) may still get its fix; not most.
  EXPECT_LT(valid, n / 10) << "the attitude did not reach the pipeline";
  EXPECT_GT(disagree, n / 2);
  EXPECT_GT(later->attitude_samples(), 50u);
  EXPECT_EQ(later->attitude_rejected(), 0u);
  run.stop();
  const std::string log = readLog(run.log);
  EXPECT_EQ(countMatches(log, "attitude: reading sensor_msgs/Imu on rt/attitude_test_"), 1u) << log;
  EXPECT_EQ(countMatches(log, "attitude: [0-9]+ IMU samples, 0 rejected, [0-9]+ frames"), 1u)
      << log;
}

TEST(Attitude, BadImuMessagesAreCountedAndLoggedOnce) {
  AttitudeRun run(Eigen::Quaterniond(std::numeric_limits<double>::quiet_NaN(), 0, 0, 1));
  const auto s = run.waitForStatus(
      [](const StatusMsg& m) { return m.attitude_rejected() >= 50 && m.frames_out_hz() > 0; }, 15s);
  ASSERT_TRUE(s) << "the bad IMU samples were not counted:\n" << readLog(run.log);
  EXPECT_EQ(s->attitude_samples(), 0u);
  EXPECT_EQ(s->attitude_frames(), 0u);
  const std::vector<FixMsg> fixes = run.fixesNow();
  ASSERT_FALSE(fixes.empty());
  EXPECT_EQ(fixes.back().status(), irpos_msgs::msg::Fix_Constants::STATUS_OK)
      << "a dropped IMU sample must not cost the fix: " << fixes.back().detail();
  run.stop();
  const std::string log = readLog(run.log);
  EXPECT_EQ(countMatches(log,
                         "attitude: dropped a sensor_msgs/Imu on rt/attitude_test_[0-9]+/imu: "
                         "the orientation quaternion is not finite"),
            1u)
      << log;
}

}  // namespace
}  // namespace irpos::testing
