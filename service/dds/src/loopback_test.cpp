// ServicePublisher -> plain Fast DDS readers in a second participant, UDPv4 on loopback only
// (no shared memory, unicast discovery to 127.0.0.1: lo has no multicast here).
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "geometry_msgs/msg/PoseWithCovarianceStampedPubSubTypes.h"
#include "irpos/dds/publisher.hpp"
#include "irpos_msgs/msg/FixPubSubTypes.h"
#include "irpos_msgs/msg/StatusPubSubTypes.h"

namespace irpos::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using namespace std::chrono_literals;
constexpr auto kTimeout = 5s;  // longest any wait may take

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
  c.participant.initial_peers = {"127.0.0.1"};
  return c;
}

// Samples and events of one reader, guarded for the listener thread.
template <class Msg>
class Collector : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    Msg msg;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard lock(mutex_);
      samples_.push_back(msg);
      cv_.notify_all();
    }
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    std::lock_guard lock(mutex_);
    matched_ = s.current_count;
    cv_.notify_all();
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    std::lock_guard lock(mutex_);
    alive_ = s.alive_count;
    if (s.alive_count == 0 && s.not_alive_count > 0) lost_at_ = std::chrono::steady_clock::now();
    cv_.notify_all();
  }
  // Waits at most kTimeout for pred(); true if it held.
  bool waitFor(const std::function<bool()>& pred) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, kTimeout, pred);
  }
  std::vector<Msg> samples_;
  int matched_ = 0;
  int alive_ = 0;
  std::optional<std::chrono::steady_clock::time_point> lost_at_;
  std::mutex mutex_;

 private:
  std::condition_variable cv_;
};

