#include "irpos/dashboard/request_check.hpp"

#include <algorithm>
#include <boost/beast/websocket/rfc6455.hpp>
#include <cctype>
#include <charconv>
#include <cmath>

#include "host_check.hpp"
#include "irpos/dashboard/foxglove_protocol.hpp"
#include "responses.hpp"
#include "static_files.hpp"

namespace irpos::dashboard {
namespace {

namespace http = boost::beast::http;

bool isApiPath(std::string_view p) {
  return p == "/stream.mjpg" || p == "/snapshot.jpg" || p == "/ws" || p == "/foxglove" ||
         p == "/api/status" || p == "/metrics";
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

std::string_view sv(boost::beast::string_view s) {
  return {s.data(), s.size()};
}

Decision error(http::status status, std::string message) {
  Decision d;
  d.status = status;
  d.message = std::move(message);
  return d;
}

// Transfer-Encoding: only "chunked" is understood. RFC 9112 6.3: chunked not the final coding
// (e.g. "gzip") leaves the body length unknown, so 400; other codings before it, 501.
std::optional<Decision> checkTransferEncoding(const Request& req) {
  const auto field = req.find(http::field::transfer_encoding);
  if (field == req.end()) return std::nullopt;
  std::string_view list = sv(field->value());
  bool only_chunked = true;
  std::string_view last;
  while (!list.empty()) {
    const auto comma = list.find(',');
    const std::string_view coding = trim(list.substr(0, comma));
    list = comma == std::string_view::npos ? std::string_view{} : list.substr(comma + 1);
    if (coding.empty()) continue;
    if (!iequals(coding, "chunked")) only_chunked = false;
    last = coding;
  }
  if (!iequals(last, "chunked")) {
    return error(http::status::bad_request, "Transfer-Encoding: '" +
                                                std::string(sv(field->value())) +
                                                "': the last coding must be chunked");
  }
  if (!only_chunked) {
    return error(
        http::status::not_implemented,
        "Transfer-Encoding: '" + std::string(sv(field->value())) + "': only chunked is supported");
  }
  return std::nullopt;
}

}  // namespace

std::optional<double> parseFps(std::string_view text, double max_fps) {
  // from_chars takes "inf", "nan" and nothing else that is not decimal; refuse those here.
  if (text.empty() || !std::all_of(text.begin(), text.end(), [](char c) {
        return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' ||
               c == '+' || c == '-';
      })) {
    return std::nullopt;
  }
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  if (!std::isfinite(value) || !(value > 0)) return std::nullopt;
  return std::clamp(value, kMinFps, std::max(kMinFps, max_fps));
}

bool isWebSocketKey(std::string_view key) {
  constexpr std::string_view kAlphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  if (key.size() != 24 || key.substr(22) != "==") return false;
  for (std::size_t i = 0; i < 22; ++i) {
    if (kAlphabet.find(key[i]) == std::string_view::npos) return false;
  }
  // 16 bytes are 128 bits: the 22nd character carries 2 of them, its low 4 bits must be zero.
  return kAlphabet.find(key[21]) % 16 == 0;
}

Decision decide(const Request& req, const RequestPolicy& policy) {
  if (req.version() != 10 && req.version() != 11) {
    return error(http::status::bad_request, "HTTP/1.0 or HTTP/1.1 only");
  }
  if (auto refused = checkTransferEncoding(req)) return *std::move(refused);
  // Before the token: a rebinding page or another site learns nothing, token or not.
  if (policy.hosts != nullptr) {
    std::string why =
        hostProblem(*policy.hosts, sv(req[http::field::host]), sv(req[http::field::origin]));
    if (!why.empty()) return error(http::status::forbidden, std::move(why));
  }
  const Target t = splitTarget(sv(req.target()));
  const Auth auth = checkToken(req, t.query, policy.token);
  if (auth == Auth::kRefused) {
    Decision d =
        error(http::status::unauthorized, "access token needed: ?token= or Authorization: Bearer");
    d.auth = auth;
    return d;
  }
  const bool get = req.method() == http::verb::get;
  const bool head = req.method() == http::verb::head;
  if (!get && !head) {
    if (isApiPath(t.path) || sanitizePath(t.path)) {
      return error(http::status::method_not_allowed,
                   "method not allowed: " + std::string(sv(req.method_string())));
    }
    return error(http::status::bad_request, "path refused");
  }
  Decision d;
  d.auth = auth;
  d.path = t.path;
  if (t.path == "/ws" || t.path == "/foxglove") {
    if (!get || !boost::beast::websocket::is_upgrade(req)) {
      return error(http::status::upgrade_required, std::string(t.path) + " is a WebSocket");
    }
    if (!isWebSocketKey(sv(req[http::field::sec_websocket_key]))) {
      return error(http::status::bad_request,
                   "Sec-WebSocket-Key: must be the base64 encoding of 16 bytes");
    }
    d.route = Route::kWebSocket;
    if (t.path == "/foxglove") {
      const auto chosen = foxglove::chooseSubprotocol(sv(req[http::field::sec_websocket_protocol]));
      if (!chosen) {
        const std::string_view offered = sv(req[http::field::sec_websocket_protocol]);
        return error(http::status::bad_request,
                     "Sec-WebSocket-Protocol: /foxglove speaks foxglove.websocket.v1 or "
                     "foxglove.sdk.v1; the request offers '" +
                         std::string(offered.substr(0, 80)) + (offered.size() > 80 ? "...'" : "'"));
      }
      d.route = Route::kFoxglove;
      d.subprotocol = *chosen;
    }
  } else if (t.path == "/stream.mjpg") {
    d.fps = policy.max_fps;
    if (const auto q = queryParam(t.query, "fps")) {
      const auto fps = parseFps(*q, policy.max_fps);
      if (!fps) {
        return error(http::status::bad_request, "fps: '" + *q + "' must be a finite number > 0");
      }
      d.fps = *fps;
    }
    d.route = Route::kMjpeg;
  } else if (t.path == "/snapshot.jpg") {
    d.route = Route::kSnapshot;
  } else if (t.path == "/api/status") {
    d.route = Route::kStatus;
  } else if (t.path == "/metrics") {
    d.route = Route::kMetrics;
  } else {
    d.route = Route::kStatic;
  }
  return d;
}

}  // namespace irpos::dashboard
