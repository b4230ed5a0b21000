#include "irpos/runtime/mcap_recording.hpp"

namespace irpos::runtime {
namespace {

class McapRecording final : public RecordingWriter {
 public:
  McapRecording(const std::string& path, std::vector<McapChannelRow> rows,
                const McapRecordingOptions& options)
      : rows_(std::move(rows)),
        writer_(std::make_unique<mcap::FileOutput>(path),
                {"", options.library, options.chunk_bytes, options.chunk_span_ns}) {
    for (const McapChannelRow& r : rows_) {
      const std::uint16_t schema =
          r.schema_encoding.empty()
              ? 0
              : writer_.addSchema({r.schema_name, r.schema_encoding, r.schema});
      ids_.push_back(writer_.addChannel({schema, r.topic, r.message_encoding, {}}));
    }
    sequences_.assign(rows_.size(), 0);
  }

  void write(const RecordedFrame& f) override {
    start(f.log_time_ns);
    for (std::size_t i = 0; i < rows_.size(); ++i) {
      if (rows_[i].from_frame && rows_[i].from_frame(f, bytes_)) {
        put(i, f.log_time_ns, f.system_stamp_ns);
      }
    }
  }

  void writeStatus(const RecordedStatus& s) override {
    start(s.log_time_ns);
    for (std::size_t i = 0; i < rows_.size(); ++i) {
      if (rows_[i].from_status && rows_[i].from_status(s, bytes_)) {
        put(i, s.log_time_ns, s.log_time_ns);
      }
    }
  }

  void finish() override { writer_.close(); }

 private:
  // The latched rows, before the first message.
  void start(std::int64_t log_time_ns) {
    if (started_) return;
    started_ = true;
    for (std::size_t i = 0; i < rows_.size(); ++i) {
      if (rows_[i].at_start && rows_[i].at_start(log_time_ns, bytes_)) {
        put(i, log_time_ns, log_time_ns);
      }
    }
  }
  void put(std::size_t row, std::int64_t log_time_ns, std::int64_t publish_time_ns) {
    writer_.write(ids_[row], ++sequences_[row], static_cast<std::uint64_t>(log_time_ns),
                  static_cast<std::uint64_t>(publish_time_ns), bytes_);
  }

  std::vector<McapChannelRow> rows_;
  mcap::Writer writer_;
  std::vector<std::uint16_t> ids_;        // channel id of each row
  std::vector<std::uint32_t> sequences_;  // last message sequence of each row
  McapBytes bytes_;                       // the message in work, reused
  bool started_ = false;                  // the at_start rows are written
};

}  // namespace

std::unique_ptr<RecordingWriter> openMcapRecording(const std::string& path,
                                                   std::vector<McapChannelRow> rows,
                                                   const McapRecordingOptions& options) {
  return std::make_unique<McapRecording>(path, std::move(rows), options);
}

}  // namespace irpos::runtime
