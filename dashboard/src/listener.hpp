// Accepts connections (one strand each) and starts an HTTP session for each (which enters the
// ConnectionTable). Out of file descriptors (EMFILE/ENFILE) it does not spin: it frees one
// (the oldest pending connection, else it takes the waiting connection with a reserve
// descriptor and closes it, so it does not hang in the backlog), logs at most once a second
// and accepts again after a back-off.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>

#include "net.hpp"

namespace irpos::dashboard {

// Raises the soft RLIMIT_NOFILE to the hard limit (capped at the kernel's nr_open): the
// default soft limit (1024 under systemd) is far below what the kernel allows a process that
// does not use select(). Logs the change; returns the soft limit now.
std::uint64_t raiseDescriptorLimit();

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  // Opens, binds and listens; throws DashboardError naming the address and the reason.
  Listener(asio::io_context& ioc, tcp::endpoint endpoint, std::shared_ptr<State> state);
  ~Listener();
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;

  void run();
  tcp::endpoint endpoint() const;

 private:
  void doAccept();
  void onAccept(beast::error_code ec, tcp::socket socket);
  // EMFILE/ENFILE and other accept errors: free a descriptor, log (rate-limited), back off.
  void onAcceptError(beast::error_code ec);
  void reopenReserve();

  asio::io_context& ioc_;
  tcp::acceptor acceptor_;
  asio::steady_timer backoff_timer_;  // armed while accepting is paused after an error
  std::shared_ptr<State> state_;
  int reserve_fd_ = -1;  // /dev/null, closed to accept-and-close when out of descriptors
  std::chrono::steady_clock::time_point last_log_{};  // last accept error logged
  std::uint64_t unlogged_errors_ = 0;                 // accept errors since then
};

}  // namespace irpos::dashboard
