#include "responses.hpp"

#include <cstddef>

#include "static_files.hpp"

namespace irpos::dashboard {
namespace {

namespace http = boost::beast::http;
constexpr std::string_view kServer = "irpos-dashboard";
constexpr std::string_view kCookieName = "irpos_token";

bool sameSecret(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  }
  return diff == 0;
}

// The value of cookie `name` in a Cookie header ("a=1; irpos_token=x").
std::string_view cookieValue(std::string_view header, std::string_view name) {
  while (!header.empty()) {
    const auto semi = header.find(';');
    std::string_view item = header.substr(0, semi);
    header = semi == std::string_view::npos ? std::string_view{} : header.substr(semi + 1);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    if (item.size() > name.size() && item.substr(0, name.size()) == name &&
        item[name.size()] == '=') {
      return item.substr(name.size() + 1);
    }
  }
  return {};
}

}  // namespace

TextResponse textResponse(const Request& req, http::status status, std::string body,
                          std::string_view content_type) {
  TextResponse res{status, req.version()};
  res.set(http::field::server, bsv(kServer));
  res.set(http::field::content_type, bsv(content_type));
  res.set(http::field::cache_control, "no-store");
  res.keep_alive(req.keep_alive());
  const std::size_t size = body.size();
  if (req.method() != http::verb::head) res.body() = std::move(body);
  res.content_length(size);
  return res;
}

TextResponse errorResponse(unsigned version, http::status status, std::string_view message,
                           bool close) {
  TextResponse res{status, version};
  res.set(http::field::server, bsv(kServer));
  res.set(http::field::content_type, "text/plain; charset=utf-8");
  res.body() = std::string(message) + "\n";
  res.keep_alive(!close);
  res.prepare_payload();
  return res;
}

Auth checkToken(const Request& req, std::string_view query, std::string_view token) {
  if (token.empty()) return Auth::kNotNeeded;
  if (const auto q = queryParam(query, "token"); q && sameSecret(*q, token)) return Auth::kQuery;
  const auto authorization = req[http::field::authorization];
  constexpr std::string_view kBearer = "Bearer ";
  if (authorization.size() > kBearer.size() &&
      std::string_view(authorization.data(), kBearer.size()) == kBearer &&
      sameSecret(std::string_view(authorization.data() + kBearer.size(),
                                  authorization.size() - kBearer.size()),
                 token)) {
    return Auth::kHeaderOrCookie;
  }
  const auto cookie = req[http::field::cookie];
  const auto value = cookieValue(std::string_view(cookie.data(), cookie.size()), kCookieName);
  if (!value.empty() && sameSecret(value, token)) return Auth::kHeaderOrCookie;
  return Auth::kRefused;
}

std::string tokenCookie(std::string_view token, bool secure) {
  return std::string(kCookieName) + "=" + std::string(token) +
         "; Path=/; HttpOnly; SameSite=Strict" + (secure ? "; Secure" : "");
}

}  // namespace irpos::dashboard
