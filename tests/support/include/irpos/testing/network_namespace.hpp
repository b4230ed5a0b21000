// A network namespace of the test process's own, so DDS discovery in it sees no other process on
// the machine (other test runs, other agents' DDS): lo only, brought up here.
#pragma once

#include <net/if.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace irpos::testing {

// Moves this process into a new network namespace with lo up; as root directly, otherwise inside
// a new user namespace. Call it while the process is still single-threaded (first in main):
// unshare(CLONE_NEWUSER) refuses a threaded process. "" on success, else why not (tests that need
// it skip with that reason).
inline std::string enterOwnNetworkNamespace() {
  if (unshare(CLONE_NEWNET) != 0 && unshare(CLONE_NEWUSER | CLONE_NEWNET) != 0) {
    return std::string("unshare: ") + std::strerror(errno);
  }
  const int s = socket(AF_INET, SOCK_DGRAM, 0);
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, "lo", IFNAMSIZ - 1);
  std::string problem;
  if (s < 0 || ioctl(s, SIOCGIFFLAGS, &ifr) != 0) {
    problem = std::string("SIOCGIFFLAGS lo: ") + std::strerror(errno);
  } else {
    ifr.ifr_flags = static_cast<short>(ifr.ifr_flags | IFF_UP);
    if (ioctl(s, SIOCSIFFLAGS, &ifr) != 0) {
      problem = std::string("lo up: ") + std::strerror(errno);
    }
  }
  if (s >= 0) close(s);
  return problem;
}

}  // namespace irpos::testing
