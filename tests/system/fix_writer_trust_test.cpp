// Nobody else steers the vehicle (issue #12), with the real binaries: irpos-service (sim source)
// publishes the fix, irpos-can-bridge forwards it to a CAN log (--can-log, candump -L format: this
// host has no SocketCAN; only the socket is replaced), and a second program (this test) writes
// rt/[v1/]irpos/fix with x = 10 m. Without DDS Security the bridge locks onto the first writer
// and refuses the intruder (logged once, counted on can_status); with DDS Security (enclaves of
// scripts/irpos-keystore, ROS_SECURITY_* variables) the unsecured intruder is not even matched.
// Either way no position frame on the bus carries 10 m. Bad enclave files stop both binaries
// with exit 2 and the file named.
//
// The test process moves into a network namespace of its own (main(); lo only), which the
// binaries it starts inherit: nothing of other tests or programs on the machine joins.
#include <gtest/gtest.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <sys/socket.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <thread>

#include "irpos/dds/qos.hpp"
#include "irpos/dds/topic.hpp"
#include "irpos/dds/topics.hpp"
#include "irpos/testing/dds_reader.hpp"
#include "irpos/testing/network_namespace.hpp"
#include "irpos_msgs/msg/CanStatusPubSubTypes.h"
#include "irpos_msgs/msg/FixPubSubTypes.h"
#include "irpos_msgs/msg/StatusPubSubTypes.h"
#include "logged_service.hpp"

namespace irpos::systest {
namespace {

using namespace irpos::testing;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::string g_netns_problem;  // why this process is not in a namespace of its own ("" if it is)

constexpr std::int16_t kIntruderXmm = 10000;  // the intruder's x, millimetres (CAN raw units)

// Position frames in a candump -L log: how many, how many with the intruder's x; status
// frames (position id + 3): how many said WriterConflict (byte 2 bit 5), and the first one's.
struct Bus {
  int positions = 0;
  int intruder = 0;
  int status_conflict = 0;
  int first_status_conflict = -1;  // -1: no status frame
};

Bus readBus(const fs::path& log, std::uint32_t position_id = 0x300) {
  std::ifstream in(log);
  const std::regex line(R"(^\([0-9.]+\) \S+ ([0-9A-F]+)#([0-9A-F]{16})$)");
  Bus bus;
  for (std::string l; std::getline(in, l);) {
    std::smatch m;
    if (!std::regex_match(l, m, line)) continue;
    const std::string data = m[2];
    const auto byte = [&](int i) { return std::stoi(data.substr(2 * i, 2), nullptr, 16); };
    const auto id = std::stoul(m[1], nullptr, 16);
    if (id == position_id + 3) {
      const int conflict = (byte(2) >> 5) & 1;
      if (bus.first_status_conflict < 0) bus.first_status_conflict = conflict;
      bus.status_conflict += conflict;
    }
    if (id != position_id) continue;
    const auto x = static_cast<std::int16_t>(byte(2) | (byte(3) << 8));  // little-endian, mm
    ++bus.positions;
    if (x == kIntruderXmm) ++bus.intruder;
  }
  return bus;
}

// Waits until `log` matches `pattern` (within `timeout`).
bool waitForLog(const fs::path& log, const std::string& pattern, std::chrono::seconds timeout) {
  const std::regex re(pattern);
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (std::regex_search(readLog(log), re)) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

// The spdlog time ("[2026-12-15 07:51:50.640] ...") of the first line of `log` containing `what`,
// in seconds of the day; nullopt if there is none.
std::optional<double> lineTime(const fs::path& log, const std::string& what) {
  std::istringstream in(readLog(log));
  for (std::string line; std::getline(in, line);) {
    if (line.find(what) == std::string::npos || line.size() < 25 || line[0] != '[') continue;
    int h = 0, m = 0;
    double sec = 0;
    if (std::sscanf(line.c_str() + 12, "%d:%d:%lf", &h, &m, &sec) == 3)
      return h * 3600 + m * 60 + sec;
  }
  return std::nullopt;
}

int occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

// A participant of its own (unsecured, UDP to 127.0.0.1, as any program on the network) that
// writes the intruder's fix on `topic` with the service's QoS (deadline and liveliness 0.1 s,
// which the bridge requests: a writer offering less is not matched at all), and reads
// can_status and status.
class Intruder {
 public:
  Intruder(std::uint32_t domain, const std::string& topic) : reader_(domain) {
    dds::ParticipantConfig c;
    c.domain_id = domain;
    c.name = "intruder";
    c.udp_only = true;
    c.initial_peers = {"127.0.0.1"};
    participant_ = dds::makeParticipant(c);
    fdds::Publisher* pub = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    if (pub == nullptr) throw std::runtime_error("cannot create the intruder's publisher");
    fdds::DataWriterQos q = dds::rosDefaultWriterQos(*pub);
    q.deadline().period = irpos::dds::qosDuration(0.1);
    q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = irpos::dds::qosDuration(0.1);
    q.liveliness().announcement_period = irpos::dds::qosDuration(0.05);
    writer_.emplace(*participant_, *pub, topic, q);
  }
  // True once a reader of the fix (the bridge's) is matched with the intruder's writer.
  bool waitMatched(std::chrono::seconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (writer_->matched() == 0) {
      if (std::chrono::steady_clock::now() > until) return false;
      std::this_thread::sleep_for(20ms);
    }
    return true;
  }
  // Writes x = 10 m (a valid fix) at 100 Hz for `duration`.
  void writeFor(std::chrono::milliseconds duration) {
    irpos_msgs::msg::Fix f;
    f.status(0);  // OK
    f.position().x(kIntruderXmm / 1000.0);
    f.position().y(0.5);
    f.position().z(1.0);
    f.orientation().w(1.0);
    const auto until = std::chrono::steady_clock::now() + duration;
    while (std::chrono::steady_clock::now() < until) {
      writer_->write(f);
      std::this_thread::sleep_for(10ms);
    }
  }
  Reader& participant() { return reader_; }

 private:
  Reader reader_;  // the status readers
  dds::ParticipantPtr participant_;
  std::optional<dds::TopicWriter<irpos_msgs::msg::FixPubSubType>> writer_;  // owned by it
};

// The three programs of the scenario, their logs in one folder.
class FixWriterTrust : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!g_netns_problem.empty()) GTEST_SKIP() << "no network namespace: " << g_netns_problem;
  }

