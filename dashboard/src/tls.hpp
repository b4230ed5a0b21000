// HTTPS and WSS (issue #12): the TLS context made from dashboard.tls_cert / dashboard.tls_key,
// checked once at start so that a bad file is a named configuration error, not a browser's
// vague "connection reset" later. The sessions are templates over the two stream types below.
#pragma once

// Boost 1.74 asio/awaitable.hpp uses std::exchange without including <utility> (GCC 12):
// it must come first.
// clang-format off
#include <utility>
// clang-format on

#include <boost/asio/ssl/context.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/ssl/ssl_stream.hpp>
#include <chrono>
#include <memory>
#include <string>

namespace irpos::dashboard {

using PlainStream = boost::beast::tcp_stream;                          // HTTP, WS
using TlsStream = boost::beast::ssl_stream<boost::beast::tcp_stream>;  // HTTPS, WSS

// The first problem with a certificate and its key at `now`, or "" when they can serve TLS:
// a missing or unreadable file, a file that is not a PEM certificate (chain) or an unencrypted
// PEM private key, a certificate expired or not yet valid, a key that does not belong to the
// certificate. Each message starts with the config key and names the file (and the date).
std::string tlsProblem(const std::string& cert_file, const std::string& key_file,
                       std::chrono::system_clock::time_point now);

// A TLS 1.2+ server context on the two files; throws DashboardConfigError with tlsProblem().
std::shared_ptr<boost::asio::ssl::context> makeTlsContext(const std::string& cert_file,
                                                          const std::string& key_file);

}  // namespace irpos::dashboard
