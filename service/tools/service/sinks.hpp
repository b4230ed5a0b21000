// irpos-service's outputs besides DDS, one row each: the dashboard, --record, --record-mcap. A
// new output (another recorder, a viewer) is one file that defines its row and one line in
// sinkRows() (sinks.cpp); main.cpp opens whatever the configuration asks for, in table order,
// after the DDS sink (which carries the latency budget and is always there).
#pragma once

#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "irpos/app/config.hpp"
#include "irpos/dds/publisher.hpp"
#include "irpos/runtime/recorder_sink.hpp"
#include "irpos/runtime/service.hpp"
#include "irpos/vision/camera_model.hpp"
#include "irpos/vision/site.hpp"

namespace irpos::service {

// What a row may use to open its output. Everything is borrowed and outlives every opened sink.
struct SinkContext {
  const app::ServiceConfig& config;   // validated (app::validate)
  const vision::CameraModel& camera;  // the camera the pipeline uses (app::resolveCamera)
  const vision::SiteMap* site;        // the loaded site map; null: the one tripod
  dds::ServicePublisher* publisher;   // the service's participant, for readers an output needs
                                      // (the dashboard's CAN panel); null: none (tests)
  std::string version;                // irpos-service's version (page, file headers)
};

// An opened output: it owns what it runs (threads, sockets, files) and is one FixSink.
class OpenedSink {
 public:
  virtual ~OpenedSink() = default;
  // The sink the service hands every frame and status to; lives as long as this object.
  virtual runtime::FixSink& sink() = 0;
  // After Service::run() has returned: writes what is queued and logs what was written and
  // dropped. Default: nothing to finish.
  virtual void close() {}
};

// An output that could not be opened: the process exits with exit_code (kExitBadConfig for a
// configuration the checks could not see before, e.g. a TLS key that does not match; 1 for the
// system, e.g. a port in use). what() names the key or the file.
class SinkError : public std::runtime_error {
 public:
  SinkError(int code, const std::string& message) : std::runtime_error(message), exit_code(code) {}
  int exit_code;  // what the process exits with
};

struct SinkRow {
  std::string_view name;                             // in logs: "dashboard", "record", ...
  bool (*wanted)(const app::ServiceConfig& config);  // does the configuration ask for it?
  std::unique_ptr<OpenedSink> (*open)(const SinkContext& context);  // throws SinkError
};

// Every output irpos-service knows, in the order they are added after the DDS sink.
std::span<const SinkRow> sinkRows();

// Opens each row the configuration wants, in table order. Throws SinkError from the first that
// fails (those opened before it are destroyed).
std::vector<std::unique_ptr<OpenedSink>> openSinks(const SinkContext& context);

namespace detail {
// A recorder output (--record, --record-mcap): a RecorderSink, finished at close().
class OpenedRecorderSink final : public OpenedSink {
 public:
  OpenedRecorderSink(const std::string& path, runtime::RecorderSink::Opener open_writer,
                     runtime::RecorderOptions options)
      : recorder_(path, std::move(open_writer), options) {}
  runtime::FixSink& sink() override { return recorder_; }
  void close() override { recorder_.close(); }

 private:
  runtime::RecorderSink recorder_;
};

// One per file: dashboard_sink_row.cpp, record_sink_row.cpp, mcap_sink_row.cpp.
SinkRow dashboardRow();
SinkRow recordRow();
SinkRow mcapRow();
}  // namespace detail

}  // namespace irpos::service
