// irpos-bench: speed of the vision pipeline against the paper's plain OpenCV chain, all on the
// same frames in one run (Google Benchmark; --benchmark_format=json for machines).
// The frames: the first 240 frames (4 s) of the simulator's figure_eight flight, rendered once;
// pipeline_full_search_distractors: the first 240 frames of the distractors scenario (lamps,
// windows, reflections, stray LEDs: the cost of resecting rivals).
// pipeline_*_hall_*: 240 frames (4 s) of the simulator's hall (issue #16: four LED sets) from
// kHallFirst on, where the camera turns from set 1 to set 2; one_set: today's pipeline with set
// 1 alone (SitePipeline of a one-set map: the same code), site4: the four sets of the hall.
// floor_read_frame: every pixel of the same frames read once (the memory floor of a full search).
// mcap_*: what --record-mcap costs per frame, on the same frames with their fixes and blobs:
// the vision thread's hand-over (recorder_publish), the recorder thread's work (mcap_record_frame:
// every channel's message of the frame, the annotated JPEG included, written to a file) and the
// MCAP writer alone (mcap_writer_only: those messages' bytes into chunks, indexes and CRCs).
// ambiguity_memory_holds/N: one AmbiguityMemory::holds call over N remembered explanations.
// OpenCV runs single-threaded (cv::setNumThreads(1)); pin the process to one core with taskset.
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <utility>
#include <vector>

#include "irpos/baseline/paper_chain.hpp"
#include "irpos/dashboard/recording_channels.hpp"
#include "irpos/runtime/mcap_recording.hpp"
#include "irpos/sim/scenario.hpp"
#include "irpos/vision/pipeline.hpp"
#include "irpos/vision/site.hpp"

