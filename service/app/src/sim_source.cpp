// sim:<scenario>: the built-in simulator (irpos/sim) rendering at its frame rate. Not live: the
// scenario waits for the vision thread; every frame carries its ground truth.
#include <algorithm>

#include "irpos/app/clock.hpp"
#include "irpos/sim/scenario.hpp"
#include "sources_detail.hpp"

namespace irpos::app::detail {
namespace {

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

std::vector<std::string> checkScenario(const std::string& name) {
  auto names = sim::scenarioNames();
  const auto site_names = sim::siteScenarioNames();
  names.insert(names.end(), site_names.begin(), site_names.end());
  if (std::find(names.begin(), names.end(), name) != names.end()) return {};
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  return {"names unknown scenario '" + name + "' (known: " + known + ")"};
}

// hall, look_alike, handover: several LED sets, with their own flight area; no floor reflections
// (the simulator draws none for them: the sets stand at different heights).
std::optional<SourceSite> scenarioSite(const std::string& name) {
  const std::optional<sim::SiteSpec> spec = sim::scenarioSite(name);
  if (!spec) return std::nullopt;
  return SourceSite{.map = spec->map,
                    .volume_min_m = spec->volume_min_m,
                    .volume_max_m = spec->volume_max_m,
                    .max_abs_roll_deg = spec->max_abs_roll_deg,
                    .max_abs_pitch_deg = spec->max_abs_pitch_deg,
                    .led_height_above_floor_m = 0};
}

}  // namespace

SourceScheme simScheme() {
  return {.name = "sim",
          .target = "<scenario>",
          .help =
              "built-in simulator at its frame rate (distance_sweep, figure_eight, "
              "distractors, roll, occlusion, ...; hall, handover, look_alike bring their own "
              "site map of several LED sets)",
          .default_target = "figure_eight",
          .live = false,
          .truth = true,
          .open = openSim,
          .check = checkScenario,
          .calibration = nullptr,
          .site = scenarioSite};
}

}  // namespace irpos::app::detail