  ChildProcess startService(const std::vector<std::string>& extra_args,
                            const std::vector<std::string>& env = {}) {
    std::vector<std::string> args{
        "--source",       "sim:figure_eight",     "--domain-id",   std::to_string(domain_),
        "--xml-profiles", IRPOS_LOOPBACK_PROFILE, "--no-dashboard"};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    return start(service_log_, IRPOS_SERVICE_EXE, args, env);
  }
  ChildProcess startBridge(const std::vector<std::string>& extra_args,
                           const std::vector<std::string>& env = {}) {
    std::vector<std::string> args{"--domain-id",    std::to_string(domain_),
                                  "--xml-profiles", IRPOS_LOOPBACK_PROFILE,
                                  "--interface",    "vcan0",
                                  "--can-log",      can_log_.string()};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    return start(bridge_log_, IRPOS_BRIDGE_EXE, args, env);
  }
  static ChildProcess start(const fs::path& log, const std::string& exe,
                            std::vector<std::string> args, const std::vector<std::string>& env) {
    std::vector<std::string> argv{"/usr/bin/env"};
    argv.insert(argv.end(), env.begin(), env.end());
    argv.push_back(exe);
    argv.insert(argv.end(), args.begin(), args.end());
    return startLogged(log, argv.front(), {argv.begin() + 1, argv.end()});
  }

  const std::uint32_t domain_ = testDomain();
  TempDir dir_;
  const fs::path service_log_ = dir_.path() / "service.log";
  const fs::path bridge_log_ = dir_.path() / "bridge.log";
  const fs::path can_log_ = dir_.path() / "can.log";
};

