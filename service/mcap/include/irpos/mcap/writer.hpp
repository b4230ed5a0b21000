// An MCAP writer (https://mcap.dev/spec, major version 0), written from the specification: no
// DDS, no threads, no compression library. The file it writes:
//   Magic Header
//   [Schema | Channel]* (data section, outside chunks, as they are added)
//   [Chunk MessageIndex*]* (each chunk closed at chunk_bytes or chunk_span_ns, whichever first)
//   DataEnd (CRC32 of every byte before it)
//   Summary: Schema* Channel* Statistics ChunkIndex*   (grouped by opcode)
//   SummaryOffset* (one per group)  Footer (summary CRC)  Magic
// Everything up to the last closed chunk's message indexes is on disk (one write() per chunk),
// so a process killed at any moment leaves a file that a streaming reader (which needs no
// summary) reads up to that chunk; close() adds the summary that indexed readers (Foxglove's
// seek) use.
//
// Chunks are uncompressed (compression ""): the bulk of a recording is JPEG frames, which zstd or
// lz4 would not shrink, the rest (fixes, poses, statuses at 60 Hz) is a few kB per second, and
// neither library is a dependency of ours; readers accept uncompressed chunks.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace irpos::mcap {

// A write that failed (disk full, unwritable path) or a misuse (unknown channel, a write after
// close()); the message names the file and the system's reason.
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where the file's bytes go, in order.
class Output {
 public:
  virtual ~Output() = default;
  // Appends `bytes`; throws McapError naming the destination and the reason.
  virtual void write(std::span<const std::uint8_t> bytes) = 0;
};

// A file, created or truncated. Throws McapError naming the path when it cannot be opened, and
// on a failed write (e.g. "cannot write 'x.mcap': No space left on device").
class FileOutput final : public Output {
 public:
  explicit FileOutput(std::string path);
  ~FileOutput() override;
  FileOutput(const FileOutput&) = delete;
  FileOutput& operator=(const FileOutput&) = delete;
  void write(std::span<const std::uint8_t> bytes) override;

 private:
  std::string path_;
  int fd_ = -1;
};

// A schema as the Schema record has it.
struct Schema {
  std::string name;      // e.g. "geometry_msgs/msg/PoseStamped"
  std::string encoding;  // "ros2msg", "jsonschema", ... (well-known schema encodings)
  std::string data;      // the schema text in that encoding
};

// A channel as the Channel record has it.
struct Channel {
  std::uint16_t schema_id = 0;                  // from addSchema(); 0: no schema
  std::string topic;                            // e.g. "/irpos/pose"
  std::string message_encoding;                 // "cdr", "json", ...
  std::map<std::string, std::string> metadata;  // e.g. ROS 2's offered_qos_profiles
};

struct WriterOptions {
  std::string profile;  // Header.profile ("ros2" when the CDR channels follow that profile)
  std::string library;  // Header.library: the writer's name and version, for debugging
  // A chunk is closed (written) once its records reach this many bytes...
  std::size_t chunk_bytes = 1 << 20;
  // ...or once its messages' log times span this many nanoseconds: what a kill -9 can lose.
  std::uint64_t chunk_span_ns = 1'000'000'000;
};

// Counts of what was written so far (the Statistics record's figures).
struct WriterStats {
  std::uint64_t messages = 0;       // Message records written or in the open chunk
  std::uint32_t chunks = 0;         // Chunk records written
  std::uint64_t bytes_written = 0;  // bytes handed to the Output
};

class Writer {
 public:
  // Writes the magic and the Header at once (throws McapError when that fails).
  Writer(std::unique_ptr<Output> out, WriterOptions options);
  // close() if not closed yet; an error there is swallowed (use close() to see it).
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Adds a schema / channel (ids 1, 2, ...) and writes its record into the data section now, so
  // a reader without the summary meets it before any message on it.
  std::uint16_t addSchema(const Schema& schema);
  std::uint16_t addChannel(const Channel& channel);

  // A message into the open chunk (closed first when full or old). log_time: when it was
  // recorded; publish_time: when it was produced; both nanoseconds since the Unix epoch.
  // Throws McapError for an unknown channel or a failed write.
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
             std::uint64_t publish_time_ns, std::span<const std::uint8_t> data);

  // Writes the open chunk, if it holds a message, and its message indexes.
  void flushChunk();
  // The open chunk, DataEnd, the summary, the summary offsets, the Footer and the magic.
  // Idempotent; later writes throw.
  void close();

  WriterStats stats() const { return stats_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_time = 0, end_time = 0;            // log times of its messages, ns
    std::uint64_t offset = 0, length = 0;                  // the Chunk record in the file, bytes
    std::map<std::uint16_t, std::uint64_t> index_offsets;  // channel -> its MessageIndex record
    std::uint64_t index_length = 0;                        // all its MessageIndex records, bytes
    std::uint64_t records_size = 0;                        // the chunk's records field, bytes
  };
  // Appends to the file, counting the data section's CRC while `in_data_` holds.
  void emit(const std::vector<std::uint8_t>& bytes);

  std::unique_ptr<Output> out_;
  WriterOptions options_;
  bool closed_ = false;
  bool in_data_ = true;  // bytes written so far belong to the data section (its CRC)
  std::uint32_t data_crc_ = 0;
  std::uint64_t offset_ = 0;       // bytes written to out_
  std::vector<Schema> schemas_;    // id = index + 1
  std::vector<Channel> channels_;  // id = index + 1
  // The open chunk: its records, and per channel (log time, offset in records) of each message.
  std::vector<std::uint8_t> chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::vector<ChunkIndex> chunk_indexes_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;  // messages per channel
  std::uint64_t start_ns_ = 0, end_ns_ = 0;                // log times of the file's messages
  WriterStats stats_;
};

// CRC-32 (ISO-HDLC, the zlib/PNG one MCAP uses): crc32Update(0, data) is the CRC of data, and
// crc32Update(crc32Update(0, a), b) that of a followed by b.
std::uint32_t crc32Update(std::uint32_t crc, std::span<const std::uint8_t> bytes);

}  // namespace irpos::mcap
