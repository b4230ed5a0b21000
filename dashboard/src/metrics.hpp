// The dashboard's counters (lock-free: the vision thread bumps them) and their Prometheus text
// exposition for GET /metrics.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include "irpos/vision/fix.hpp"
#include "messages.hpp"

namespace irpos::dashboard {

// Upper bounds of the processing-time histogram buckets, seconds (+Inf is implicit).
inline constexpr std::array<double, 12> kProcessingBucketsS{
    0.00005, 0.0001, 0.0002, 0.0005, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.5};
inline constexpr std::size_t kStatusCount = 9;  // vision::FixStatus values 0..8

class Metrics {
 public:
  // One processed frame (vision thread): its status and processing time.
  void countFix(vision::FixStatus status, double processing_s);

  std::uint64_t fixes(vision::FixStatus status) const;
  std::uint64_t frames() const { return frames_.load(std::memory_order_relaxed); }

  // Counters bumped by the other parts; names say what they count.
  std::atomic<std::uint64_t> frames_copied{0};           // frames copied for the encoder
  std::atomic<std::uint64_t> jpegs_encoded{0};           // annotated JPEGs made
  std::atomic<std::uint64_t> mjpeg_parts_sent{0};        // MJPEG parts written, all clients
  std::atomic<std::uint64_t> ws_messages_sent{0};        // WebSocket messages written
  std::atomic<std::uint64_t> ws_fixes_decimated{0};      // fix messages replaced before sending
  std::atomic<std::uint64_t> http_requests{0};           // HTTP requests read
  std::atomic<std::uint64_t> http_rejected{0};           // 4xx answers (bad, unknown, refused)
  std::atomic<std::uint64_t> clients_refused{0};         // requests answered 503: every slot busy
  std::atomic<std::uint64_t> clients_evicted{0};         // closed to make room (ConnectionTable)
  std::atomic<std::uint64_t> clients_timed_out{0};       // closed for idleness or a stalled write
  std::atomic<std::uint64_t> tls_handshakes_failed{0};   // TLS handshakes refused or broken off
  std::atomic<int> connections{0};                       // TCP connections open now
  std::atomic<int> mjpeg_clients{0};                     // MJPEG streams open now
  std::atomic<int> ws_clients{0};                        // WebSocket clients open now
  std::atomic<int> foxglove_clients{0};                  // Foxglove clients open now
  std::atomic<std::uint64_t> foxglove_messages_sent{0};  // Foxglove messages written
  std::atomic<std::uint64_t> foxglove_messages_dropped{0};   // replaced before sending
  std::atomic<std::uint64_t> foxglove_requests_rejected{0};  // client messages answered with
                                                             // an error or warning status

 private:
  std::atomic<std::uint64_t> frames_{0};
  std::array<std::atomic<std::uint64_t>, kStatusCount> by_status_{};
  std::array<std::atomic<std::uint64_t>, kProcessingBucketsS.size()> buckets_{};  // not cumulative
  std::atomic<std::uint64_t> processing_ns_sum_{0};
  friend std::string prometheusText(const Metrics& m, const StatusFigures& status);
};

// Prometheus text format 0.0.4: the service's figures (from `status`) and the counters above.
std::string prometheusText(const Metrics& m, const StatusFigures& status);

}  // namespace irpos::dashboard
