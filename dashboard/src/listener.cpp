#include "listener.hpp"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>

#include "http_session.hpp"

namespace irpos::dashboard {
namespace {

// How long accepting pauses after an error: out of descriptors, one is freed per pause.
constexpr std::chrono::milliseconds kAcceptBackoff{100};
constexpr std::chrono::seconds kLogEvery{1};

bool outOfDescriptors(const beast::error_code& ec) {
  return ec == asio::error::no_descriptors || ec.value() == ENFILE ||
         ec == asio::error::no_buffer_space || ec == asio::error::no_memory;
}

}  // namespace

std::uint64_t raiseDescriptorLimit() {
  rlimit limit{};
  if (::getrlimit(RLIMIT_NOFILE, &limit) != 0) return 0;
  rlim_t target = limit.rlim_max;
  if (target == RLIM_INFINITY) {
    std::ifstream in("/proc/sys/fs/nr_open");
    unsigned long long nr_open = 1024 * 1024;
    in >> nr_open;
    target = static_cast<rlim_t>(nr_open);
  }
  if (limit.rlim_cur != RLIM_INFINITY && limit.rlim_cur < target) {
    const rlim_t before = limit.rlim_cur;
    limit.rlim_cur = target;
    if (::setrlimit(RLIMIT_NOFILE, &limit) == 0) {
      spdlog::info("dashboard: descriptor limit (RLIMIT_NOFILE) raised from {} to {}", before,
                   target);
    } else {
      limit.rlim_cur = before;
    }
  }
  return limit.rlim_cur;
}

Listener::Listener(asio::io_context& ioc, tcp::endpoint endpoint, std::shared_ptr<State> state)
    : ioc_(ioc),
      acceptor_(asio::make_strand(ioc)),
      backoff_timer_(acceptor_.get_executor()),
      state_(std::move(state)) {
  const std::string where = endpoint.address().to_string() + ":" + std::to_string(endpoint.port());
  beast::error_code ec;
  const auto check = [&](const char* what) {
    if (ec)
      throw DashboardError("dashboard: cannot " + std::string(what) + " " + where + ": " +
                           ec.message());
  };
  acceptor_.open(endpoint.protocol(), ec);
  check("open");
  acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
  check("set SO_REUSEADDR on");
  acceptor_.bind(endpoint, ec);
  check("bind");
  acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  check("listen on");
  reopenReserve();
}

Listener::~Listener() {
  if (reserve_fd_ >= 0) ::close(reserve_fd_);
}

void Listener::reopenReserve() {
  if (reserve_fd_ < 0) reserve_fd_ = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
}

tcp::endpoint Listener::endpoint() const {
  beast::error_code ec;
  return acceptor_.local_endpoint(ec);
}

void Listener::run() {
  doAccept();
}

void Listener::doAccept() {
  acceptor_.async_accept(asio::make_strand(ioc_),
                         beast::bind_front_handler(&Listener::onAccept, shared_from_this()));
}

void Listener::onAccept(beast::error_code ec, tcp::socket socket) {
  if (ec == asio::error::operation_aborted) return;  // closed
  if (ec) return onAcceptError(ec);
  reopenReserve();  // if an earlier shortage left it closed
  socket.set_option(tcp::no_delay(true), ec);
  if (state_->options.socket_send_buffer > 0) {
    socket.set_option(asio::socket_base::send_buffer_size(state_->options.socket_send_buffer), ec);
  }
  std::make_shared<HttpSession<PlainStream>>(PlainStream(std::move(socket)), state_)->run();
  doAccept();
}

void Listener::onAcceptError(beast::error_code ec) {
  std::string action = "accepting again in 100 ms";
  if (outOfDescriptors(ec)) {
    if (auto oldest = state_->connections.evictOldestPending()) {
      oldest->evict();  // an unauthenticated connection gives its descriptor up
      state_->metrics.clients_evicted.fetch_add(1);
      action = "closed the oldest pending connection; " + action;
    } else if (reserve_fd_ >= 0) {
      // Nothing of ours to free: the reserve descriptor takes the waiting connection, which is
      // closed at once (the client sees a close, not a hang), then the reserve is reopened.
      ::close(reserve_fd_);
      reserve_fd_ = -1;
      const int fd = ::accept4(acceptor_.native_handle(), nullptr, nullptr, SOCK_CLOEXEC);
      if (fd >= 0) {
        ::close(fd);
        state_->metrics.clients_refused.fetch_add(1);
        action = "closed a waiting connection; " + action;
      }
      reopenReserve();
    }
  }
  ++unlogged_errors_;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_log_ >= kLogEvery) {
    rlimit limit{};
    ::getrlimit(RLIMIT_NOFILE, &limit);
    spdlog::warn("dashboard: accept: {} ({} time(s) in the last second, descriptor limit {}); {}",
                 ec.message(), unlogged_errors_, static_cast<std::uint64_t>(limit.rlim_cur),
                 action);
    last_log_ = now;
    unlogged_errors_ = 0;
  }
  backoff_timer_.expires_after(kAcceptBackoff);
  backoff_timer_.async_wait([self = shared_from_this()](beast::error_code wait_ec) {
    if (!wait_ec) self->doAccept();
  });
}

}  // namespace irpos::dashboard
