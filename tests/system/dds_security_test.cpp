// DDS Security with Debian's Fast DDS 2.9.1, on a keystore made by scripts/irpos-keystore and the
// participant properties of irpos/dds/security.hpp: the vehicle's service writes rt/v1/irpos/fix
// to a reader and to the bridge; a participant without identity, one whose identity may not
// publish the fix, and one with forged permissions get nothing through; and the UDP payloads on
// the wire hold none of a known fix's bytes in clear.
//
// Capture: every test process moves itself into a network namespace of its own (main() below:
// unshare, then lo up), where an AF_PACKET socket on lo sees every UDP datagram the participants
// exchange, and nothing of other processes. UDPv4 is the only transport (shared memory would
// bypass the wire), and intra-process delivery is off (Fast DDS would hand samples between
// participants of one process without any transport). The same capture with security off finds the
// fix's bytes, so the test can tell "encrypted" from "capture saw nothing".
#include <arpa/inet.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>
#include <tuple>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "irpos/dds/security.hpp"
#include "irpos/dds/topics.hpp"
#include "irpos/testing/dds_reader.hpp"
#include "irpos/testing/network_namespace.hpp"
#include "irpos_msgs/msg/FixPubSubTypes.h"

namespace irpos::systest {
namespace {

using namespace irpos::testing;

namespace fs = std::filesystem;
namespace sec = dds::security;
using namespace std::chrono_literals;
using FixMsg = irpos_msgs::msg::Fix;

std::string g_netns_problem;  // why this process is not in a namespace of its own ("" if it is)

// A participant: UDPv4 only, unicast discovery to 127.0.0.1, with the given security
// properties (none: an unsecured participant). Writers and readers of irpos_msgs/Fix.
class Node {
 public:
  Node(std::uint32_t domain, const std::vector<sec::Property>& properties) {
    fdds::DomainParticipantQos q;
    q.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->maxInitialPeersRange = 32;  // the peer's participant ids: a test makes up to ~30 in turn
    q.transport().user_transports.push_back(udp);
    eprosima::fastrtps::rtps::Locator_t peer;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, "127.0.0.1");
    q.wire_protocol().builtin.initialPeersList.push_back(peer);
    sec::applyPlan(sec::Plan{properties, "", ""}, q);
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(domain, q);
    if (participant_ == nullptr) throw std::runtime_error("cannot create participant");
    fdds::TypeSupport(new irpos_msgs::msg::FixPubSubType()).register_type(participant_);
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  }
  ~Node() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  // A fix writer on `topic`, or nullptr when access control refuses it.
  fdds::DataWriter* writer(const std::string& topic) {
    fdds::Topic* t = topic_(topic);
    return t ? publisher_->create_datawriter(t, dds::rosDefaultWriterQos(*publisher_)) : nullptr;
  }
  // A geometry_msgs/PoseStamped writer on `topic`, or nullptr when access control refuses it.
  fdds::DataWriter* poseWriter(const std::string& topic) {
    fdds::TypeSupport pose(new geometry_msgs::msg::PoseStampedPubSubType());
    if (participant_->find_type(pose.get_type_name()).empty()) pose.register_type(participant_);
    fdds::Topic* t =
        participant_->create_topic(topic, pose.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    return t ? publisher_->create_datawriter(t, dds::rosDefaultWriterQos(*publisher_)) : nullptr;
  }
  // A fix reader on `topic` into `collector`; false when access control refuses it.
  bool reader(const std::string& topic, Collector<FixMsg>& collector) {
    fdds::Topic* t = topic_(topic);
    return t && subscriber_->create_datareader(t, dds::rosDefaultReaderQos(*subscriber_),
                                               &collector) != nullptr;
  }

 private:
  fdds::Topic* topic_(const std::string& name) {
    if (auto* d = participant_->lookup_topicdescription(name)) return dynamic_cast<fdds::Topic*>(d);
    return participant_->create_topic(name, "irpos_msgs::msg::dds_::Fix_", fdds::TOPIC_QOS_DEFAULT);
  }
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
};

// A fix whose bytes are easy to spot: an odd position and a marker string.
constexpr double kKnownX = 12.3456789012345;
constexpr const char* kMarker = "irpos-known-fix-0xC0FFEE";

FixMsg knownFix(std::uint64_t seq) {
  FixMsg m;
  m.header().frame_id("world");
  m.frame_sequence(seq);
  m.detail(kMarker);
  m.position().x(kKnownX);
  m.position().y(-3.25);
  m.position().z(1.5);
  m.orientation().w(1.0);
  return m;
}

// Writes fixes at 50 Hz until `done` holds or `timeout`; returns how many were written.
int writeUntil(fdds::DataWriter* w, const std::function<bool()>& done,
               std::chrono::milliseconds timeout, double x = kKnownX) {
  const auto end = Clock::now() + timeout;
  int n = 0;
  while (!done() && Clock::now() < end) {
    FixMsg m = knownFix(static_cast<std::uint64_t>(n));
    m.position().x(x);
    if (w->write(&m)) ++n;
    std::this_thread::sleep_for(20ms);
  }
  return n;
}

// Every UDP payload seen on lo while it runs (AF_PACKET, this network namespace only).
class UdpCapture {
 public:
  UdpCapture() {
    fd_ = socket(AF_PACKET, SOCK_DGRAM, htons(ETH_P_IP));
    if (fd_ < 0) throw std::runtime_error(std::string("AF_PACKET socket: ") + strerror(errno));
    sockaddr_ll addr{};
    addr.sll_family = AF_PACKET;
    addr.sll_protocol = htons(ETH_P_IP);
    addr.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      throw std::runtime_error(std::string("bind AF_PACKET to lo: ") + strerror(errno));
    }
    thread_ = std::jthread([this](std::stop_token stop) { run(stop); });
  }
  ~UdpCapture() {
    thread_.request_stop();
    thread_.join();
    close(fd_);
  }
  UdpCapture(const UdpCapture&) = delete;
  UdpCapture& operator=(const UdpCapture&) = delete;

