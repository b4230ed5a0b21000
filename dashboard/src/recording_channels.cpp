#include "irpos/dashboard/recording_channels.hpp"

#include <algorithm>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "annotator.hpp"
#include "messages.hpp"

namespace irpos::dashboard {
namespace {

// What the rows of one recording share (recorder thread only).
struct Shared {
  channels::Context context;
  std::vector<int> jpeg_params;
  cv::Mat annotated;                // reused between frames
  std::vector<unsigned char> jpeg;  // the frame in work
  double fps = 0;                   // frames out per second, from the last status report
  std::map<std::string, std::uint64_t> fix_counts;  // status name -> frames (status JSON)
};

}  // namespace

std::vector<runtime::McapChannelRow> recordingChannels(channels::Context context,
                                                       int jpeg_quality) {
  auto sh = std::make_shared<Shared>();
  sh->context = std::move(context);
  sh->jpeg_params = {cv::IMWRITE_JPEG_QUALITY, jpeg_quality};
  std::vector<runtime::McapChannelRow> rows;
  for (const channels::Channel& c : channels::channels()) {
    // The first frame row counts each frame's status for the status JSON's "fixes".
    const bool counts =
        std::none_of(rows.begin(), rows.end(), [](const auto& r) { return bool(r.from_frame); });
    runtime::McapChannelRow row{
        c.topic, c.schema_name, c.schema_encoding, c.schema, c.message_encoding, {}, {}, {}};
    const channels::Channel* ch = &c;  // the table is static
    switch (c.input) {
      case channels::Input::kFix:
        row.from_frame = [sh, ch, counts](const runtime::RecordedFrame& f,
                                          runtime::McapBytes& out) {
          if (counts) ++sh->fix_counts[statusName(f.fix.status)];
          return ch->encode(sh->context, channels::fixSample(f.fix, f.system_stamp_ns), out);
        };
        break;
      case channels::Input::kFixJson:
        row.from_frame = [sh, ch, counts](const runtime::RecordedFrame& f,
                                          runtime::McapBytes& out) {
          if (counts) ++sh->fix_counts[statusName(f.fix.status)];
          const Eigen::Vector3d* truth =
              f.truth ? &f.truth->world_from_camera.translation : nullptr;
          // Latency as the dashboard measures it: capture to hand-over (the recorder's log time).
          const std::string text = fixJson(
              toFixRecord({f.image, f.fix, f.blobs, f.system_stamp_ns, truth}, f.log_time_ns));
          return ch->encode(sh->context, channels::textSample(ch->input, text, f.system_stamp_ns),
                            out);
        };
        break;
      case channels::Input::kImage:
        row.from_frame = [sh, ch, counts](const runtime::RecordedFrame& f,
                                          runtime::McapBytes& out) {
          if (counts) ++sh->fix_counts[statusName(f.fix.status)];
          annotate(f.image, f.blobs, toAnnotation(f.fix, sh->fps), sh->annotated);
          cv::imencode(".jpg", sh->annotated, sh->jpeg, sh->jpeg_params);
          return ch->encode(sh->context, channels::imageSample(sh->jpeg, f.system_stamp_ns), out);
        };
        break;
      case channels::Input::kStatusJson:
        row.from_status = [sh, ch](const runtime::RecordedStatus& r, runtime::McapBytes& out) {
          sh->fps = r.report.stats.fps_out;
          StatusFigures figures;
          figures.stats = r.report.stats;
          figures.source = r.report.source;
          figures.fix_counts = sh->fix_counts;
          const std::string text = statusJson(figures);
          return ch->encode(sh->context, channels::textSample(ch->input, text, r.log_time_ns), out);
        };
        break;
      case channels::Input::kSiteMap:
        row.at_start = [sh, ch](std::int64_t stamp_ns, runtime::McapBytes& out) {
          return ch->encode(sh->context, channels::siteMapSample(stamp_ns), out);
        };
        break;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

runtime::RecorderOptions mcapRecorderOptions(int queue_frames) {
  runtime::RecorderOptions o;
  o.queue_frames = static_cast<std::size_t>(queue_frames);
  o.record_status = true;
  o.keep_blobs = true;
  return o;
}

}  // namespace irpos::dashboard
