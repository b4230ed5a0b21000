#include "irpos/common/stop_signals.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>
#include <initializer_list>

namespace irpos::common {
namespace {

TEST(StopSignals, PipeWithoutReaderIsAnErrorNotADeath) {
  blockStopSignals();
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  close(fds[0]);  // the reader went away
  EXPECT_EQ(write(fds[1], "x", 1), -1);
  EXPECT_EQ(errno, EPIPE);
  close(fds[1]);
}

TEST(StopSignals, EachStopSignalWaitsForSigwait) {
  const sigset_t set = blockStopSignals();
  for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2}) {
    SCOPED_TRACE(sig);
    EXPECT_EQ(sigismember(&set, sig), 1);
    ASSERT_EQ(raise(sig), 0);  // blocked: pending, not delivered (it would kill the test)
    const timespec none{0, 0};
    EXPECT_EQ(sigtimedwait(&set, nullptr, &none), sig);
  }
}

}  // namespace
}  // namespace irpos::common