  std::vector<std::string> payloads() {
    std::lock_guard lock(mutex_);
    return payloads_;
  }

 private:
  void run(const std::stop_token& stop) {
    std::vector<char> buf(70000);
    while (!stop.stop_requested()) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) continue;
      const ssize_t n = recv(fd_, buf.data(), buf.size(), 0);
      if (n < static_cast<ssize_t>(sizeof(iphdr))) continue;
      const auto* ip = reinterpret_cast<const iphdr*>(buf.data());
      const std::size_t ihl = ip->ihl * 4u;
      if (ip->protocol != IPPROTO_UDP || static_cast<std::size_t>(n) < ihl + sizeof(udphdr))
        continue;
      std::lock_guard lock(mutex_);
      payloads_.emplace_back(buf.data() + ihl + sizeof(udphdr), buf.data() + n);
    }
  }

  int fd_ = -1;
  std::mutex mutex_;
  std::vector<std::string> payloads_;
  std::jthread thread_;
};

// How many payloads hold the marker string or the 8 bytes of kKnownX (CDR is little-endian
// here), and their total.
struct ClearText {
  int marker = 0;    // payloads with kMarker
  int position = 0;  // payloads with kKnownX's bytes
  int total = 0;     // all UDP payloads seen
};
ClearText scan(const std::vector<std::string>& payloads) {
  std::string x(sizeof kKnownX, '\0');
  std::memcpy(x.data(), &kKnownX, sizeof kKnownX);
  ClearText c;
  for (const auto& p : payloads) {
    ++c.total;
    if (p.find(kMarker) != std::string::npos) ++c.marker;
    if (p.find(x) != std::string::npos) ++c.position;
  }
  return c;
}

