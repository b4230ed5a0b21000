// --record / record.dir: frames, fixes and stamps into a replay folder, on a thread of its own.
#include "irpos/runtime/recorder_sink.hpp"
#include "sinks.hpp"

namespace irpos::service {

namespace {

class OpenedRecorder final : public OpenedSink {
 public:
  explicit OpenedRecorder(const SinkContext& c)
      : recorder_(
            c.config.record.dir,
            [dir = c.config.record.dir, camera = c.camera] {
              return runtime::openReplayRecording(dir, camera);
            },
            options(c.config)) {}
  runtime::FixSink& sink() override { return recorder_; }
  void close() override { recorder_.close(); }

 private:
  static runtime::RecorderOptions options(const app::ServiceConfig& config) {
    runtime::RecorderOptions o;
    o.queue_frames = static_cast<std::size_t>(config.record.queue_frames);
    return o;
  }
  runtime::RecorderSink recorder_;
};

}  // namespace

SinkRow detail::recordRow() {
  return {"record", [](const app::ServiceConfig& c) { return !c.record.dir.empty(); },
          [](const SinkContext& c) -> std::unique_ptr<OpenedSink> {
            return std::make_unique<OpenedRecorder>(c);
          }};
}

}  // namespace irpos::service