namespace {

using namespace irpos;

constexpr std::size_t kFrames = 240;

struct Frames {
  std::vector<cv::Mat> images;
  std::vector<vision::FrameInfo> infos;
  // Per frame, from a full-pipeline pass: the LED bearings and the fix's tripod-frame position.
  std::vector<vision::Bearings> bearings;
  std::vector<Eigen::Vector3d> positions;
  // Per frame: the full pipeline's fix and blobs (what the recorder gets).
  std::vector<vision::Fix> fixes;
  std::vector<std::vector<vision::Blob>> blobs;
};

Frames render(const std::string& name) {
  Frames out;
  const auto scenario = sim::makeScenario(name);
  vision::VisionConfig config;
  vision::Pipeline pipeline{config};
  for (std::size_t i = 0; i < kFrames; ++i) {
    sim::SimFrame s = scenario->frame(i);
    const vision::Fix fix = pipeline.process(s.image, {s.sequence, s.stamp_ns});
    out.fixes.push_back(fix);
    out.blobs.push_back(pipeline.lastBlobs());
    if (fix.valid()) {
      vision::Bearings b;
      for (int k = 0; k < 3; ++k) {
        b[k] = vision::bearingFromNormalized(
            vision::undistortPoint(config.camera, fix.image_points_px[k]).normalized);
      }
      out.bearings.push_back(b);
      out.positions.push_back(config.world_from_tripod.inverse() * fix.position_m);
    }
    out.images.push_back(std::move(s.image));
    out.infos.push_back({s.sequence, s.stamp_ns});
  }
  return out;
}

const Frames& frames() {
  static const Frames f = render("figure_eight");
  return f;
}

const Frames& distractorFrames() {
  static const Frames f = render("distractors");
  return f;
}

// The hall's frames from kHallFirst: a stretch with a hand-over from set 1 to set 2.
constexpr std::size_t kHallFirst = 60;

const Frames& hallFrames() {
  static const Frames f = [] {
    Frames out;
    const auto scenario = sim::makeScenario("hall");
    for (std::size_t i = kHallFirst; i < kHallFirst + kFrames; ++i) {
      sim::SimFrame s = scenario->frame(i);
      out.images.push_back(std::move(s.image));
      out.infos.push_back({s.sequence, s.stamp_ns});
    }
    return out;
  }();
  return f;
}

// The hall's flight volume and level-flight prior (as irpos-eval runs it), tracking on or off.
vision::VisionConfig hallConfig(bool tracking) {
  const sim::SiteSpec site = *sim::scenarioSite("hall");
  vision::VisionConfig c;
  c.tracking.enabled = tracking;
  c.plausibility.volume_min_m = site.volume_min_m;
  c.plausibility.volume_max_m = site.volume_max_m;
  c.orientation.max_abs_roll_deg = site.max_abs_roll_deg;
  c.orientation.max_abs_pitch_deg = site.max_abs_pitch_deg;
  c.led_height_above_floor_m = 0;
  return c;
}

// The hall's map, or its first set alone.
vision::SiteMap hallMap(bool all_sets) {
  vision::SiteMap m = sim::scenarioSite("hall")->map;
  if (!all_sets) m.sets.resize(1);
  return m;
}

template <typename Process>
void runOverFrames(benchmark::State& state, Process&& process, const Frames& f = frames()) {
  std::size_t i = 0, valid = 0, total = 0;
  vision::StageTimings sum;  // the pipeline's own stage clocks, summed (the baselines leave 0)
  for (auto _ : state) {
    const vision::Fix fix = process(f.images[i], f.infos[i]);
    benchmark::DoNotOptimize(fix.position_m);
    valid += fix.valid() ? 1 : 0;
    ++total;
    const vision::StageTimings& t = fix.timings;
    sum.threshold_us += t.threshold_us;
    sum.blobs_us += t.blobs_us;
    sum.triplet_us += t.triplet_us;
    sum.undistort_us += t.undistort_us;
    sum.resection_us += t.resection_us;
    sum.pose_us += t.pose_us;
    sum.plausibility_us += t.plausibility_us;
    i = (i + 1) % f.images.size();
  }
  const double n = static_cast<double>(total);
  state.counters["valid_rate"] = static_cast<double>(valid) / n;
  // Where the time goes: mean microseconds per frame by stage, as the pipeline's own clocks give
  // them for the search that made the fix (a failed tracking window or an audit before it is
  // not in them, only in the benchmark's time).
  if (sum.threshold_us > 0) {
    state.counters["threshold_us"] = sum.threshold_us / n;
    state.counters["blobs_us"] = sum.blobs_us / n;
    state.counters["triplet_us"] = sum.triplet_us / n;
    state.counters["undistort_us"] = sum.undistort_us / n;
    state.counters["resection_us"] = sum.resection_us / n;
    state.counters["pose_us"] = sum.pose_us / n;
    state.counters["plausibility_us"] = sum.plausibility_us / n;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(total));
}

// The memory floor of any full search: every pixel of the frame read once, with as little work
// as still cannot be optimised away: each row's maximum (four independent SIMD maxima per 64
// pixels, so that the loads are the cost) and a count of the rows whose maximum reaches 128.
std::pair<std::uint8_t, int> readFrameOnce(const cv::Mat& m) {
  int rows = 0;
  std::uint8_t peak = 0;
  for (int y = 0; y < m.rows; ++y) {
    const std::uint8_t* row = m.ptr<std::uint8_t>(y);
    int x = 0;
    std::uint8_t row_peak = 0;
#if CV_SIMD128
    cv::v_uint8x16 m0 = cv::v_setzero_u8(), m1 = m0, m2 = m0, m3 = m0;
    for (; x + 64 <= m.cols; x += 64) {
      m0 = cv::v_max(m0, cv::v_load(row + x));
      m1 = cv::v_max(m1, cv::v_load(row + x + 16));
      m2 = cv::v_max(m2, cv::v_load(row + x + 32));
      m3 = cv::v_max(m3, cv::v_load(row + x + 48));
    }
    for (; x + 16 <= m.cols; x += 16) m0 = cv::v_max(m0, cv::v_load(row + x));
    row_peak = cv::v_reduce_max(cv::v_max(cv::v_max(m0, m1), cv::v_max(m2, m3)));
#endif
    for (; x < m.cols; ++x) row_peak = std::max(row_peak, row[x]);
    rows += row_peak >= 128;
    peak = std::max(peak, row_peak);
  }
  return {peak, rows};
}

void floor_read_frame(benchmark::State& state) {
  // The same ring of frames as the pipeline benchmarks, so from memory as theirs.
  const Frames& f = frames();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(readFrameOnce(f.images[i]));
    i = (i + 1) % f.images.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void pipeline_full_search(benchmark::State& state) {
  vision::VisionConfig config;
  config.tracking.enabled = false;
  vision::Pipeline p{config};
  runOverFrames(
      state, [&](const cv::Mat& m, const vision::FrameInfo& info) { return p.process(m, info); });
}

void pipeline_full_search_distractors(benchmark::State& state) {
  vision::VisionConfig config;
  config.tracking.enabled = false;
  vision::Pipeline p{config};
  runOverFrames(
      state, [&](const cv::Mat& m, const vision::FrameInfo& info) { return p.process(m, info); },
      distractorFrames());
}

void runHall(benchmark::State& state, bool tracking, bool all_sets) {
  vision::SitePipeline p{hallConfig(tracking), hallMap(all_sets)};
  runOverFrames(
      state, [&](const cv::Mat& m, const vision::FrameInfo& info) { return p.process(m, info); },
      hallFrames());
}

void pipeline_full_search_hall_one_set(benchmark::State& state) {
  runHall(state, false, false);
}
void pipeline_full_search_site4(benchmark::State& state) {
  runHall(state, false, true);
}
void pipeline_tracking_hall_one_set(benchmark::State& state) {
  runHall(state, true, false);
}
void pipeline_tracking_site4(benchmark::State& state) {
  runHall(state, true, true);
}

void pipeline_tracking(benchmark::State& state) {
  vision::Pipeline p{vision::VisionConfig{}};
  runOverFrames(
      state, [&](const cv::Mat& m, const vision::FrameInfo& info) { return p.process(m, info); });
}

void baseline_paper_opencv(benchmark::State& state) {
  baseline::PaperChain chain{vision::VisionConfig{}};
  runOverFrames(state, [&](const cv::Mat& m, const vision::FrameInfo& info) {
    return chain.process(m, info);
  });
}

void baseline_simpleblob(benchmark::State& state) {
  baseline::SimpleBlobChain chain{vision::VisionConfig{}};
  runOverFrames(state, [&](const cv::Mat& m, const vision::FrameInfo& info) {
    return chain.process(m, info);
  });
}

void resection_newton(benchmark::State& state) {
  // The paper's setting: from its default start a few metres in front of the LEDs, damped.
  const Frames& f = frames();
  const vision::NewtonParams params;
  const auto leds = vision::LedLayout{}.imageOrder();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto r = vision::resectNewton(vision::anglesFromBearings(f.bearings[i]), leds,
                                        params.default_start_m, params);
    benchmark::DoNotOptimize(r.position_m);
    i = (i + 1) % f.bearings.size();
  }
}

void resection_newton_from_last_fix(benchmark::State& state) {
  // As the pipeline runs it while tracking: undamped, from the previous frame's position.
  const Frames& f = frames();
  vision::NewtonParams params;
  params.damped_iterations = 0;
  const auto leds = vision::LedLayout{}.imageOrder();
  std::size_t i = 1;
  for (auto _ : state) {
    const auto r = vision::resectNewton(vision::anglesFromBearings(f.bearings[i]), leds,
                                        f.positions[i - 1], params);
    benchmark::DoNotOptimize(r.position_m);
    i = i + 1 < f.bearings.size() ? i + 1 : 1;
  }
}

void resection_opencv_ap3p(benchmark::State& state) {
  const Frames& f = frames();
  const auto leds = vision::LedLayout{}.imageOrder();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto solutions = vision::solveAp3p(f.bearings[i], leds);
    benchmark::DoNotOptimize(solutions.data());
    i = (i + 1) % f.bearings.size();
  }
}