// The keystore of the suite, made by irpos-keystore: a service and a bridge of vehicle v1, a
// dashboard reader, the service of v2; and a second keystore (another CA) for forgeries.
class DdsSecurity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("irpos_dds_security_" + std::to_string(getpid()));
    fs::remove_all(root_);
    const std::string ks = (root_ / "ks").string();
    const std::string other = (root_ / "other").string();
    for (const std::string& args :
         {"create-keystore " + ks,
          "create-enclave " + ks + " /irpos/v1/service --role service --vehicle v1",
          "create-enclave " + ks + " /irpos/v1/bridge --role bridge --vehicle v1",
          "create-enclave " + ks + " /irpos/dashboard --role reader",
          "create-enclave " + ks + " /irpos/v2/service --role service --vehicle v2",
          "create-enclave " + ks + " /irpos/monitoring --role reader", "create-keystore " + other,
          "create-enclave " + other + " /irpos/monitoring --role reader",
          // The dashboard's name with the v1 service's grant, signed by the other CA.
          "create-enclave " + other + " /irpos/dashboard --role service --vehicle v1"}) {
      const std::string cmd = std::string(IRPOS_KEYSTORE_TOOL) + " " + args + " >/dev/null";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  // The validated properties of an enclave of the suite's keystore.
  static std::vector<sec::Property> enclave(const std::string& name,
                                            const fs::path& keystore = root_ / "ks") {
    sec::Settings s;
    s.enable = true;
    s.strategy = sec::Strategy::Enforce;
    s.keystore = keystore.string();
    s.enclave = name;
    const auto r = sec::planSecurity(
        s, [](const char*) { return std::nullopt; }, name);
    if (!r.plan) throw std::runtime_error(r.error);
    return r.plan->properties;
  }

  const std::uint32_t domain_ = testDomain();
  const std::string fix_topic_ = dds::topicNames("irpos", "v1").fix;
  static fs::path root_;
};
fs::path DdsSecurity::root_;

TEST_F(DdsSecurity, ServiceWritesFixesToReaderAndBridge) {
  Node service(domain_, enclave("/irpos/v1/service"));
  Node dashboard(domain_, enclave("/irpos/dashboard"));
  Node bridge(domain_, enclave("/irpos/v1/bridge"));
  Collector<FixMsg> at_dashboard, at_bridge;
  ASSERT_TRUE(dashboard.reader(fix_topic_, at_dashboard));
  ASSERT_TRUE(bridge.reader(fix_topic_, at_bridge));
  fdds::DataWriter* w = service.writer(fix_topic_);
  ASSERT_NE(w, nullptr);
  writeUntil(
      w, [&] { return at_dashboard.count() >= 5 && at_bridge.count() >= 5; }, 15s);
  ASSERT_GE(at_dashboard.count(), 5u) << "the secured reader got no fixes";
  ASSERT_GE(at_bridge.count(), 5u) << "the secured bridge got no fixes";
  std::lock_guard lock(at_dashboard.mutex);
  EXPECT_EQ(at_dashboard.samples.back().detail(), kMarker);
  EXPECT_DOUBLE_EQ(at_dashboard.samples.back().position().x(), kKnownX);
}

