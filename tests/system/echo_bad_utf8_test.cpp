// irpos-dds-echo must survive any sample on the domain: a Fix whose `detail` (or frame_id) is
// not valid UTF-8 made nlohmann's dump() throw type_error.316 and the monitor abort (issue #17,
// finding 2). A test participant writes such fixes; echo must print them (U+FFFD for the bad
// bytes) and exit 0 after --count.
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <sstream>
#include <thread>

#include "irpos/testing/child_process.hpp"
#include "irpos/testing/dds_reader.hpp"
#include "irpos/testing/temp_dir.hpp"
#include "irpos_msgs/msg/FixPubSubTypes.h"
#include "logged_service.hpp"

namespace irpos::testing {
namespace {

// irpos-dds-echo --count 3 on a domain of this test, fed by a test writer of rt/irpos/fix.
struct EchoRun {
  // Writes `fix` (frame_sequence counting up) every `period` until echo exits (volatile QoS:
  // what it gets is what arrives while it runs), at most 30 s; the exit status, if it exited.
  std::optional<int> feed(irpos_msgs::msg::Fix fix, std::chrono::milliseconds period) {
    ChildProcess echo = startLogged(log, IRPOS_ECHO_EXE,
                                    {"--domain-id", std::to_string(domain), "--xml-profiles",
                                     IRPOS_LOOPBACK_PROFILE, "--count", "3", "--timeout", "30"});
    const auto until = Clock::now() + std::chrono::seconds(30);
    while (echo.running() && Clock::now() < until) {
      fix.frame_sequence(written++);
      writer->write(&fix);
      std::this_thread::sleep_for(period);
    }
    return echo.waitExit(std::chrono::seconds(5));
  }
  TempDir dir;
  std::uint32_t domain = testDomain();
  Reader writer_side{domain};
  fdds::DataWriter* writer =
      writer_side.advertise(new irpos_msgs::msg::FixPubSubType(), "rt/irpos/fix");
  std::filesystem::path log = dir.path() / "echo.log";
  std::uint64_t written = 0;
};

TEST(EchoHostile, InvalidUtf8DetailIsPrintedNotFatal) {
  EchoRun run;
  irpos_msgs::msg::Fix bad;
  bad.detail(std::string("\xff\xfe not UTF-8 \xc3", 15));
  bad.header().frame_id(std::string("w\x80", 2));
  const auto status = run.feed(bad, std::chrono::milliseconds(100));
  ASSERT_TRUE(status.has_value()) << readLog(run.log);
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << "wait status " << *status << "\n"
                                                               << readLog(run.log);
  const std::string out = readLog(run.log);
  EXPECT_NE(out.find("\"detail\":\"\xEF\xBF\xBD\xEF\xBF\xBD not UTF-8 \xEF\xBF\xBD\""),
            std::string::npos)
      << out;
}

// `--count 3` prints exactly three fixes even while they keep coming every millisecond: the
// listener went on printing until the participant was gone (9 lines for --count 5, seen in
// stop_signals.sh under load).
TEST(EchoCount, PrintsExactlyCountFixesWhileMoreArrive) {
  EchoRun run;
  const auto status = run.feed(irpos_msgs::msg::Fix{}, std::chrono::milliseconds(1));
  ASSERT_TRUE(status.has_value()) << readLog(run.log);
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << readLog(run.log);
  std::istringstream out(readLog(run.log));
  int fixes = 0;
  for (std::string line; std::getline(out, line);) fixes += line.rfind("{", 0) == 0 ? 1 : 0;
  EXPECT_EQ(fixes, 3) << readLog(run.log);
  std::printf("echo --count 3 printed %d fixes; %llu were written\n", fixes,
              static_cast<unsigned long long>(run.written));
}

}  // namespace
}  // namespace irpos::testing