void stage_threshold(benchmark::State& state) {
  const Frames& f = frames();
  const vision::ThresholdParams params;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& m = f.images[i];
    benchmark::DoNotOptimize(vision::histogramThreshold(m, {0, 0, m.cols, m.rows}, params));
    i = (i + 1) % f.images.size();
  }
}

void stage_threshold_distractors(benchmark::State& state) {
  // Windows and lamps: many rows reach the floor, and the bright-block scan looks at them again.
  const Frames& f = distractorFrames();
  const vision::ThresholdParams params;
  std::vector<vision::BrightBlock> blocks;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& m = f.images[i];
    benchmark::DoNotOptimize(
        vision::histogramThreshold(m, {0, 0, m.cols, m.rows}, params, &blocks));
    i = (i + 1) % f.images.size();
  }
}

void stage_opencv_calchist(benchmark::State& state) {
  // What the paper's threshold costs: a full 256-bin histogram.
  const Frames& f = frames();
  cv::Mat hist;
  const int channels[] = {0};
  const int bins[] = {256};
  const float range[] = {0, 256};
  const float* ranges[] = {range};
  std::size_t i = 0;
  for (auto _ : state) {
    cv::calcHist(&f.images[i], 1, channels, cv::noArray(), hist, 1, bins, ranges);
    benchmark::DoNotOptimize(hist.data);
    i = (i + 1) % f.images.size();
  }
}