TEST_F(DdsSecurity, ParticipantWithoutIdentityGetsNothingAndReachesNobody) {
  Node service(domain_, enclave("/irpos/v1/service"));
  Node bridge(domain_, enclave("/irpos/v1/bridge"));
  // No identity at all: one listening, one writing (in one participant the writer's own
  // samples would reach the reader).
  Node eavesdropper(domain_, {});
  Node intruder(domain_, {});
  Collector<FixMsg> at_bridge, at_intruder;
  ASSERT_TRUE(bridge.reader(fix_topic_, at_bridge));
  ASSERT_TRUE(eavesdropper.reader(fix_topic_, at_intruder));
  fdds::DataWriter* real = service.writer(fix_topic_);
  fdds::DataWriter* fake = intruder.writer(fix_topic_);  // locally nothing stops it
  ASSERT_NE(real, nullptr);
  ASSERT_NE(fake, nullptr);
  std::jthread intruding([&](std::stop_token stop) {
    writeUntil(
        fake, [&] { return stop.stop_requested(); }, 20s, 10.0);  // x = 10 m
  });
  writeUntil(
      real, [&] { return at_bridge.count() >= 20; }, 15s);
  intruding.request_stop();
  intruding.join();
  ASSERT_GE(at_bridge.count(), 20u) << "the bridge got no fixes from the service";
  {
    // The eavesdropper hears the intruder (the two are an unsecured domain of their own: it
    // works), never the service.
    std::lock_guard lock(at_intruder.mutex);
    EXPECT_GT(at_intruder.samples.size(), 0u) << "the eavesdropper does not even hear the intruder";
    for (const auto& m : at_intruder.samples) ASSERT_DOUBLE_EQ(m.position().x(), 10.0);
  }
  std::lock_guard lock(at_bridge.mutex);
  for (const auto& m : at_bridge.samples) ASSERT_DOUBLE_EQ(m.position().x(), kKnownX);
  EXPECT_EQ(at_bridge.matched, 1) << "the bridge matched the intruder's writer";
}

TEST_F(DdsSecurity, IdentityWithoutPublishPermissionIsRefused) {
  Node service(domain_, enclave("/irpos/v1/service"));
  Node bridge(domain_, enclave("/irpos/v1/bridge"));
  Node dashboard(domain_, enclave("/irpos/dashboard"));
  Node other_vehicle(domain_, enclave("/irpos/v2/service"));
  Collector<FixMsg> at_bridge;
  ASSERT_TRUE(bridge.reader(fix_topic_, at_bridge));
  // Access control refuses these writers where they are made.
  EXPECT_EQ(dashboard.writer(fix_topic_), nullptr) << "a reader enclave may publish the fix";
  EXPECT_EQ(other_vehicle.writer(fix_topic_), nullptr) << "v2's service may publish v1's fix";
  EXPECT_EQ(bridge.writer(fix_topic_), nullptr) << "the bridge may publish the fix";
  EXPECT_NE(other_vehicle.writer(dds::topicNames("irpos", "v2").fix), nullptr);
  // Nor may v2's service read v1's topics.
  Collector<FixMsg> at_v1_as_v2;
  EXPECT_FALSE(other_vehicle.reader(dds::topicNames("irpos", "v1").can_status, at_v1_as_v2));
  fdds::DataWriter* real = service.writer(fix_topic_);
  ASSERT_NE(real, nullptr);
  writeUntil(
      real, [&] { return at_bridge.count() >= 5; }, 15s);
  EXPECT_GE(at_bridge.count(), 5u);
  EXPECT_EQ(at_bridge.matched, 1);
}

TEST_F(DdsSecurity, ForgedPermissionsAreRefusedByTheOthers) {
  // The dashboard's real identity (our CA) with a grant to publish v1's fix that the other CA
  // signed, and that CA as its permissions CA: locally consistent, so its own Fast DDS lets it
  // make the writer; the bridge checks the grant against the real permissions CA.
  const fs::path forged = root_ / "forged";
  fs::create_directories(forged / "enclaves/irpos");
  fs::copy(root_ / "ks/enclaves/irpos/dashboard", forged / "enclaves/irpos/dashboard",
           fs::copy_options::recursive);
  const fs::path other = root_ / "other/enclaves/irpos/dashboard";
  for (const char* f : {"permissions_ca.cert.pem", "governance.p7s", "permissions.p7s"}) {
    fs::remove(forged / "enclaves/irpos/dashboard" / f);
    fs::copy_file(other / f, forged / "enclaves/irpos/dashboard" / f);
  }
  Node service(domain_, enclave("/irpos/v1/service"));
  Node bridge(domain_, enclave("/irpos/v1/bridge"));
  Node forger(domain_, enclave("/irpos/dashboard", forged));
  Collector<FixMsg> at_bridge;
  ASSERT_TRUE(bridge.reader(fix_topic_, at_bridge));
  fdds::DataWriter* fake = forger.writer(fix_topic_);
  ASSERT_NE(fake, nullptr) << "the forged grant did not even pass locally";
  std::jthread forging([&](std::stop_token stop) {
    writeUntil(
        fake, [&] { return stop.stop_requested(); }, 20s, 10.0);
  });
  fdds::DataWriter* real = service.writer(fix_topic_);
  ASSERT_NE(real, nullptr);
  writeUntil(
      real, [&] { return at_bridge.count() >= 20; }, 15s);
  std::this_thread::sleep_for(500ms);  // the forger's writes keep coming meanwhile
  forging.request_stop();
  forging.join();
  ASSERT_GE(at_bridge.count(), 20u);
  std::lock_guard lock(at_bridge.mutex);
  for (const auto& m : at_bridge.samples) ASSERT_DOUBLE_EQ(m.position().x(), kKnownX);
  EXPECT_EQ(at_bridge.matched, 1) << "the bridge matched the forger's writer";
}

