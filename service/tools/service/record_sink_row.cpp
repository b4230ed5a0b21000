// --record / record.dir: frames, fixes and stamps into a replay folder, on a thread of its own.
#include "sinks.hpp"

namespace irpos::service {

SinkRow detail::recordRow() {
  return {"record", [](const app::ServiceConfig& c) { return !c.record.dir.empty(); },
          [](const SinkContext& c) -> std::unique_ptr<OpenedSink> {
            runtime::RecorderOptions o;
            o.queue_frames = static_cast<std::size_t>(c.config.record.queue_frames);
            return std::make_unique<OpenedRecorderSink>(
                c.config.record.dir,
                [dir = c.config.record.dir, camera = c.camera] {
                  return runtime::openReplayRecording(dir, camera);
                },
                o);
          }};
}

}  // namespace irpos::service