void stage_blobs(benchmark::State& state) {
  const Frames& f = frames();
  vision::BlobWorkspace ws;
  std::vector<vision::Blob> blobs;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& m = f.images[i];
    benchmark::DoNotOptimize(vision::findBlobs(m, {0, 0, m.cols, m.rows}, 134, 12, {}, ws, blobs));
    i = (i + 1) % f.images.size();
  }
}

// The frames as the recorder thread gets them; 60 fps capture stamps.
std::vector<runtime::RecordedFrame> recordedFrames() {
  const Frames& f = frames();
  std::vector<runtime::RecordedFrame> out;
  for (std::size_t i = 0; i < f.images.size(); ++i) {
    const auto stamp = static_cast<std::int64_t>(1'700'000'000'000'000'000 + i * 16'666'667);
    out.push_back(
        {f.images[i], f.fixes[i], std::nullopt, false, stamp, f.blobs[i], stamp + 1'000'000});
  }
  return out;
}

std::string benchFile(const char* name) {
  return "/tmp/irpos-bench-" + std::string(name) + ".mcap";
}

void mcap_record_frame(benchmark::State& state) {
  const std::vector<runtime::RecordedFrame> recorded = recordedFrames();
  const std::string path = benchFile("record");
  auto writer = runtime::openMcapRecording(
      path, dashboard::recordingChannels(channels::Context{}, 80), {"irpos-bench"});
  std::size_t i = 0;
  for (auto _ : state) {
    writer->write(recorded[i]);
    i = (i + 1) % recorded.size();
  }
  writer->finish();
  std::remove(path.c_str());
}

// Discards the bytes (the writer's own cost, no disk).
class NullOutput final : public mcap::Output {
 public:
  void write(std::span<const std::uint8_t> bytes) override {
    benchmark::DoNotOptimize(bytes.data());
  }
};

void mcap_writer_only(benchmark::State& state) {
  // Every frame's messages, made once.
  const std::vector<runtime::RecordedFrame> recorded = recordedFrames();
  std::vector<runtime::McapChannelRow> rows = dashboard::recordingChannels(channels::Context{}, 80);
  std::vector<std::vector<std::pair<std::uint16_t, runtime::McapBytes>>> messages(recorded.size());
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    for (std::size_t r = 0; r < rows.size(); ++r) {
      runtime::McapBytes bytes;
      if (rows[r].from_frame && rows[r].from_frame(recorded[i], bytes)) {
        messages[i].emplace_back(static_cast<std::uint16_t>(r + 1), std::move(bytes));
      }
    }
  }
  mcap::WriterOptions o;
  o.chunk_bytes = runtime::McapRecordingOptions{}.chunk_bytes;
  mcap::Writer writer(std::make_unique<NullOutput>(), o);
  for (const auto& row : rows) {
    writer.addChannel({writer.addSchema({row.schema_name, row.schema_encoding, row.schema}),
                       row.topic,
                       row.message_encoding,
                       {}});
  }
  std::size_t i = 0;
  std::uint32_t seq = 0;
  std::uint64_t bytes = 0;
  for (auto _ : state) {
    const auto t = static_cast<std::uint64_t>(recorded[i].log_time_ns) + seq * 16'666'667ULL;
    for (const auto& [channel, data] : messages[i]) {
      writer.write(channel, ++seq, t, t, data);
      bytes += data.size();
    }
    i = (i + 1) % recorded.size();
  }
  state.counters["bytes_per_frame"] =
      static_cast<double>(bytes) / static_cast<double>(state.iterations());
}