// Runs a writer and a reader (with the given properties each) until 20 fixes arrived, with the
// capture on; what the capture saw.
ClearText captureExchange(std::uint32_t domain, const std::string& topic,
                          const std::vector<sec::Property>& writer_props,
                          const std::vector<sec::Property>& reader_props) {
  UdpCapture capture;
  {
    Node writer(domain, writer_props);
    Node reader(domain, reader_props);
    Collector<FixMsg> got;
    EXPECT_TRUE(reader.reader(topic, got));
    fdds::DataWriter* w = writer.writer(topic);
    EXPECT_NE(w, nullptr);
    if (w != nullptr)
      writeUntil(
          w, [&] { return got.count() >= 20; }, 15s);
    EXPECT_GE(got.count(), 20u) << "the fixes did not arrive: nothing to look for";
  }
  return scan(capture.payloads());
}

TEST_F(DdsSecurity, CaptureOfSecuredDomainHasNoFixInClear) {
  if (!g_netns_problem.empty()) GTEST_SKIP() << "no network namespace: " << g_netns_problem;
  const ClearText c = captureExchange(domain_, fix_topic_, enclave("/irpos/v1/service"),
                                      enclave("/irpos/dashboard"));
  std::printf("secured: %d UDP payloads, %d with the marker, %d with the position\n", c.total,
              c.marker, c.position);
  EXPECT_GT(c.total, 40);
  EXPECT_EQ(c.marker, 0);
  EXPECT_EQ(c.position, 0);
}

TEST_F(DdsSecurity, CaptureOfUnsecuredDomainShowsTheFix) {
  // The control: the same exchange without security, the same capture, and the bytes are there.
  if (!g_netns_problem.empty()) GTEST_SKIP() << "no network namespace: " << g_netns_problem;
  const ClearText c = captureExchange(domain_, fix_topic_, {}, {});
  std::printf("unsecured: %d UDP payloads, %d with the marker, %d with the position\n", c.total,
              c.marker, c.position);
  EXPECT_GE(c.marker, 20);
  EXPECT_GE(c.position, 20);
}

