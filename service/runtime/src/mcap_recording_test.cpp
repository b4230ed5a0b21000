#include "irpos/runtime/mcap_recording.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <future>
#include <iterator>

#include "irpos/mcap/reader.hpp"

namespace irpos::runtime {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> fileBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

McapBytes text(const std::string& s) {
  return {s.begin(), s.end()};
}

// Rows of the shape the channel table gives: one per frame, one only for valid fixes, one per
// status report, one latched at the start.
std::vector<McapChannelRow> testRows() {
  std::vector<McapChannelRow> rows(4);
  rows[0] = {"/frame", "t.Frame", "jsonschema", "{}", "json", {}, {}, {}};
  rows[0].from_frame = [](const RecordedFrame& f, McapBytes& out) {
    out = text(std::to_string(f.fix.sequence));
    return true;
  };
  rows[1] = {"/valid", "t.Valid", "jsonschema", "{}", "json", {}, {}, {}};
  rows[1].from_frame = [](const RecordedFrame& f, McapBytes& out) {
    out = text("v" + std::to_string(f.fix.sequence));
    return f.fix.sequence % 2 == 0;  // "valid" every other frame
  };
  rows[2] = {"/status", "t.Status", "jsonschema", "{}", "json", {}, {}, {}};
  rows[2].from_status = [](const RecordedStatus& s, McapBytes& out) {
    out = text(std::to_string(s.report.stats.frames_in));
    return true;
  };
  rows[3] = {"/latched", "", "", "", "json", {}, {}, {}};
  rows[3].at_start = [](std::int64_t, McapBytes& out) {
    out = text("once");
    return true;
  };
  return rows;
}

void feed(RecorderSink& sink, std::size_t first, std::size_t n) {
  const cv::Mat image(48, 64, CV_8UC1, cv::Scalar(9));
  const std::vector<vision::Blob> blobs;
  for (std::size_t i = first; i < first + n; ++i) {
    vision::Fix fix;
    fix.sequence = i;
    sink.publish({image, fix, blobs, static_cast<std::int64_t>(1000 + i), nullptr, false});
  }
}

fs::path tempFile(const std::string& name) {
  return fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".mcap");
}

// Frames and status reports through the recorder's queue into the file: every one on its
// channels, log times never decreasing across channels, sequences per channel from 1.
TEST(McapRecording, FramesAndStatusesGoThroughTheRecorderQueue) {
  const fs::path path = tempFile("irpos_mcap_rec");
  RecorderOptions o;
  o.queue_frames = 100;
  o.record_status = true;
  RecorderSink sink(
      path.string(), [&] { return openMcapRecording(path.string(), testRows()); }, o);
  StatusReport report;
  for (int round = 0; round < 3; ++round) {
    feed(sink, static_cast<std::size_t>(round) * 10, 10);
    report.stats.frames_in = static_cast<std::uint64_t>(round + 1) * 10;
    sink.publishStatus(report);
  }
  sink.close();
  const RecorderStats s = sink.stats();
  ASSERT_FALSE(s.failed) << s.error;
  EXPECT_EQ(s.recorded, 30U);
  EXPECT_EQ(s.statuses, 3U);

  const auto bytes = fileBytes(path);
  fs::remove(path);
  const mcap::StreamRead r = mcap::readStream(bytes);
  EXPECT_TRUE(r.complete);
  ASSERT_EQ(r.channels.size(), 4U);
  std::map<std::string, std::vector<std::string>> by_topic;
  std::map<std::string, std::uint32_t> last_sequence;
  std::uint64_t last_log = 0;
  for (const mcap::MessageRecord& m : r.messages) {
    const std::string& topic = r.channels.at(m.channel_id).topic;
    by_topic[topic].emplace_back(m.data.begin(), m.data.end());
    EXPECT_EQ(m.sequence, ++last_sequence[topic]) << topic;
    EXPECT_GE(m.log_time_ns, last_log);
    last_log = m.log_time_ns;
    if (topic == "/frame") {
      EXPECT_EQ(m.publish_time_ns, 1000 + std::stoul(by_topic[topic].back()));  // capture time
    }
  }
  ASSERT_EQ(by_topic["/frame"].size(), 30U);
  EXPECT_EQ(by_topic["/frame"][29], "29");
  EXPECT_EQ(by_topic["/valid"].size(), 15U);
  EXPECT_EQ(by_topic["/status"], (std::vector<std::string>{"10", "20", "30"}));
  EXPECT_EQ(by_topic["/latched"], (std::vector<std::string>{"once"}));
  EXPECT_EQ(r.messages.front().data, text("once"));  // before everything else
}