TEST_F(FixWriterTrust, WithoutSecurityTheBridgeRefusesASecondWriter) {
  ChildProcess service = startService({});
  ChildProcess bridge = startBridge({});
  ASSERT_TRUE(waitForLog(bridge_log_, "trusting rt/irpos/fix writer", 20s)) << readLog(bridge_log_);
  Collector<irpos_msgs::msg::CanStatus> can_status;  // outlive the intruder's reader
  Collector<irpos_msgs::msg::Status> service_status;
  Intruder intruder(domain_, dds::topicNames("irpos", "").fix);
  intruder.participant().subscribe(new irpos_msgs::msg::CanStatusPubSubType(),
                                   dds::topicNames("irpos", "").can_status, &can_status);
  intruder.participant().subscribe(new irpos_msgs::msg::StatusPubSubType(),
                                   dds::topicNames("irpos", "").status, &service_status);
  ASSERT_TRUE(intruder.waitMatched(20s)) << "the bridge never matched the intruder's writer";
  intruder.writeFor(3s);
  stopCleanly(bridge, bridge_log_);

  const Bus bus = readBus(can_log_);
  EXPECT_GT(bus.positions, 50) << "the service's fixes must reach the bus";
  EXPECT_EQ(bus.intruder, 0) << bus.intruder << " of " << bus.positions
                             << " position frames carry the intruder's x = 10 m";
  // The CAN status says so: WriterConflict while the intruder is matched, not before.
  EXPECT_EQ(bus.first_status_conflict, 0);
  EXPECT_GT(bus.status_conflict, 10) << "no status frame said WriterConflict";
  const std::string log = readLog(bridge_log_);
  EXPECT_EQ(occurrences(log, "REFUSING rt/irpos/fix from writer"), 1) << log;
  // The control that the intruder's samples did reach the bridge (and were refused).
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex(R"(([0-9]+) refused from 1 other fix writers)")))
      << log;
  EXPECT_GT(std::stoi(m[1]), 100) << log;
  {
    std::lock_guard lock(can_status.mutex);
    ASSERT_FALSE(can_status.samples.empty());
    bool conflict = false;
    for (const auto& s : can_status.samples) {
      conflict = conflict || (s.fix_writer_state() == "conflict" && s.fixes_refused() > 0 &&
                              s.foreign_writers() == 1 && !s.trusted_writer().empty());
    }
    EXPECT_TRUE(conflict) << "can_status never said fix_writer_state conflict";
  }
  // The service sees the other writer of its fix topic too: log (once) and status.
  const std::string service_log = readLog(service_log_);
  EXPECT_EQ(occurrences(service_log, "ANOTHER WRITER of rt/irpos/fix"), 1) << service_log;
  {
    std::lock_guard lock(service_status.mutex);
    ASSERT_FALSE(service_status.samples.empty());
    const auto& last = service_status.samples.back();
    EXPECT_EQ(last.foreign_writers(), 1u);
    EXPECT_EQ(last.foreign_writer().rfind("rt/irpos/fix ", 0), 0u) << last.foreign_writer();
  }
  service.kill(SIGKILL);
}

// Two services on one domain, the second started without --vehicle: each reports the other.
TEST_F(FixWriterTrust, TwoServicesWithoutVehicleReportEachOther) {
  const fs::path second_log = dir_.path() / "second.log";
  ChildProcess first = startService({});
  ChildProcess second = start(second_log, IRPOS_SERVICE_EXE,
                              {"--source", "sim:roll", "--domain-id", std::to_string(domain_),
                               "--xml-profiles", IRPOS_LOOPBACK_PROFILE, "--no-dashboard"},
                              {});
  for (const fs::path& log : {service_log_, second_log}) {
    EXPECT_TRUE(waitForLog(log, "ANOTHER WRITER of rt/irpos/fix", 20s)) << readLog(log);
    EXPECT_TRUE(waitForLog(log, "ANOTHER WRITER of rt/irpos/status", 5s)) << readLog(log);
  }
  // Issue #12: reported by both within a second of both publishing (their start lines, which
  // come once the publisher exists; same clock, one machine).
  const auto first_up = lineTime(service_log_, "irpos-service ");
  const auto second_up = lineTime(second_log, "irpos-service ");
  ASSERT_TRUE(first_up && second_up) << readLog(service_log_) << readLog(second_log);
  for (const fs::path& log : {service_log_, second_log}) {
    const auto reported = lineTime(log, "ANOTHER WRITER of rt/irpos/fix");
    ASSERT_TRUE(reported.has_value()) << readLog(log);
    const double after = *reported - std::max(*first_up, *second_up);
    std::printf("%s reported the other writer %.3f s after both were up\n", log.filename().c_str(),
                after);
    EXPECT_LE(after, 1.0) << readLog(log);
  }
}

