// libFuzzer target: the dashboard's request handling without a socket. Beast's request_parser
// with the session's limits (8 KiB header, 4 KiB body; HttpSession sets them the same way), then
// what HttpSession::handle does with a parsed request: the target split into path and query,
// percent-decoding, the query parameters (token, fps), the path sanitised and looked up in the
// web root, the token check (query, Authorization header, cookie). There is no pure
// "request -> response" entry point in the dashboard (the handler is a member of the socket
// session), so the private headers of dashboard/src are used; fuzz_dashboard_server covers the
// session itself. The input is the raw request bytes.
#include <boost/beast/core/error.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <cstddef>
#include <cstdint>
#include <string>

#include "irpos/dashboard/dashboard.hpp"
#include "responses.hpp"
#include "static_files.hpp"

namespace http = boost::beast::http;
using namespace irpos::dashboard;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const StaticFiles web(defaultWebRoot());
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
  const std::string_view target(req.target().data(), req.target().size());
  const Target t = splitTarget(target);
  (void)percentDecode(t.path);
  (void)percentDecode(t.query, true);
  (void)queryParam(t.query, "token");
  (void)queryParam(t.query, "fps");
  if (const auto rel = sanitizePath(t.path)) (void)mimeType(rel->filename().string());
  (void)web.find(t.path);
  (void)checkToken(req, t.query, "");
  (void)checkToken(req, t.query, "s3cret.token-1~");
  (void)boost::beast::websocket::is_upgrade(req);
  (void)textResponse(req, http::status::ok, "body", "text/plain");
  (void)errorResponse(req.version(), http::status::bad_request, "bad", !req.keep_alive());
  return 0;
}
