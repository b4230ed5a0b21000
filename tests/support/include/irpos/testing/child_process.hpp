// A child process of a test, killed with SIGKILL (its whole process group) and reaped
// in the destructor, so a failing assertion never leaves a service running.
#pragma once

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace irpos::testing {

class ChildProcess {
 public:
  // argv[0] is the executable path; extra_env ("NAME=value") is added to this process's env.
  explicit ChildProcess(const std::vector<std::string>& argv,
                        const std::vector<std::string>& extra_env = {}) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    std::vector<std::string> env_strings(extra_env);
    for (char** e = environ; *e != nullptr; ++e) env_strings.emplace_back(*e);
    std::vector<char*> env;  // extra_env first: getenv takes the first match
    for (auto& e : env_strings) env.push_back(e.data());
    env.push_back(nullptr);
    // fork + exec rather than posix_spawn, for two things done in the child before exec (both
    // async-signal-safe): its own process group, so kill() also reaches grandchildren (the
    // `fastdds` wrapper script runs the real server as one); and SIGKILL when this process dies,
    // so a test killed by the ctest TIMEOUT leaves nothing behind.
    const pid_t parent = getpid();
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("cannot fork for " + argv[0]);
    if (pid_ == 0) {
      setpgid(0, 0);
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) _exit(127);  // the parent died before prctl
      execve(args[0], args.data(), env.data());
      _exit(127);
    }
    setpgid(pid_, pid_);  // also here: no race with a kill() right after the fork
  }
  ~ChildProcess() { kill(SIGKILL); }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }

  // Sends `sig`; for SIGKILL also reaps the child (it cannot survive it).
  void kill(int sig) {
    if (exit_status_ || pid_ <= 0) return;
    ::kill(-pid_, sig);  // the whole group
    if (sig == SIGKILL) waitExit(std::chrono::seconds(5));
  }

  // The raw wait status once the child has ended, waiting at most `timeout`.
  std::optional<int> waitExit(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (!exit_status_) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exit_status_ = status;
        break;
      }
      if (std::chrono::steady_clock::now() > until) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return exit_status_;
  }
  bool running() { return !waitExit(std::chrono::milliseconds(0)); }

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_status_;
};

// The repo's service/dds/profiles/loopback.xml (a default participant profile: UDPv4 bound to lo
// only, no shared memory, unicast discovery to 127.0.0.1), read from the file so the tests use
// what users get. With `initial_peers` false its <initialPeersList> is cut out (discovery-server
// clients need no peers). irpos-service loads it with --xml-profiles.
inline std::string loopbackProfileXml(bool initial_peers = true) {
  std::ifstream in(IRPOS_LOOPBACK_PROFILE);
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (xml.empty()) throw std::runtime_error("cannot read " + std::string(IRPOS_LOOPBACK_PROFILE));
  if (!initial_peers) {
    const std::size_t from = xml.find("<builtin><initialPeersList>");
    const std::string end_tag = "</initialPeersList></builtin>";
    const std::size_t to = xml.find(end_tag);
    if (from == std::string::npos || to == std::string::npos) {
      throw std::runtime_error(std::string(IRPOS_LOOPBACK_PROFILE) + " has no initialPeersList");
    }
    xml.erase(from, to + end_tag.size() - from);
  }
  return xml;
}

inline std::string writeFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace irpos::testing
