// --record-mcap / record.mcap: the shared channel table's messages (the ones the Foxglove endpoint
// sends) into an MCAP file, on a recorder thread of its own with the same queue and error
// handling as --record.
#include "irpos/dashboard/recording_channels.hpp"
#include "irpos/runtime/recorder_sink.hpp"
#include "sinks.hpp"

namespace irpos::service {

namespace {

class OpenedMcap final : public OpenedSink {
 public:
  explicit OpenedMcap(const SinkContext& c)
      : recorder_(
            c.config.record.mcap,
            [path = c.config.record.mcap,
             rows = dashboard::recordingChannels(
                 channels::contextFor(c.config, c.site ? *c.site : vision::SiteMap{}),
                 c.config.dashboard.jpeg_quality),
             header = "irpos-service " + c.version] {
              return runtime::openMcapRecording(path, rows, {header});
            },
            dashboard::mcapRecorderOptions(c.config.record.queue_frames)) {}
  runtime::FixSink& sink() override { return recorder_; }
  void close() override { recorder_.close(); }

 private:
  runtime::RecorderSink recorder_;
};

}  // namespace

SinkRow detail::mcapRow() {
  return {"record-mcap", [](const app::ServiceConfig& c) { return !c.record.mcap.empty(); },
          [](const SinkContext& c) -> std::unique_ptr<OpenedSink> {
            return std::make_unique<OpenedMcap>(c);
          }};
}

}  // namespace irpos::service