// A plain Fast DDS participant like a third-party program would make: UDPv4 only, unicast
// discovery on 127.0.0.1, types registered under the literal ROS 2 names.
class Reader {
 public:
  Reader() {
    fdds::DomainParticipantQos q;
    q.transport().use_builtin_transports = false;
    q.transport().user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
    eprosima::fastrtps::rtps::Locator_t peer;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, "127.0.0.1");
    q.wire_protocol().builtin.initialPeersList.push_back(peer);
    participant_ =
        fdds::DomainParticipantFactory::get_instance()->create_participant(testDomain(), q);
    if (participant_ == nullptr) throw std::runtime_error("reader participant");
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  }
  ~Reader() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // ROS 2 default reader QoS (reliable, volatile, keep-last 10) unless `qos` says otherwise.
  void subscribe(fdds::TopicDataType* type, const std::string& type_name, const std::string& topic,
                 fdds::DataReaderListener* listener, fdds::DataReaderQos qos = rosQos()) {
    fdds::TypeSupport ts(type);
    ASSERT_EQ(ts.register_type(participant_, type_name), ReturnCode_t::RETCODE_OK);
    fdds::Topic* t = participant_->create_topic(topic, type_name, fdds::TOPIC_QOS_DEFAULT);
    ASSERT_NE(t, nullptr);
    ASSERT_NE(subscriber_->create_datareader(t, qos, listener), nullptr);
  }
  static fdds::DataReaderQos rosQos() {
    fdds::DataReaderQos q;
    q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 10;
    q.data_sharing().off();
    return q;
  }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
};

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
bool waitMatched(Collector<Msg>& c, const std::function<int()>& writer_matched) {
  if (!c.waitFor([&] { return c.matched_ >= 1; })) return false;
  const auto until = std::chrono::steady_clock::now() + kTimeout;
  while (writer_matched() < 1) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

TEST(Loopback, PoseOnlyForValidFixesFixAlwaysAndStatus) {
  Collector<geometry_msgs::msg::PoseStamped> poses;
  Collector<geometry_msgs::msg::PoseWithCovarianceStamped> pose_covs;
  Collector<irpos_msgs::msg::Fix> fixes;
  Collector<irpos_msgs::msg::Status> statuses;
  Reader reader;
  ServicePublisher pub(loopbackConfig());
  ASSERT_EQ(pub.topics().pose, "rt/" + testVehicle() + "/irpos/pose");
  reader.subscribe(new geometry_msgs::msg::PoseStampedPubSubType(),
                   "geometry_msgs::msg::dds_::PoseStamped_", pub.topics().pose, &poses);
  reader.subscribe(new geometry_msgs::msg::PoseWithCovarianceStampedPubSubType(),
                   "geometry_msgs::msg::dds_::PoseWithCovarianceStamped_", pub.topics().pose_cov,
                   &pose_covs);
  reader.subscribe(new irpos_msgs::msg::FixPubSubType(), "irpos_msgs::msg::dds_::Fix_",
                   pub.topics().fix, &fixes);
  reader.subscribe(new irpos_msgs::msg::StatusPubSubType(), "irpos_msgs::msg::dds_::Status_",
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

  ASSERT_TRUE(fixes.waitFor([&] { return fixes.samples_.size() >= 2; })) << "fixes missing";
  ASSERT_TRUE(poses.waitFor([&] { return poses.samples_.size() >= 1; })) << "pose missing";
  ASSERT_TRUE(pose_covs.waitFor([&] { return pose_covs.samples_.size() >= 1; })) << "pose_cov";
  ASSERT_TRUE(statuses.waitFor([&] { return statuses.samples_.size() >= 1; })) << "status";
  std::this_thread::sleep_for(200ms);  // a wrongly published pose for `bad` would arrive by now

  std::lock_guard lock_f(fixes.mutex_);
  std::lock_guard lock_p(poses.mutex_);
  std::lock_guard lock_c(pose_covs.mutex_);
  std::lock_guard lock_s(statuses.mutex_);
  ASSERT_EQ(fixes.samples_.size(), 2u);
  EXPECT_EQ(fixes.samples_[0].frame_sequence(), 1u);
  EXPECT_EQ(fixes.samples_[0].status(), irpos_msgs::msg::Fix_Constants::STATUS_NO_TRIPLET);
  EXPECT_EQ(fixes.samples_[0].detail(), "no triple");
  EXPECT_EQ(fixes.samples_[1].status(), irpos_msgs::msg::Fix_Constants::STATUS_OK);
  EXPECT_EQ(fixes.samples_[1].source_stamp_ns(), 2 * 16'666'667);
  EXPECT_EQ(fixes.samples_[1].position_covariance()[4], 1e-4);
  ASSERT_EQ(poses.samples_.size(), 1u);
  const auto& p = poses.samples_[0];
  EXPECT_EQ(p.header().frame_id(), "world");
  EXPECT_EQ(p.header().stamp().sec(), 2);
  EXPECT_EQ(p.header().stamp().nanosec(), 500'000'000u);
  EXPECT_EQ(p.pose().position().x(), 3.0);
  EXPECT_EQ(p.pose().position().z(), -0.25);
  EXPECT_EQ(p.pose().orientation().w(), 0.5);
  EXPECT_EQ(p.pose().orientation().y(), -0.5);
  ASSERT_EQ(pose_covs.samples_.size(), 1u);
  EXPECT_EQ(pose_covs.samples_[0].pose().pose(), p.pose());
  EXPECT_EQ(pose_covs.samples_[0].pose().covariance()[7], 1e-4);
  EXPECT_EQ(pose_covs.samples_[0].pose().covariance()[35], kUnknownOrientationVariance);
  ASSERT_EQ(statuses.samples_.size(), 1u);
  EXPECT_EQ(statuses.samples_[0].camera_state(), "streaming");
  EXPECT_EQ(statuses.samples_[0].frames_dropped(), 4u);
  EXPECT_EQ(statuses.samples_[0].version(), "0.1.0");
  EXPECT_GT(statuses.samples_[0].header().stamp().sec(), 1'700'000'000);  // stamped with now
}

// A type registered under another name must not match: the type name is part of the contract.
TEST(Loopback, WrongTypeNameDoesNotMatch) {
  Collector<geometry_msgs::msg::PoseStamped> poses;
  Reader reader;
  ServicePublisher pub(loopbackConfig());
  reader.subscribe(new geometry_msgs::msg::PoseStampedPubSubType(),
                   "geometry_msgs::msg::PoseStamped", pub.topics().pose, &poses);
  std::this_thread::sleep_for(1500ms);  // discovery on loopback takes well under this
  std::lock_guard lock(poses.mutex_);
  EXPECT_EQ(poses.matched_, 0);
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
  Collector<irpos_msgs::msg::Fix> fixes;
  {
    Reader reader;
    fdds::DataReaderQos q = Reader::rosQos();
    q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = eprosima::fastrtps::Duration_t(0.1);
    reader.subscribe(new irpos_msgs::msg::FixPubSubType(), "irpos_msgs::msg::dds_::Fix_",
                     topicNames("irpos", testVehicle()).fix, &fixes, q);
    const bool alive = fixes.waitFor([&] { return fixes.alive_ >= 1 && !fixes.samples_.empty(); });
    kill(child, SIGKILL);
    const auto killed = std::chrono::steady_clock::now();
    waitpid(child, nullptr, 0);
    ASSERT_TRUE(alive) << "publisher never became alive";
    ASSERT_TRUE(fixes.waitFor([&] { return fixes.lost_at_.has_value(); })) << "liveliness kept";
    std::lock_guard lock(fixes.mutex_);
    const auto after = std::chrono::duration<double>(*fixes.lost_at_ - killed).count();
    std::printf("liveliness lost %.3f s after the kill\n", after);
    EXPECT_LT(after, 0.5);
  }
}

}  // namespace
}  // namespace irpos::dds
