// The dashboard server embedded in irpos-service: Boost.Beast HTTP/1.1 + WebSocket on Asio.
//   GET /               the page and its static files (from the web root)
//   GET /stream.mjpg    annotated frames as multipart/x-mixed-replace (?fps= caps the rate)
//   GET /snapshot.jpg   one annotated frame
//   GET /ws             WebSocket: hello, every fix (decimated per client), status at 1 Hz
//   GET /foxglove       WebSocket, Foxglove protocol: the channels of irpos/channels
//                       (foxglove_session.hpp, docs/foxglove.md)
//   GET /api/status     the status message as JSON
//   GET /metrics        Prometheus text
// No DDS participant here (the Foxglove channels use the DDS types' CDR only): the service hands
// frames and status in through publish()/publishStatus() (see DashboardSink), and the CAN bridge's
// health through setCanStatus(). dashboard/README.md has the message formats and limits.
#pragma once

#include <Eigen/Core>
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "irpos/app/config.hpp"
#include "irpos/app/source.hpp"
#include "irpos/app/stats.hpp"
#include "irpos/channels/channels.hpp"
#include "irpos/vision/blobs.hpp"
#include "irpos/vision/fix.hpp"

namespace irpos::dashboard {

// The settings the config file also has (app::DashboardSettings: address, port, token, clients,
// web root, rate, quality) take its defaults: they are written once, there.
struct DashboardOptions {
  // IP address to bind; beyond loopback is an explicit choice
  std::string address = app::DashboardSettings{}.address;
  // TCP port; 0: an ephemeral port (see Dashboard::port())
  std::uint16_t port = static_cast<std::uint16_t>(app::DashboardSettings{}.port);
  std::string token;  // access token; empty: none (every request allowed)
  // HTTPS and WSS (issue #12): PEM certificate (chain) and its unencrypted PEM private key;
  // both empty: plain HTTP. Checked at start (DashboardConfigError).
  std::string tls_cert;
  std::string tls_key;
  // With TLS, a plain HTTP request on the port gets 308 to the https:// URL (true) or 400
  // naming it (false); either closes the connection. The Host header is checked first.
  bool tls_redirect_http = app::DashboardSettings{}.tls_redirect_http;
  // Host names (besides localhost, 127.0.0.1, ::1 and `address`) the Host and Origin headers
  // may give; others get 403 (DNS rebinding, cross-site WebSockets). host_check.hpp.
  std::vector<std::string> allowed_hosts;
  // Client slots: connections with an authorised request (streams, keep-alive); a request
  // finding all busy gets 503 (idle ones are evicted).
  int max_clients = app::DashboardSettings{}.max_clients;
  int max_pending = 32;  // connections without an authorised request yet; over it the oldest
                         // is closed (they hold no client slot)
  // The same, per remote IP address: as many as client slots (16 viewers behind a NAT).
  int max_pending_per_address = app::DashboardSettings{}.max_clients;
  std::string web_root;  // folder of the page; empty: defaultWebRoot()
  // MJPEG rate cap per client (and the encoder's), frames/s
  double max_fps = app::DashboardSettings{}.max_fps;
  int jpeg_quality = app::DashboardSettings{}.jpeg_quality;  // cv::IMWRITE_JPEG_QUALITY, 1..100
  int io_threads = 1;  // threads running the sessions (each session on a strand)
  std::chrono::milliseconds header_timeout{5000};  // a connection's first request must be
                                                   // read whole within this (slow clients)
  std::chrono::milliseconds idle_timeout{30000};   // keep-alive: the next request within this
  std::chrono::milliseconds write_timeout{10000};  // any write not done by then closes the client
  std::chrono::milliseconds snapshot_wait{2000};   // /snapshot.jpg waits this long for a frame
  std::chrono::milliseconds status_period{1000};   // WebSocket status message period
  std::size_t header_limit = 8192;                 // request header bytes; more gets 431
  std::size_t body_limit = 4096;                   // request body bytes; more gets 413
  std::size_t ws_message_limit = 4096;             // bytes of a message from a WebSocket client
  int ws_unacked_limit = 4096;  // WebSocket: a message is written only while the socket holds
                                // at most this many unacknowledged bytes (SIOCOUTQ), bytes
  int socket_send_buffer = 0;   // SO_SNDBUF of client sockets, bytes; 0: the kernel's autotuning
                                // (a stuck client holds at most this much kernel memory then)
};

// What the page needs to draw the scene; sent once per WebSocket client ("hello").
struct SceneInfo {
  std::string version;                      // irpos version
  std::string source;                       // frame source URI, e.g. "sim:figure_eight"
  bool simulator = false;                   // the source is the simulator (truth available)
  int width_px = 0;                         // camera image width, pixels
  int height_px = 0;                        // camera image height, pixels
  std::array<Eigen::Vector3d, 3> leds_m{};  // LEDs in the world frame, image order A, B, C
                                            // (right, front, left), metres
  Eigen::Vector3d volume_min_m = Eigen::Vector3d::Zero();  // flight volume, world frame, metres
  Eigen::Vector3d volume_max_m = Eigen::Vector3d::Zero();
  // The Foxglove channels' frames, mounting and LED sets (channels::contextFor).
  channels::Context channels;
};

// One processed frame, borrowed for the publish() call only.
struct FrameView {
  const cv::Mat& image;                      // the frame (8-bit mono or BGR)
  const vision::Fix& fix;                    // its fix, valid or not
  const std::vector<vision::Blob>& blobs;    // every blob found
  std::int64_t system_stamp_ns = 0;          // capture time, system clock, ns since the epoch
  const Eigen::Vector3d* truth_m = nullptr;  // true camera position (simulator), or nullptr
};

// The CAN bridge's health as the dashboard shows it (irpos-service fills it from DDS).
struct CanStatus {
  std::string state;             // e.g. "ok", "stale", "down"
  std::uint64_t sent = 0;        // fixes sent on the bus
  std::uint64_t dropped = 0;     // fixes dropped (queue full)
  std::uint64_t errors = 0;      // write errors and error frames
  std::uint64_t reconnects = 0;  // CAN socket reopenings
  std::string interface_name;    // e.g. "can0"
  std::string last_error;        // the bridge's last error, empty if none
  // Fix writers (one trusted, issue #12): "none", "trusted", "conflict" (others refused).
  std::string writer_state;
  std::uint64_t refused = 0;          // samples of other writers refused by the bridge
  std::uint32_t foreign_writers = 0;  // other writers of the fix matched now
  // Together every fix that reached the bridge over DDS (the soak's "every fix published").
  std::uint64_t received = 0;  // fixes taken from the bridge's latest-wins slot to send
  std::uint64_t skipped = 0;   // fixes a newer one replaced in that slot before they were taken
};

// Cannot bind, bad address, no web root: the message says which.
class DashboardError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A bad setting (TLS certificate or key): the message starts with the config key; the
// service exits 2 on it.
class DashboardConfigError : public DashboardError {
 public:
  using DashboardError::DashboardError;
};

// The installed share folder (<exe>/../share/irpos/dashboard/web) if it exists, else the
// source tree's dashboard/web (compile definition).
std::string defaultWebRoot();

class Dashboard {
 public:
  // Binds and starts serving; logs "dashboard: listening on http(s)://ADDRESS:PORT/". Throws
  // DashboardError (DashboardConfigError for a bad TLS certificate or key).
  Dashboard(DashboardOptions options, SceneInfo scene);
  ~Dashboard();
  Dashboard(const Dashboard&) = delete;
  Dashboard& operator=(const Dashboard&) = delete;

  // Closes every connection and joins the threads (idempotent; the destructor calls it).
  void stop();

  std::uint16_t port() const;  // the bound port
  std::string url() const;     // http://ADDRESS:PORT/, https:// with TLS

  // From the vision thread: counts the fix and hands it to the WebSocket clients; copies the
  // image only when someone watches and the encoder is due. Never blocks on a client.
  void publish(const FrameView& frame);
  // From the status thread: the service's figures for the status message.
  void publishStatus(const app::StatsSnapshot& stats, const app::SourceStatus& source);
  // From any thread; nullopt: no CAN bridge ("can": null). The age is counted from this call.
  void setCanStatus(std::optional<CanStatus> status);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace irpos::dashboard