// AmbiguityMemory::holds on the frames after an ambiguity: it walks every remembered explanation
// (up to kMaxEntries, 4096). Arg: the entries, remembered 10 at a time over the last 0.9 s; the
// pose asked about is 50 m from all of them, so every call walks them all (the worst case).
void ambiguity_memory_holds(benchmark::State& state) {
  const auto entries = static_cast<int>(state.range(0));
  const vision::RivalParams params;
  vision::AmbiguityMemory memory;
  constexpr std::int64_t kNow = 10'000'000'000;
  std::vector<vision::AmbiguityMemory::Explanation> poses(10);
  for (int i = 0; i < entries; i += 10) {
    for (int k = 0; k < 10; ++k) poses[k] = {Eigen::Vector3d(0.1 * k, 0.01 * i, 1.5), 0.02, 5.0};
    const std::int64_t stamp = kNow - 900'000'000 + 900'000'000LL * i / std::max(entries, 1);
    memory.remember(stamp, poses, params);
  }
  const vision::AmbiguityMemory::Explanation far{Eigen::Vector3d(50, 0, 1.5), 0.02, 50.0};
  std::size_t held = 0;
  for (auto _ : state) {
    held += memory.holds(far, kNow, 3.0, params);
    benchmark::DoNotOptimize(held);
  }
  state.counters["held"] = static_cast<double>(held);
}

// The recorder thread taking frames and doing nothing with them.
class NullRecording final : public runtime::RecordingWriter {
 public:
  void write(const runtime::RecordedFrame& f) override { benchmark::DoNotOptimize(f.image.data); }
};

// The vision thread's part of --record-mcap: the frame and its blobs copied into the recorder's
// queue (a recorder thread that keeps up takes them; `dropped` says whether it did).
void recorder_publish(benchmark::State& state) {
  const Frames& f = frames();
  runtime::RecorderSink sink(
      "null", [] { return std::make_unique<NullRecording>(); }, dashboard::mcapRecorderOptions(64));
  std::size_t i = 0;
  for (auto _ : state) {
    sink.publish({f.images[i], f.fixes[i], f.blobs[i], 0, nullptr, false});
    i = (i + 1) % f.images.size();
  }
  sink.close();
  state.counters["dropped"] = static_cast<double>(sink.stats().dropped);
}

BENCHMARK(floor_read_frame);
BENCHMARK(pipeline_full_search);
BENCHMARK(pipeline_full_search_distractors);
BENCHMARK(pipeline_tracking);
BENCHMARK(pipeline_full_search_hall_one_set);
BENCHMARK(pipeline_full_search_site4);
BENCHMARK(pipeline_tracking_hall_one_set);
BENCHMARK(pipeline_tracking_site4);
BENCHMARK(baseline_paper_opencv);
BENCHMARK(baseline_simpleblob);
BENCHMARK(resection_newton);
BENCHMARK(resection_newton_from_last_fix);
BENCHMARK(resection_opencv_ap3p);
BENCHMARK(stage_threshold);
BENCHMARK(stage_threshold_distractors);
BENCHMARK(stage_opencv_calchist);
BENCHMARK(stage_blobs);
BENCHMARK(mcap_record_frame);
BENCHMARK(mcap_writer_only);
BENCHMARK(recorder_publish);
BENCHMARK(ambiguity_memory_holds)->Arg(180)->Arg(4090);

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  spdlog::set_level(spdlog::level::warn);  // the recorder's info lines would go into the JSON
  frames();                                // render outside the timed region
  distractorFrames();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
