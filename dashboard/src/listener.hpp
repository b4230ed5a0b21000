// Accepts connections (one strand each) and starts an HTTP session for each; over max_clients a
// connection gets a short 503 and is closed, so a flood cannot exhaust the service.
#pragma once

#include <memory>

#include "net.hpp"

namespace irpos::dashboard {

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  // Opens, binds and listens; throws DashboardError naming the address and the reason.
  Listener(asio::io_context& ioc, tcp::endpoint endpoint, std::shared_ptr<State> state);

  void run();
  tcp::endpoint endpoint() const;

 private:
  void doAccept();
  void onAccept(beast::error_code ec, tcp::socket socket);

  asio::io_context& ioc_;
  tcp::acceptor acceptor_;
  std::shared_ptr<State> state_;
};

}  // namespace irpos::dashboard
