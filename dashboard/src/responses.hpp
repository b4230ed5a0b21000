// Small builders for the HTTP answers, and the access-token check.
#pragma once

#include <boost/beast/http.hpp>
#include <string>
#include <string_view>

#include "irpos/dashboard/request_check.hpp"  // Request, Auth

namespace irpos::dashboard {

using TextResponse = boost::beast::http::response<boost::beast::http::string_body>;

// Beast 1.74's string_view is Boost's, not std's.
inline boost::beast::string_view bsv(std::string_view s) {
  return {s.data(), s.size()};
}

// A response with `body` (omitted for HEAD, Content-Length kept) and the common headers.
TextResponse textResponse(const Request& req, boost::beast::http::status status, std::string body,
                          std::string_view content_type);
// A plain-text error; `close` adds "Connection: close".
TextResponse errorResponse(unsigned version, boost::beast::http::status status,
                           std::string_view message, bool close);

// `?token=`, `Authorization: Bearer TOKEN` or the cookie irpos_token (set after a ?token= page
// load, so the page's own requests pass). Constant-time comparison.
Auth checkToken(const Request& req, std::string_view query, std::string_view token);
// The Set-Cookie value that remembers the token for the page's further requests; `secure`
// (HTTPS): the browser never sends it over plain HTTP.
std::string tokenCookie(std::string_view token, bool secure = false);

}  // namespace irpos::dashboard
