#include "metrics.hpp"

#include <cmath>
#include <sstream>

namespace irpos::dashboard {
namespace {

void family(std::ostringstream& out, const char* name, const char* type, const char* help) {
  out << "# HELP " << name << ' ' << help << "\n# TYPE " << name << ' ' << type << '\n';
}

template <class T>
void sample(std::ostringstream& out, const char* name, const char* type, const char* help,
            T value) {
  family(out, name, type, help);
  out << name << ' ' << value << '\n';
}

}  // namespace

void Metrics::countFix(vision::FixStatus status, double processing_s) {
  frames_.fetch_add(1, std::memory_order_relaxed);
  const auto code = static_cast<std::size_t>(status);
  if (code < kStatusCount) by_status_[code].fetch_add(1, std::memory_order_relaxed);
  if (!(processing_s >= 0) || !std::isfinite(processing_s)) return;
  processing_ns_sum_.fetch_add(static_cast<std::uint64_t>(processing_s * 1e9),
                               std::memory_order_relaxed);
  for (std::size_t i = 0; i < kProcessingBucketsS.size(); ++i) {
    if (processing_s <= kProcessingBucketsS[i]) {
      buckets_[i].fetch_add(1, std::memory_order_relaxed);
      return;
    }
  }
  // Above the last bound: only in +Inf (= frames_ with a time).
}

std::uint64_t Metrics::fixes(vision::FixStatus status) const {
  const auto code = static_cast<std::size_t>(status);
  return code < kStatusCount ? by_status_[code].load(std::memory_order_relaxed) : 0;
}

std::string prometheusText(const Metrics& m, const StatusFigures& s) {
  std::ostringstream out;
  out.precision(12);
  const auto r = std::memory_order_relaxed;
  sample(out, "irpos_frames_in_total", "counter", "Frames from the source.", s.stats.frames_in);
  sample(out, "irpos_frames_processed_total", "counter", "Frames through the vision pipeline.",
         s.stats.frames_out);
  sample(out, "irpos_frames_dropped_total", "counter",
         "Frames replaced in the latest-frame slot before processing.", s.stats.dropped);
  sample(out, "irpos_recorder_frames_written_total", "counter",
         "Frames recorded (--record; 0 without a recording).", s.stats.recorder.written);
  sample(out, "irpos_recorder_frames_dropped_total", "counter",
         "Frames not recorded because the recorder's queue was full (disk too slow).",
         s.stats.recorder.dropped);
  sample(out, "irpos_fps_in", "gauge", "Source frame rate, frames per second.", s.stats.fps_in);
  sample(out, "irpos_fps_out", "gauge", "Processed frame rate, frames per second.",
         s.stats.fps_out);
  sample(out, "irpos_uptime_seconds", "gauge", "Service uptime.", s.stats.uptime_s);

  family(out, "irpos_fixes_total", "counter", "Fixes seen by the dashboard, by status.");
  for (std::size_t i = 0; i < kStatusCount; ++i) {
    out << "irpos_fixes_total{status=\"" << statusName(static_cast<vision::FixStatus>(i)) << "\"} "
        << m.by_status_[i].load(r) << '\n';
  }

  family(out, "irpos_processing_seconds", "histogram", "Vision pipeline time per frame.");
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i < kProcessingBucketsS.size(); ++i) {
    cumulative += m.buckets_[i].load(r);
    out << "irpos_processing_seconds_bucket{le=\"" << kProcessingBucketsS[i] << "\"} " << cumulative
        << '\n';
  }
  const std::uint64_t count = m.frames_.load(r);
  out << "irpos_processing_seconds_bucket{le=\"+Inf\"} " << count << '\n';
  out << "irpos_processing_seconds_sum " << static_cast<double>(m.processing_ns_sum_.load(r)) * 1e-9
      << '\n';
  out << "irpos_processing_seconds_count " << count << '\n';

  family(out, "irpos_dashboard_clients", "gauge", "Dashboard clients connected now, by kind.");
  out << "irpos_dashboard_clients{kind=\"mjpeg\"} " << m.mjpeg_clients.load(r) << '\n';
  out << "irpos_dashboard_clients{kind=\"ws\"} " << m.ws_clients.load(r) << '\n';
  out << "irpos_dashboard_clients{kind=\"foxglove\"} " << m.foxglove_clients.load(r) << '\n';
  out << "irpos_dashboard_clients{kind=\"tcp\"} " << m.connections.load(r) << '\n';
  sample(out, "irpos_dashboard_frames_copied_total", "counter",
         "Frames copied for the JPEG encoder.", m.frames_copied.load(r));
  sample(out, "irpos_dashboard_jpegs_encoded_total", "counter", "Annotated JPEGs encoded.",
         m.jpegs_encoded.load(r));
  sample(out, "irpos_dashboard_mjpeg_parts_sent_total", "counter",
         "MJPEG parts written, all clients.", m.mjpeg_parts_sent.load(r));
  sample(out, "irpos_dashboard_ws_messages_sent_total", "counter",
         "WebSocket messages written, all clients.", m.ws_messages_sent.load(r));
  sample(out, "irpos_dashboard_ws_fixes_dropped_total", "counter",
         "Fix messages replaced by a newer one before a slow client took them.",
         m.ws_fixes_decimated.load(r));
  sample(out, "irpos_dashboard_foxglove_messages_sent_total", "counter",
         "Foxglove messages written (data and control), all clients.",
         m.foxglove_messages_sent.load(r));
  sample(out, "irpos_dashboard_foxglove_messages_dropped_total", "counter",
         "Foxglove channel messages replaced by a newer one before a slow client took them.",
         m.foxglove_messages_dropped.load(r));
  sample(out, "irpos_dashboard_foxglove_requests_rejected_total", "counter",
         "Foxglove client messages answered with an error or warning status.",
         m.foxglove_requests_rejected.load(r));
  sample(out, "irpos_dashboard_http_requests_total", "counter", "HTTP requests read.",
         m.http_requests.load(r));
  sample(out, "irpos_dashboard_http_rejected_total", "counter", "HTTP requests answered 4xx.",
         m.http_rejected.load(r));
  sample(out, "irpos_dashboard_clients_refused_total", "counter",
         "Requests refused with 503: every client slot busy.", m.clients_refused.load(r));
  sample(out, "irpos_dashboard_clients_evicted_total", "counter",
         "Connections closed to make room: pending over a limit, idle keep-alive clients.",
         m.clients_evicted.load(r));
  sample(out, "irpos_dashboard_clients_timed_out_total", "counter",
         "Clients closed for idleness or a stalled write.", m.clients_timed_out.load(r));
  sample(out, "irpos_dashboard_tls_handshakes_failed_total", "counter",
         "TLS handshakes refused or broken off (HTTPS only).", m.tls_handshakes_failed.load(r));
  return out.str();
}

}  // namespace irpos::dashboard