// A keystore of irpos-keystore with the v1 service's and bridge's enclaves.
class SecuredFixWriterTrust : public FixWriterTrust {
 protected:
  void SetUp() override {
    FixWriterTrust::SetUp();
    if (IsSkipped()) return;
    for (const std::string& args :
         {"create-keystore " + keystore_.string(),
          "create-enclave " + keystore_.string() + " /irpos/v1/service --role service --vehicle v1",
          "create-enclave " + keystore_.string() +
              " /irpos/v1/bridge --role bridge --vehicle v1"}) {
      const std::string cmd = std::string(IRPOS_KEYSTORE_TOOL) + " " + args + " >/dev/null";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    }
  }
  // ROS_SECURITY_* as a ROS 2 user sets them; the enclave is each binary's default
  // (/irpos/v1/service, /irpos/v1/bridge).
  std::vector<std::string> secured() const {
    return {"ROS_SECURITY_ENABLE=true", "ROS_SECURITY_STRATEGY=Enforce",
            "ROS_SECURITY_KEYSTORE=" + keystore_.string()};
  }
  fs::path enclave(const std::string& name) const { return keystore_ / "enclaves" / name; }

  const fs::path keystore_ = dir_.path() / "ks";
};

TEST_F(SecuredFixWriterTrust, SecuredServiceAndBridgeTalkAndAnUnsecuredIntruderIsNotHeard) {
  ChildProcess service = startService({"--vehicle", "v1"}, secured());
  ChildProcess bridge = startBridge({"--vehicle", "v1"}, secured());
  ASSERT_TRUE(waitForLog(bridge_log_, "trusting rt/v1/irpos/fix writer", 30s))
      << readLog(bridge_log_) << readLog(service_log_);
  Intruder intruder(domain_, dds::topicNames("irpos", "v1").fix);
  // Secured, the bridge never matches it: give discovery the time it takes unsecured.
  EXPECT_FALSE(intruder.waitMatched(5s)) << "a secured bridge matched an unsecured writer";
  intruder.writeFor(3s);
  stopCleanly(bridge, bridge_log_);

  const Bus bus = readBus(can_log_);
  EXPECT_GT(bus.positions, 50) << "the secured service's fixes must reach the bus";
  EXPECT_EQ(bus.intruder, 0) << bus.intruder << " of " << bus.positions
                             << " position frames carry the intruder's x = 10 m";
  const std::string log = readLog(bridge_log_);
  EXPECT_NE(log.find("DDS Security on (enclave /irpos/v1/bridge)"), std::string::npos) << log;
  EXPECT_NE(readLog(service_log_).find("DDS Security on (enclave /irpos/v1/service)"),
            std::string::npos)
      << readLog(service_log_);
  // Not even matched: authentication keeps it out before the trusted-writer lock is needed.
  EXPECT_EQ(occurrences(log, "REFUSING"), 0) << log;
  EXPECT_NE(log.find("0 refused from 0 other fix writers"), std::string::npos) << log;
  service.kill(SIGKILL);
}

// An expired certificate for the key of `enclave`, signed by the keystore's CA.
void writeExpiredCertificate(const fs::path& enclave, const fs::path& ca_dir) {
  const auto read_key = [](const fs::path& p) {
    FILE* f = std::fopen(p.c_str(), "r");
    EVP_PKEY* k = f ? PEM_read_PrivateKey(f, nullptr, nullptr, nullptr) : nullptr;
    if (f) std::fclose(f);
    return k;
  };
  EVP_PKEY* key = read_key(enclave / "key.pem");
  EVP_PKEY* ca_key = read_key(ca_dir / "private/ca.key.pem");
  ASSERT_TRUE(key && ca_key);
  FILE* ca_file = std::fopen((ca_dir / "public/ca.cert.pem").c_str(), "r");
  ASSERT_NE(ca_file, nullptr);
  X509* ca = PEM_read_X509(ca_file, nullptr, nullptr, nullptr);
  std::fclose(ca_file);
  X509* c = X509_new();
  X509_set_version(c, 2);
  ASN1_INTEGER_set(X509_get_serialNumber(c), 4242);
  X509_gmtime_adj(X509_getm_notBefore(c), -30L * 86400);
  X509_gmtime_adj(X509_getm_notAfter(c), -86400);
  X509_set_pubkey(c, key);
  X509_set_subject_name(c, X509_get_subject_name(ca));
  X509_set_issuer_name(c, X509_get_subject_name(ca));
  X509_sign(c, ca_key, EVP_sha256());
  fs::remove(enclave / "cert.pem");
  FILE* out = std::fopen((enclave / "cert.pem").c_str(), "w");
  ASSERT_NE(out, nullptr);
  PEM_write_X509(out, c);
  std::fclose(out);
  X509_free(c);
  X509_free(ca);
  EVP_PKEY_free(key);
  EVP_PKEY_free(ca_key);
}

