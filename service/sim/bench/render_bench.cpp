// irpos-sim-bench: time to render one simulator frame (Google Benchmark). irpos-service renders
// the simulator at 60 fps and the latency bench relies on it, so this must stay far below 16 ms.
// Scenarios: figure_eight (what run-sim.sh and the latency bench fly), distance_sweep at 1 m (the
// largest spots), distractors (windows, lamps, reflections). Pin to one core with taskset.
#include <benchmark/benchmark.h>

#include <memory>
#include <opencv2/core.hpp>

#include "irpos/sim/scenario.hpp"

namespace {

void renderFrames(benchmark::State& state, const char* name, std::size_t first, std::size_t count) {
  cv::setNumThreads(1);
  const auto scenario = irpos::sim::makeScenario(name);
  std::size_t i = 0;
  for (auto _ : state) {
    irpos::sim::SimFrame f = scenario->frame(first + i);
    benchmark::DoNotOptimize(f.image.data);
    i = (i + 1) % count;
  }
  state.SetItemsProcessed(state.iterations());
}

void render_figure_eight(benchmark::State& s) {
  renderFrames(s, "figure_eight", 0, 240);
}
void render_sweep_1m(benchmark::State& s) {
  renderFrames(s, "distance_sweep", 0, 150);
}
void render_distractors(benchmark::State& s) {
  renderFrames(s, "distractors", 0, 240);
}

}  // namespace

BENCHMARK(render_figure_eight)->Unit(benchmark::kMicrosecond);
BENCHMARK(render_sweep_1m)->Unit(benchmark::kMicrosecond);
BENCHMARK(render_distractors)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
