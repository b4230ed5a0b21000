// libFuzzer target: the dashboard's request check without a socket. Beast's request_parser with
// the session's limits (8 KiB header, 4 KiB body; HttpSession sets them the same way), then
// dashboard::decide() (irpos/dashboard/request_check.hpp), the pure function that HttpSession
// asks what to do with a request: version, transfer coding, the target split into path and
// query, percent-decoding, the token (query, Authorization header, cookie), method, WebSocket
// key, ?fps=, route. Checked here: what it decides is consistent (an error is a 4xx/5xx with a
// message, an MJPEG rate is within [kMinFps, max_fps], the path lies inside the request's
// target). The static files and the sessions themselves: fuzz_dashboard_server. The input is
// the raw request bytes.
#include <boost/beast/core/error.hpp>
#include <boost/beast/http.hpp>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "irpos/dashboard/request_check.hpp"

namespace http = boost::beast::http;
using namespace irpos::dashboard;

namespace {

void check(const Request& req, const RequestPolicy& policy) {
  const Decision d = decide(req, policy);
  if (d.route == Route::kError) {
    if (static_cast<unsigned>(d.status) < 400 || d.message.empty()) std::abort();
    return;
  }
  if (d.status != http::status::ok || d.auth == Auth::kRefused) std::abort();
  if (!policy.token.empty() && d.auth == Auth::kNotNeeded) std::abort();
  if (d.route == Route::kMjpeg && !(d.fps >= kMinFps && d.fps <= policy.max_fps)) std::abort();
  const std::string_view target(req.target().data(), req.target().size());
  if (!d.path.empty() && (d.path.data() < target.data() ||
                          d.path.data() + d.path.size() > target.data() + target.size())) {
    std::abort();  // Decision::path points into the request
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  http::request_parser<http::string_body> parser;
  parser.header_limit(8192);
  parser.body_limit(4096);
  boost::beast::error_code ec;
  std::size_t offset = 0;
  while (!parser.is_done() && offset < size) {
    const std::size_t used = parser.put(boost::asio::buffer(data + offset, size - offset), ec);
    offset += used;
    if (ec == http::error::need_more && used == 0) break;
    if (ec && ec != http::error::need_more) return 0;
  }
  if (!parser.is_done()) {
    if (!parser.got_some()) return 0;  // put_eof() asserts that something was parsed
    parser.put_eof(ec);
    if (ec || !parser.is_done()) return 0;
  }
  const Request req = parser.release();
  check(req, {"", 15});
  check(req, {"s3cret.token-1~", 15});
  check(req, {"t", 2.5});
  return 0;
}