// Both binaries, each bad enclave: exit 2 (bad configuration, no restart by systemd) within a
// few seconds, the problem named, no crash.
TEST_F(SecuredFixWriterTrust, BadEnclaveFilesStopBothBinariesWithExit2) {
  const fs::path service_dir = enclave("irpos/v1/service");
  const fs::path bridge_dir = enclave("irpos/v1/bridge");
  const auto expect_exit2 = [&](const std::string& what, const std::vector<std::string>& args,
                                const std::string& message) {
    for (const bool is_service : {true, false}) {
      ChildProcess p = is_service ? startService(args, secured()) : startBridge(args, secured());
      const fs::path& log = is_service ? service_log_ : bridge_log_;
      const auto status = p.waitExit(20s);
      ASSERT_TRUE(status) << what << ": still running\n" << readLog(log);
      EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 2)
          << what << ": wait status " << *status << "\n"
          << readLog(log);
      EXPECT_NE(readLog(log).find(message), std::string::npos)
          << what << ": wanted '" << message << "' in\n"
          << readLog(log);
    }
  };
  expect_exit2("unknown enclave", {"--vehicle", "v9"}, "enclave /irpos/v9/");
  expect_exit2("unknown enclave", {"--vehicle", "v9"},
               "not found (ROS_SECURITY_STRATEGY: Enforce)");

  fs::rename(service_dir / "permissions.p7s", dir_.path() / "service_permissions.p7s");
  fs::rename(bridge_dir / "permissions.p7s", dir_.path() / "bridge_permissions.p7s");
  expect_exit2("missing file", {"--vehicle", "v1"}, "missing file ");
  expect_exit2("missing file", {"--vehicle", "v1"}, "/permissions.p7s");
  fs::rename(dir_.path() / "service_permissions.p7s", service_dir / "permissions.p7s");
  fs::rename(dir_.path() / "bridge_permissions.p7s", bridge_dir / "permissions.p7s");

  for (const fs::path& d : {service_dir, bridge_dir}) {
    fs::copy_file(d / "cert.pem", d / "cert.pem.good");
  }
  writeExpiredCertificate(service_dir, keystore_);
  writeExpiredCertificate(bridge_dir, keystore_);
  expect_exit2("expired certificate", {"--vehicle", "v1"}, "/cert.pem expired on 20");
  for (const fs::path& d : {service_dir, bridge_dir}) {
    fs::remove(d / "cert.pem");
    fs::rename(d / "cert.pem.good", d / "cert.pem");
  }

  for (const fs::path& d : {service_dir, bridge_dir}) {
    fs::remove(d / "key.pem");
    std::ofstream(d / "key.pem") << "-----BEGIN PRIVATE KEY-----\ngarbage\n";
  }
  expect_exit2("unreadable key", {"--vehicle", "v1"}, "cannot read private key ");

  // The config key names the enclave too, and wins over the environment's default.
  const fs::path yaml = dir_.path() / "secured.yaml";
  std::ofstream(yaml) << "dds:\n  security: {enclave: /irpos/nobody}\n";
  expect_exit2("unknown enclave by config key", {"--config", yaml.string()},
               "enclave /irpos/nobody (dds.security.enclave): folder ");
}

}  // namespace
}  // namespace irpos::systest

int main(int argc, char** argv) {
  irpos::systest::g_netns_problem = irpos::testing::enterOwnNetworkNamespace();
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
