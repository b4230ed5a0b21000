// irpos-dds-echo must survive any sample on the domain: a Fix whose `detail` (or frame_id) is
// not valid UTF-8 made nlohmann's dump() throw type_error.316 and the monitor abort (issue #17,
// finding 2). A test participant writes such fixes; echo must print them (U+FFFD for the bad
// bytes) and exit 0 after --count.
#include <gtest/gtest.h>

#include <sstream>
#include <thread>

#include "irpos/testing/child_process.hpp"
#include "irpos/testing/dds_reader.hpp"
#include "irpos/testing/temp_dir.hpp"
#include "irpos_msgs/msg/FixPubSubTypes.h"
#include "logged_service.hpp"

namespace irpos::testing {
namespace {

TEST(EchoHostile, InvalidUtf8DetailIsPrintedNotFatal) {
  TempDir dir;
  const std::uint32_t domain = testDomain();
  Reader writer_side(domain);
  fdds::DataWriter* writer =
      writer_side.advertise(new irpos_msgs::msg::FixPubSubType(), "rt/irpos/fix");
  const auto log = dir.path() / "echo.log";
  ChildProcess echo = startLogged(log, IRPOS_ECHO_EXE,
                                  {"--domain-id", std::to_string(domain), "--xml-profiles",
                                   IRPOS_LOOPBACK_PROFILE, "--count", "3", "--timeout", "30"});
  irpos_msgs::msg::Fix bad;
  bad.detail(std::string("\xff\xfe not UTF-8 \xc3", 15));
  bad.header().frame_id(std::string("w\x80", 2));
  // Volatile QoS: write until echo has what it needs (or gave up).
  const auto until = Clock::now() + std::chrono::seconds(30);
  std::uint64_t sequence = 0;
  while (echo.running() && Clock::now() < until) {
    bad.frame_sequence(sequence++);
    writer->write(&bad);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const auto status = echo.waitExit(std::chrono::seconds(5));
  ASSERT_TRUE(status.has_value()) << readLog(log);
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << "wait status " << *status << "\n"
                                                               << readLog(log);
  const std::string out = readLog(log);
  EXPECT_NE(out.find("\"detail\":\"\xEF\xBF\xBD\xEF\xBF\xBD not UTF-8 \xEF\xBF\xBD\""),
            std::string::npos)
      << out;
}

// `--count 3` prints exactly three fixes even while they keep coming every millisecond: the
// listener went on printing until the participant was gone (9 lines for --count 5, seen in
// stop_signals.sh under load).
TEST(EchoCount, PrintsExactlyCountFixesWhileMoreArrive) {
  TempDir dir;
  const std::uint32_t domain = testDomain();
  Reader writer_side(domain);
  fdds::DataWriter* writer =
      writer_side.advertise(new irpos_msgs::msg::FixPubSubType(), "rt/irpos/fix");
  const auto log = dir.path() / "echo.log";
  ChildProcess echo = startLogged(log, IRPOS_ECHO_EXE,
                                  {"--domain-id", std::to_string(domain), "--xml-profiles",
                                   IRPOS_LOOPBACK_PROFILE, "--count", "3", "--timeout", "30"});
  irpos_msgs::msg::Fix fix;
  const auto until = Clock::now() + std::chrono::seconds(30);
  std::uint64_t sequence = 0;
  while (echo.running() && Clock::now() < until) {
    fix.frame_sequence(sequence++);
    writer->write(&fix);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const auto status = echo.waitExit(std::chrono::seconds(5));
  ASSERT_TRUE(status.has_value()) << readLog(log);
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << readLog(log);
  std::istringstream out(readLog(log));
  int fixes = 0;
  for (std::string line; std::getline(out, line);) fixes += line.rfind("{", 0) == 0 ? 1 : 0;
  EXPECT_EQ(fixes, 3) << readLog(log);
  std::printf("echo --count 3 printed %d fixes; %llu were written\n", fixes,
              static_cast<unsigned long long>(sequence));
}

}  // namespace
}  // namespace irpos::testing