#ifdef IRPOS_CYCLONE_READER
// Cyclone DDS (Debian's libddsc with its dds_security_{auth,ac,crypto} plugins) reads the
// secured pose with the dashboard's enclave: service/dds/interop/cyclone_pose_reader.c, the
// plain C reader of the interop test, configured by CYCLONEDDS_URI alone.
// Its enclave is /irpos/monitoring, not /irpos/dashboard: the authentication handshake between
// Fast DDS 2.9.1 and Cyclone 0.10 only completes when Cyclone starts it (Cyclone cannot read the
// DH public key Fast DDS sends as initiator: "Failed to convert octet sequence to ASN1 integer",
// cyclonedds#701, Fast-DDS#3259), and the participant with the lower GUID starts; a secured
// participant's GUID prefix is 0x80 | SHA-256(DER subject) >> 1, so the order is that of the
// certificate subjects' hashes: CN=/irpos/monitoring (9e40...) < CN=/irpos/v1/service
// (c013...) < CN=/irpos/dashboard (d883...). docs/security.md says how to check a pair.
std::string cycloneSecurityConfig(const fs::path& enclave) {
  const auto uri = [&](const char* f) { return "file://" + (enclave / f).string(); };
  return "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface "
         "address=\"127.0.0.1\"/></Interfaces><AllowMulticast>false</AllowMulticast></General>"
         "<Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer "
         "address=\"127.0.0.1\"/></Peers></Discovery><Security><Authentication><IdentityCA>" +
         uri("identity_ca.cert.pem") + "</IdentityCA><IdentityCertificate>" + uri("cert.pem") +
         "</IdentityCertificate><PrivateKey>" + uri("key.pem") +
         "</PrivateKey></Authentication><AccessControl><PermissionsCA>" +
         uri("permissions_ca.cert.pem") + "</PermissionsCA><Governance>" + uri("governance.p7s") +
         "</Governance><Permissions>" + uri("permissions.p7s") +
         "</Permissions></AccessControl></Security></Domain></CycloneDDS>";
}

// Runs the Cyclone reader on the v1 pose while a secured service writes it, for at most
// `timeout_s`; its exit status and output.
std::pair<int, std::string> cycloneReadsPose(std::uint32_t domain,
                                             const std::vector<sec::Property>& writer_props,
                                             const fs::path& reader_enclave, int timeout_s = 20) {
  Node service(domain, writer_props);
  const std::string topic = dds::topicNames("irpos", "v1").pose;
  fdds::DataWriter* w = service.poseWriter(topic);
  if (w == nullptr) return {-1, "no pose writer"};
  std::atomic<bool> done{false};
  std::jthread writer([&] {
    geometry_msgs::msg::PoseStamped m;
    m.header().frame_id("world");
    m.header().stamp().sec(2);
    m.pose().position().x(kKnownX);
    m.pose().orientation().w(1.0);
    while (!done) {
      w->write(&m);
      std::this_thread::sleep_for(50ms);
    }
  });
  const std::string cmd = "CYCLONEDDS_URI='" + cycloneSecurityConfig(reader_enclave) + "' " +
                          IRPOS_CYCLONE_READER + " " + std::to_string(domain) + " " + topic + " " +
                          std::to_string(timeout_s) + " 2>&1";
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return {-1, "popen failed"};
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  const int status = pclose(p);
  done = true;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// Up to three readers, one after the other: on a loaded machine the handshake stalls now and
// then (1 to 2 runs in 4 at load 15, seen in Cyclone's trace): Cyclone sends its Final message,
// Fast DDS 2.9.1 goes on resending its Reply as if it never came, and Cyclone 0.10, done on its
// side, does not answer it again, so no secure discovery follows. A new participant starts a
// new handshake (docs/security.md says so for users).
TEST_F(DdsSecurity, CycloneReaderWithEnclaveReadsSecuredPose) {
  int rc = 1;
  std::string out;
  int attempts = 0;
  while (rc == 1 && attempts < 3) {
    ++attempts;
    std::tie(rc, out) = cycloneReadsPose(domain_, enclave("/irpos/v1/service"),
                                         root_ / "ks/enclaves/irpos/monitoring", 15);
  }
  std::printf("Cyclone reader: %d attempt(s)\n", attempts);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("frame_id=world sec=2 nanosec=0 x=12.346"), std::string::npos) << out;
}

TEST_F(DdsSecurity, CycloneReaderOfAnotherCaReadsNothing) {
  const auto [rc, out] = cycloneReadsPose(domain_, enclave("/irpos/v1/service"),
                                          root_ / "other/enclaves/irpos/monitoring");
  EXPECT_EQ(rc, 1) << out;  // 1: no sample within the timeout
}
#endif

}  // namespace
}  // namespace irpos::systest

int main(int argc, char** argv) {
  irpos::systest::g_netns_problem = irpos::testing::enterOwnNetworkNamespace();
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
