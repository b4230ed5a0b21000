// --record-mcap: the recorder's frames and status reports as MCAP messages (irpos_mcap), one
// channel per row of a channel table. The RecorderSink does the threading, the bounded queue and
// the disk-full handling exactly as for a replay folder; this is only its RecordingWriter.
//   log_time:     when the sink took the item (RecordedFrame/RecordedStatus::log_time_ns): never
//                 decreasing over the file, across channels
//   publish_time: the frame's capture time (system clock), a status's log time
//   sequence:     per channel, 1, 2, ... (MCAP: assigned by the recorder when the publisher has
//                 none)
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "irpos/mcap/writer.hpp"
#include "irpos/runtime/recorder_sink.hpp"

namespace irpos::runtime {

using McapBytes = std::vector<std::uint8_t>;

// One channel of the recording: its Schema and Channel records, and which recorded item gives
// its messages. Exactly one of the three producers is set; each writes the message into `out`
// (replacing it) and returns false when the item gives none (the pose of an invalid fix).
struct McapChannelRow {
  std::string topic;             // e.g. "/irpos/pose_cov"
  std::string schema_name;       // e.g. "geometry_msgs/msg/PoseWithCovarianceStamped"
  std::string schema_encoding;   // "ros2msg", "jsonschema"
  std::string schema;            // the schema text in that encoding
  std::string message_encoding;  // "cdr", "json"
  std::function<bool(const RecordedFrame& frame, McapBytes& out)> from_frame;     // every frame
  std::function<bool(const RecordedStatus& status, McapBytes& out)> from_status;  // every report
  // Once, with the first item's log time (latched data such as the site map).
  std::function<bool(std::int64_t stamp_ns, McapBytes& out)> at_start;
};

struct McapRecordingOptions {
  std::string library = "irpos";  // the Header's library field (name and version)
  // Chunk bounds (mcap::WriterOptions): what a kill -9 can lose is at most one chunk, so about a
  // second of recording. At 60 fps a 752x480 JPEG chunk of 4 MiB holds ~2-3 s, so time bounds it.
  std::size_t chunk_bytes = 4u << 20;
  std::uint64_t chunk_span_ns = 1'000'000'000;
};

// The MCAP file at `path` (created or truncated: throws mcap::McapError naming the path and the
// reason) with the rows' channels, written by the recorder thread.
std::unique_ptr<RecordingWriter> openMcapRecording(const std::string& path,
                                                   std::vector<McapChannelRow> rows,
                                                   const McapRecordingOptions& options = {});

}  // namespace irpos::runtime
