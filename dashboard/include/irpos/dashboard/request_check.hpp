// What to do with one request, decided from the parsed request alone (no socket, no files, no
// state): the checks a hostile client meets (version, transfer coding, token, method, WebSocket
// key, ?fps=) and the route. A pure function, public so that a fuzzer (tests/fuzz) or a test can
// feed it any request Beast parses; the server's sessions answer what it decides.
#pragma once

#include <boost/beast/http.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace irpos::dashboard {

struct HostAllowList;  // host_check.hpp: the names Host and Origin may give

// A request as the server's sessions parse it.
using Request = boost::beast::http::request<boost::beast::http::string_body>;

// How a request proved the token.
enum class Auth { kRefused, kNotNeeded, kQuery, kHeaderOrCookie };

// Where a request goes.
enum class Route {
  kError,      // answer `status` with `message`, then close
  kWebSocket,  // GET /ws with a valid upgrade
  kFoxglove,   // GET /foxglove with a valid upgrade offering a Foxglove subprotocol
  kMjpeg,      // GET/HEAD /stream.mjpg at `fps`
  kSnapshot,   // GET/HEAD /snapshot.jpg
  kStatus,     // GET/HEAD /api/status
  kMetrics,    // GET/HEAD /metrics
  kStatic,     // GET/HEAD a file of the web root at `path` (the lookup may still give 404)
};

// What the server needs to decide (from DashboardOptions, where the defaults are).
struct RequestPolicy {
  std::string_view token;  // access token; empty: none needed
  double max_fps = 0;      // MJPEG rate cap, frames/s (> 0)
  // Names Host and Origin may give (host_check.hpp); null: not checked.
  const HostAllowList* hosts = nullptr;
};

struct Decision {
  Route route = Route::kError;
  boost::beast::http::status status = boost::beast::http::status::ok;  // kError: the answer
  std::string message;           // kError: the body, naming what is wrong
  Auth auth = Auth::kNotNeeded;  // how the token was proven (kRefused: 401)
  double fps = 0;                // kMjpeg: the client's rate, in [kMinFps, max_fps]
  std::string_view path;         // the target's path, still percent-encoded (into req)
  std::string_view subprotocol;  // kFoxglove: the subprotocol to answer with (static text)
};

// The slowest MJPEG rate a client may ask for (one part per 10 s), frames/s.
inline constexpr double kMinFps = 0.1;

Decision decide(const Request& req, const RequestPolicy& policy);

// `?fps=` as a rate: a finite decimal number > 0 (no spaces, hex, inf, nan), clamped to
// [kMinFps, max_fps]; nullopt for anything else.
std::optional<double> parseFps(std::string_view text, double max_fps);

// RFC 6455 4.2.1: the key is the base64 encoding of a 16-byte nonce (24 characters, "==").
bool isWebSocketKey(std::string_view key);

}  // namespace irpos::dashboard
