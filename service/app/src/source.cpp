// The four kinds of source. Paced sources sleep to their frame time; live and simulated ones stamp
// with the steady clock at capture, so stamps and wall time agree for the speed check.
#include "irpos/app/source.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "irpos/app/clock.hpp"
#include "irpos/app/config.hpp"
#include "irpos/sim/scenario.hpp"
#include "sources_detail.hpp"

namespace irpos::app {
namespace {

using detail::framePeriod;
using detail::Pacer;
using std::chrono::nanoseconds;

class SimSource final : public FrameSource {
 public:
  SimSource(const std::string& uri, std::unique_ptr<sim::Scenario> scenario, double fps,
            const SourceOptions& o)
      : FrameSource(uri), scenario_(std::move(scenario)), period_(framePeriod(fps)), options_(o) {
    setState(SourceState::kStreaming);
  }

  std::optional<Frame> next() override {
    if (index_ >= scenario_->frameCount()) {
      if (!options_.loop || scenario_->frameCount() == 0) {
        setState(SourceState::kEnded);
        return std::nullopt;
      }
      index_ = 0;
      ++loops_;
    }
    // Pace first, then render and stamp: rendering right after handing over the previous frame
    // would compete for the CPU with the vision and DDS threads working on it (on 2 cores that
    // costs a scheduler time slice, milliseconds, now and then). A camera delivers a finished
    // image at its capture time; so does this.
    if (options_.realtime) pacer_.wait(period_);
    sim::SimFrame s = scenario_->frame(index_);
    Frame f;
    f.image = std::move(s.image);
    f.sequence = sequence_++;
    // Without pacing the scenario's own stamps, continued over the loops so they keep rising.
    f.stamp_ns = options_.realtime
                     ? steadyNowNs()
                     : s.stamp_ns + static_cast<std::int64_t>(loops_ * scenario_->frameCount()) *
                                        period_.count();
    f.truth =
        GroundTruth{s.truth.world_from_camera, s.truth.group_distance_m, s.truth.fix_expected};
    f.discontinuity = index_ == 0 || !s.truth.continues_previous;
    ++index_;
    updateStatus([](SourceStatus& st) { ++st.frames; });
    return f;
  }

 private:
  std::unique_ptr<sim::Scenario> scenario_;
  nanoseconds period_;
  SourceOptions options_;
  Pacer pacer_;
  std::size_t index_ = 0;
  std::uint64_t loops_ = 0;
  std::uint64_t sequence_ = 0;
};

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

std::unique_ptr<FrameSource> openSim(const std::string& uri, const std::string& name,
                                     const SourceOptions& o) {
  sim::SimConfig sc;
  sc.camera = o.camera;
  sc.leds = o.leds;
  sc.world_from_tripod = o.world_from_tripod;
  sc.seed = o.seed;
  try {
    return std::make_unique<SimSource>(uri, sim::makeScenario(name, sc), sc.fps, o);
  } catch (const std::invalid_argument& e) {
    throw SourceError(uri + ": " + e.what());
  }
}

std::unique_ptr<FrameSource> openDir(const std::string& uri, const std::string& dir,
                                     const SourceOptions& o) {
  try {
    return std::make_unique<ReplaySource>(uri, replay::ReplayReader::open(dir), o.realtime);
  } catch (const replay::ReplayError& e) {
    throw SourceError(uri + ": " + e.what());
  }
}

}  // namespace

const char* toString(SourceState state) {
  switch (state) {
    case SourceState::kOpening:
      return "opening";
    case SourceState::kStreaming:
      return "streaming";
    case SourceState::kLost:
      return "lost";
    case SourceState::kEnded:
      return "ended";
  }
  return "unknown";
}

SourceOptions sourceOptions(const ServiceConfig& config, const vision::CameraModel& camera) {
  SourceOptions o;
  o.loop = config.sim_loop;
  o.exposure_us = config.v4l2.exposure_us;
  o.gain = config.v4l2.gain;
  o.camera = camera;
  o.leds = config.vision.leds;
  o.world_from_tripod = worldFromTripod(config.vision);
  return o;
}

SourceUri parseSourceUri(const std::string& uri) {
  if (uri == "sim") return {"sim", "figure_eight"};
  const auto colon = uri.find(':');
  if (colon == std::string::npos) {
    throw SourceError("source '" + uri + "' has no scheme (expected sim:, dir:, file: or v4l2:)");
  }
  SourceUri u{uri.substr(0, colon), uri.substr(colon + 1)};
  if (u.scheme != "sim" && u.scheme != "dir" && u.scheme != "file" && u.scheme != "v4l2") {
    throw SourceError("source '" + uri + "' has unknown scheme '" + u.scheme +
                      "' (known: sim, dir, file, v4l2)");
  }
  if (u.target.empty()) {
    if (u.scheme != "sim") throw SourceError("source '" + uri + "' names no " + u.scheme);
    u.target = "figure_eight";
  }
  return u;
}

std::unique_ptr<FrameSource> openSource(const std::string& uri, const SourceOptions& options) {
  const SourceUri u = parseSourceUri(uri);
  if (u.scheme == "sim") return openSim(uri, u.target, options);
  if (u.scheme == "dir") return openDir(uri, u.target, options);
  if (u.scheme == "file") return detail::openFile(uri, u.target, options);
  return detail::openV4l2(uri, u.target, options);
}

}  // namespace irpos::app