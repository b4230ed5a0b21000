// dir:<folder>: a replay folder (docs/replay-format.md), paced at its recorded intervals.
// Unreadable frames are skipped and counted; the folder's calibration.yaml is the camera.
#include <spdlog/spdlog.h>

#include <algorithm>

#include "sources_detail.hpp"

namespace irpos::app::detail {
namespace {

using std::chrono::nanoseconds;

class ReplaySource final : public FrameSource {
 public:
  ReplaySource(const std::string& uri, replay::ReplayReader reader, bool realtime)
      : FrameSource(uri), reader_(std::move(reader)), realtime_(realtime) {
    setState(SourceState::kStreaming);
  }

  std::optional<Frame> next() override {
    while (index_ < reader_.size()) {
      replay::ReplayFrame r = reader_.read(index_++);
      if (!r.ok()) {  // a bad image costs one frame, not the replay
        // The scene break it marked, if any, moves to the next frame delivered.
        pending_discontinuity_ = pending_discontinuity_ || r.discontinuity;
        spdlog::warn("{}: skipping {}", uri(), *r.error);
        updateStatus([&](SourceStatus& s) {
          ++s.skipped;
          s.last_error = *r.error;
        });
        continue;
      }
      if (realtime_ && last_stamp_) {
        // The recorded interval, bounded so a gap in the recording does not stall the replay.
        const auto dt = std::clamp<std::int64_t>(r.stamp_ns - *last_stamp_, 0, 1'000'000'000);
        pacer_.wait(nanoseconds(dt));
      } else if (realtime_) {
        pacer_.wait(nanoseconds(0));
      }
      last_stamp_ = r.stamp_ns;
      // A recording marks where its run reset the pipeline; replaying resets there too.
      Frame f{std::move(r.image), r.sequence, r.stamp_ns, r.truth,
              delivered_ == 0 || r.discontinuity || pending_discontinuity_};
      pending_discontinuity_ = false;
      ++delivered_;
      updateStatus([](SourceStatus& s) { ++s.frames; });
      return f;
    }
    setState(SourceState::kEnded);
    return std::nullopt;
  }

 private:
  replay::ReplayReader reader_;
  bool realtime_;
  Pacer pacer_;
  std::size_t index_ = 0;
  std::uint64_t delivered_ = 0;
  bool pending_discontinuity_ = false;  // a skipped frame was marked as a discontinuity
  std::optional<std::int64_t> last_stamp_;
};

std::unique_ptr<FrameSource> openDir(const std::string& uri, const std::string& dir,
                                     const SourceOptions& o) {
  try {
    return std::make_unique<ReplaySource>(uri, replay::ReplayReader::open(dir), o.realtime);
  } catch (const replay::ReplayError& e) {
    throw SourceError(uri + ": " + e.what());
  }
}

std::optional<vision::CameraModel> recordedCamera(const std::string& dir) {
  return replay::ReplayReader::open(dir).calibration();
}

std::optional<std::string> recordedFrameSizeProblem(const std::string& dir,
                                                    const vision::CameraModel& camera,
                                                    const std::string& camera_name) {
  return replay::frameSizeMismatch(replay::ReplayReader::open(dir), camera, camera_name);
}

}  // namespace

SourceScheme dirScheme() {
  return {.name = "dir",
          .target = "<folder>",
          .help =
              "replay folder (docs/replay-format.md) at its recorded pace; unreadable frames "
              "are skipped",
          .default_target = "",
          .live = false,
          .truth = false,
          .open = openDir,
          .check = nullptr,
          .calibration = recordedCamera,
          .frame_size_problem = recordedFrameSizeProblem};
}

}  // namespace irpos::app::detail