// /dev/full: the file opens, every write fails with ENOSPC, as on a full disk. The recording
// stops with the path and the reason; frames are counted as unrecorded, nothing throws.
TEST(McapRecording, FullDiskStopsTheRecordingAndSaysWhy) {
  RecorderOptions o;
  o.record_status = true;
  RecorderSink sink(
      "/dev/full", [] { return openMcapRecording("/dev/full", testRows()); }, o);
  feed(sink, 0, 5);
  sink.waitIdle();
  sink.publishStatus({});
  feed(sink, 5, 5);
  sink.close();
  const RecorderStats s = sink.stats();
  EXPECT_TRUE(s.failed);
  EXPECT_NE(s.error.find("cannot write '/dev/full': No space left on device"), std::string::npos)
      << s.error;
  EXPECT_EQ(s.recorded, 0U);
  EXPECT_EQ(s.unrecorded, 10U);
  StatusReport report;
  sink.addStatus(report);
  EXPECT_TRUE(report.stats.recorder.failed);
  EXPECT_EQ(report.stats.recorder.unrecorded, 10U);
}

// Status reports share the frames' bound: one that finds the queue full is dropped and counted.
TEST(McapRecording, AFullQueueDropsStatusesToo) {
  const fs::path path = tempFile("irpos_mcap_slow");
  RecorderOptions o;
  o.queue_frames = 2;
  o.record_status = true;
  // The disk "hangs" in the first frame until the test has filled the queue.
  std::promise<void> entered, release;
  std::shared_future<void> released = release.get_future().share();
  std::vector<McapChannelRow> rows = testRows();
  rows[0].from_frame = [&, first = true](const RecordedFrame&, McapBytes& out) mutable {
    if (first) {
      first = false;
      entered.set_value();
      released.wait();
    }
    out = text("x");
    return true;
  };
  RecorderSink sink(
      path.string(), [&] { return openMcapRecording(path.string(), rows); }, o);
  feed(sink, 0, 1);
  entered.get_future().wait();  // frame 0 is in work
  feed(sink, 1, 2);             // frames 1 and 2 wait: the queue is full
  sink.publishStatus({});
  feed(sink, 3, 1);
  release.set_value();
  sink.close();
  fs::remove(path);
  const RecorderStats s = sink.stats();
  EXPECT_FALSE(s.failed) << s.error;
  EXPECT_EQ(s.statuses_dropped, 1U);
  EXPECT_EQ(s.statuses, 0U);
  EXPECT_EQ(s.recorded, 3U);
  EXPECT_EQ(s.dropped, 1U);
}

// Two recordings (--record and --record-mcap) add up in the status report.
TEST(McapRecording, TwoRecordersAddUpInTheStatusReport) {
  const fs::path a = tempFile("irpos_mcap_a"), b = tempFile("irpos_mcap_b");
  RecorderSink one(a.string(), [&] { return openMcapRecording(a.string(), testRows()); });
  RecorderSink two(b.string(), [&] { return openMcapRecording(b.string(), testRows()); });
  feed(one, 0, 3);
  feed(two, 0, 4);
  one.close();
  two.close();
  fs::remove(a);
  fs::remove(b);
  FanoutSink both;
  both.add(one);
  both.add(two);
  StatusReport report;
  both.addStatus(report);
  EXPECT_TRUE(report.stats.recorder.active);
  EXPECT_EQ(report.stats.recorder.written, 7U);
}

}  // namespace
}  // namespace irpos::runtime
