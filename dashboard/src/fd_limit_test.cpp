// Out of file descriptors (issue 17): a dashboard in a child process whose RLIMIT_NOFILE runs
// out after a few connections. The accept loop must back off (not spin, not flood the log),
// connections waiting in the backlog must not hang, and it must recover; the start raises the
// soft limit to the hard one.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <fstream>
#include <sstream>

#include "hostile_client.hpp"
#include "test_server.hpp"

namespace irpos::dashboard::test {
namespace {

int openDescriptors() {
  int n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) ++n;
  return n - 1;  // the iterator's own
}

// CPU time (user + system) of a process, seconds.
double cpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string all((std::istreambuf_iterator<char>(in)), {});
  std::istringstream fields(all.substr(all.rfind(')') + 2));
  std::string f;
  double ticks = 0;
  for (int i = 0; i < 13 && fields >> f; ++i) {
    if (i == 11 || i == 12) ticks += std::stod(f);  // utime, stime
  }
  return ticks / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

// A dashboard in a forked child (stdout and stderr into `log`), its descriptor limit set to
// what it has open plus `spare`. Stopped (cleanly) by the destructor.
// Under UBSan (the ASan build) this test runs without the vptr check, which needs a descriptor
// for every vtable it has not seen yet: tests/sanitizers/ubsan_fd_limit.supp.
class LimitedServer {
 public:
  explicit LimitedServer(int spare)
      : log_(std::filesystem::temp_directory_path() /
             ("irpos_fd_limit_" + std::to_string(::getpid()) + ".log")) {
    int ready[2];
    int stop[2];
    EXPECT_EQ(::pipe(ready), 0);
    EXPECT_EQ(::pipe(stop), 0);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::close(ready[0]);
      ::close(stop[1]);
      const int out = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(out, 1);
      ::dup2(out, 2);
      ::close(out);
      {
        Server server;
        const auto n = static_cast<rlim_t>(openDescriptors() + spare);
        const rlimit limit{n, n};
        ::setrlimit(RLIMIT_NOFILE, &limit);
        const std::uint16_t port = server.port();
        if (::write(ready[1], &port, sizeof port) != sizeof port) ::_exit(3);
        char byte;
        while (::read(stop[0], &byte, 1) > 0) {
        }
      }
      ::_exit(0);
    }
    ::close(ready[1]);
    ::close(stop[0]);
    stop_ = stop[1];
    EXPECT_EQ(::read(ready[0], &port_, sizeof port_), static_cast<ssize_t>(sizeof port_));
    ::close(ready[0]);
  }
  ~LimitedServer() {
    ::close(stop_);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    std::filesystem::remove(log_);
  }
  pid_t pid() const { return pid_; }
  std::uint16_t port() const { return port_; }
  // Lines of the child's log containing `what`.
  int logLines(const std::string& what) const {
    std::ifstream in(log_);
    int n = 0;
    for (std::string line; std::getline(in, line);) n += line.find(what) != std::string::npos;
    return n;
  }
  std::string logText() const {
    std::ifstream in(log_);
    return {std::istreambuf_iterator<char>(in), {}};
  }

 private:
  std::filesystem::path log_;
  pid_t pid_ = -1;
  int stop_ = -1;
  std::uint16_t port_ = 0;
};

TEST(DashboardFdLimit, OutOfDescriptorsTheAcceptLoopBacksOffAndRecovers) {
  LimitedServer server(6);
  ASSERT_GT(server.port(), 0);
  // More connections than the server has descriptors: the rest wait in the listen backlog.
  std::vector<std::unique_ptr<IdleSocket>> held;
  for (int i = 0; i < 40; ++i) {
    held.push_back(std::make_unique<IdleSocket>(server.port(), "127.0.0.1"));
  }
  std::this_thread::sleep_for(500ms);
  const double cpu_before = cpuSeconds(server.pid());
  std::this_thread::sleep_for(2s);
  const double cpu = cpuSeconds(server.pid()) - cpu_before;
  EXPECT_LT(cpu, 0.4) << "the server used " << cpu << " s of CPU in 2 s out of descriptors";
  const int lines = server.logLines("dashboard: accept");
  EXPECT_GE(lines, 1) << "running out of descriptors was not logged:\n"
                      << server.logText().substr(0, 2000);
  EXPECT_LE(lines, 5) << "the log was flooded:\n" << server.logText().substr(0, 2000);

  // A client arriving now is answered or closed, not left waiting in the backlog.
  Connection late(server.port());
  ASSERT_FALSE(late.write("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n"));
  EXPECT_TRUE(late.closedWithin(6s)) << "a new connection hung";

  held.clear();  // the flood ends: the server serves again
  int status = 0;
  for (int attempt = 0; attempt < 60 && status != 200; ++attempt) {
    status = rawStatus(server.port(), "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
    if (status != 200) std::this_thread::sleep_for(100ms);
  }
  EXPECT_EQ(status, 200);
}

TEST(DashboardFdLimit, StartRaisesTheSoftLimitToTheHardLimit) {
  rlimit before{};
  ASSERT_EQ(::getrlimit(RLIMIT_NOFILE, &before), 0);
  if (before.rlim_max != RLIM_INFINITY && before.rlim_max <= 256) {
    GTEST_SKIP() << "hard limit " << before.rlim_max << ": nothing to raise to";
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    rlimit low = before;
    low.rlim_cur = 256;
    ::setrlimit(RLIMIT_NOFILE, &low);
    rlimit now{};
    {
      Server server;
      ::getrlimit(RLIMIT_NOFILE, &now);
    }
    // The hard limit, or the kernel's per-process maximum when the hard limit is unlimited.
    ::_exit(now.rlim_cur > 256 && (now.rlim_cur == now.rlim_max || now.rlim_cur >= 1024 * 1024)
                ? 0
                : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the soft limit stayed at 256";
}

}  // namespace
}  // namespace irpos::dashboard::test
