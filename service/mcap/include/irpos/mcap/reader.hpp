// A small MCAP reader for what Writer writes: the records of a byte range and the messages of a
// file read front to back (a streaming read: no summary needed, so it reads a file whose writer
// was killed, up to its last complete record). For tests and inspection; uncompressed chunks
// only (a compressed one is an McapError, as is a malformed record).
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "irpos/mcap/writer.hpp"

namespace irpos::mcap {

// One record: <opcode><uint64 length><content>, by its place in the byte range it came from.
struct Record {
  std::uint8_t op = 0;      // opcode
  std::size_t start = 0;    // offset of the opcode
  std::size_t content = 0;  // offset of the content
  std::size_t length = 0;   // content length, bytes
};

// Little-endian fields (spec, "Serialization") of bytes[at, end), read in order; reading past
// `end` is an McapError naming the offset.
class Fields {
 public:
  Fields(std::span<const std::uint8_t> bytes, std::size_t at, std::size_t end)
      : b_(bytes), at_(at), end_(end) {}
  std::uint64_t le(int n);  // an n-byte unsigned integer
  std::string str();        // a String (uint32 length, bytes)
  void skip(std::size_t n);
  std::size_t at() const { return at_; }
  std::size_t left() const { return end_ - at_; }

 private:
  void need(std::size_t n) const;
  std::span<const std::uint8_t> b_;
  std::size_t at_, end_;
};

// The records in bytes[begin, end), in order; stops before a record that does not fit (a file cut
// in the middle of a record).
std::vector<Record> records(std::span<const std::uint8_t> bytes, std::size_t begin,
                            std::size_t end);

// A Message record's fields.
struct MessageRecord {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::vector<std::uint8_t> data;
};

// What a streaming read of a file finds.
struct StreamRead {
  std::map<std::uint16_t, Channel> channels;  // by channel id
  std::vector<MessageRecord> messages;        // in file order (chunks' contents included)
  bool complete = false;                      // the file ends with a Footer and the magic
};

// Reads from the leading magic on: Channel records, Messages (also those in chunks, whose CRC is
// checked). Throws McapError for a missing magic, a chunk whose CRC differs, a compressed chunk.
StreamRead readStream(std::span<const std::uint8_t> file);

}  // namespace irpos::mcap
