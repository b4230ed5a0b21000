// irpos-service as a child of a system test with its log in a file: started with stdout and
// stderr redirected, the dashboard's port read from its "listening" line, and stopped with
// SIGINT expecting a clean exit.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "irpos/testing/child_process.hpp"
#include "irpos/testing/temp_dir.hpp"

namespace irpos::testing {

inline std::string readLog(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `exe args...` with stdout and stderr into `log`. Through sh only for the redirection; exec
// keeps the pid, so signals reach the service itself.
inline ChildProcess startLogged(const std::filesystem::path& log, const std::string& exe,
                                const std::vector<std::string>& args) {
  std::vector<std::string> argv{"/bin/sh", "-c", "exec \"$0\" \"$@\" > '" + log.string() + "' 2>&1",
                                exe};
  argv.insert(argv.end(), args.begin(), args.end());
  return ChildProcess(argv);
}

// The port from "dashboard: listening on http(s)://127.0.0.1:PORT/" in the log, 0 if not there
// within `timeout`.
inline std::uint16_t waitForPort(const std::filesystem::path& log, std::chrono::seconds timeout) {
  const std::regex line(R"(dashboard: listening on https?://127\.0\.0\.1:([0-9]+)/)");
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    const std::string s = readLog(log);
    std::smatch m;
    if (std::regex_search(s, m, line)) return static_cast<std::uint16_t>(std::stoi(m[1]));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return 0;
}

// SIGINT, then exit code 0 within 5 s (a test failure with the log otherwise). Returns the
// seconds it took.
inline double stopCleanly(ChildProcess& service, const std::filesystem::path& log) {
  const auto t0 = std::chrono::steady_clock::now();
  service.kill(SIGINT);
  const auto exit_status = service.waitExit(std::chrono::seconds(5));
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(exit_status.has_value()) << "no exit within 5 s of SIGINT:\n" << readLog(log);
  if (exit_status) {
    EXPECT_TRUE(WIFEXITED(*exit_status) && WEXITSTATUS(*exit_status) == 0) << readLog(log);
  }
  return took;
}

}  // namespace irpos::testing
