// --record-mcap / record.mcap: the shared channel table's messages (the ones the Foxglove endpoint
// sends) into an MCAP file, on a recorder thread of its own with the same queue and error
// handling as --record.
#include "irpos/dashboard/recording_channels.hpp"
#include "sinks.hpp"

namespace irpos::service {

SinkRow detail::mcapRow() {
  return {"record-mcap", [](const app::ServiceConfig& c) { return !c.record.mcap.empty(); },
          [](const SinkContext& c) -> std::unique_ptr<OpenedSink> {
            return std::make_unique<OpenedRecorderSink>(
                c.config.record.mcap,
                [path = c.config.record.mcap,
                 rows = dashboard::recordingChannels(
                     channels::contextFor(c.config, c.site ? *c.site : vision::SiteMap{}),
                     c.config.dashboard.jpeg_quality),
                 header = "irpos-service " + c.version] {
                  return runtime::openMcapRecording(path, rows, {header});
                },
                dashboard::mcapRecorderOptions(c.config.record.queue_frames));
          }};
}

}  // namespace irpos::service
