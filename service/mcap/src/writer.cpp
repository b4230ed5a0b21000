#include "irpos/mcap/writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

namespace irpos::mcap {
namespace {

// Record opcodes (spec, "Records").
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

// Little-endian serialization (spec, "Serialization") into a growing byte vector.
class Bytes {
 public:
  explicit Bytes(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void raw(std::span<const std::uint8_t> b) { out_.insert(out_.end(), b.begin(), b.end()); }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    out_.insert(out_.end(), s.begin(), s.end());
  }
  // Starts a uint32 (maps, arrays) or uint64 (records) length prefix; end() fills it in.
  std::size_t begin(int width) {
    const std::size_t at = out_.size();
    out_.resize(at + static_cast<std::size_t>(width));
    return at;
  }
  void end(std::size_t at, int width) {
    const std::uint64_t n = out_.size() - at - static_cast<std::size_t>(width);
    for (int i = 0; i < width; ++i) out_[at + static_cast<std::size_t>(i)] = (n >> (8 * i)) & 0xff;
  }
  // Map<K, V> (and Array): a uint32 byte length, then each(key, value) for every entry.
  template <typename M, typename F>
  void map(const M& entries, F&& each) {
    const std::size_t at = begin(4);
    for (const auto& [k, v] : entries) each(k, v);
    end(at, 4);
  }
  // <opcode><uint64 content length><content written by f>
  template <typename F>
  void record(std::uint8_t op, F&& f) {
    u8(op);
    const std::size_t at = begin(8);
    f();
    end(at, 8);
  }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t>& out_;
};

// The bytes `f` writes into a fresh Bytes.
template <typename F>
std::vector<std::uint8_t> bytesOf(F&& f) {
  std::vector<std::uint8_t> buf;
  Bytes b(buf);
  f(b);
  return buf;
}

void schemaRecord(Bytes& b, std::uint16_t id, const Schema& s) {
  b.record(kSchema, [&] {
    b.u16(id);
    b.str(s.name);
    b.str(s.encoding);
    b.u32(static_cast<std::uint32_t>(s.data.size()));
    b.raw({reinterpret_cast<const std::uint8_t*>(s.data.data()), s.data.size()});
  });
}

void channelRecord(Bytes& b, std::uint16_t id, const Channel& c) {
  b.record(kChannel, [&] {
    b.u16(id);
    b.u16(c.schema_id);
    b.str(c.topic);
    b.str(c.message_encoding);
    b.map(c.metadata, [&](const std::string& k, const std::string& v) {
      b.str(k);
      b.str(v);
    });
  });
}

// Slicing-by-8 tables (Intel's method): table[k][b] is the CRC of byte b followed by k zero
// bytes, so eight bytes are folded per step instead of one (the writer CRCs every byte twice:
// the chunk's records, then the data section).
using CrcTables = std::array<std::array<std::uint32_t, 256>, 8>;

const CrcTables& crcTables() {
  static const CrcTables tables = [] {
    CrcTables t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[0][i] = c;
    }
    for (std::size_t k = 1; k < 8; ++k) {
      for (std::size_t i = 0; i < 256; ++i) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xff];
    }
    return t;
  }();
  return tables;
}

}  // namespace

std::uint32_t crc32Update(std::uint32_t crc, std::span<const std::uint8_t> bytes) {
  const CrcTables& t = crcTables();
  std::uint32_t c = ~crc;
  const std::uint8_t* p = bytes.data();
  std::size_t n = bytes.size();
  for (; n >= 8; n -= 8, p += 8) {
    const std::uint32_t lo = c ^ (std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 |
                                  std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24);
    c = t[7][lo & 0xff] ^ t[6][(lo >> 8) & 0xff] ^ t[5][(lo >> 16) & 0xff] ^ t[4][lo >> 24] ^
        t[3][p[4]] ^ t[2][p[5]] ^ t[1][p[6]] ^ t[0][p[7]];
  }
  for (; n > 0; --n, ++p) c = t[0][(c ^ *p) & 0xff] ^ (c >> 8);
  return ~c;
}

FileOutput::FileOutput(std::string path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw McapError("cannot create '" + path_ + "': " + std::strerror(errno));
}

FileOutput::~FileOutput() {
  if (fd_ >= 0) ::close(fd_);
}

void FileOutput::write(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw McapError("cannot write '" + path_ +
                      "': " + std::strerror(n < 0 ? errno : ENOSPC));  // 0: nothing fit
    }
    done += static_cast<std::size_t>(n);
  }
}

Writer::Writer(std::unique_ptr<Output> out, WriterOptions options)
    : out_(std::move(out)), options_(std::move(options)) {
  std::vector<std::uint8_t> buf(kMagic.begin(), kMagic.end());
  Bytes b(buf);
  b.record(kHeader, [&] {
    b.str(options_.profile);
    b.str(options_.library);
  });
  emit(buf);
}

Writer::~Writer() {
  try {
    close();
  } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): a destructor cannot report
  }
}

void Writer::emit(const std::vector<std::uint8_t>& bytes) {
  out_->write(bytes);
  if (in_data_) data_crc_ = crc32Update(data_crc_, bytes);
  offset_ += bytes.size();
  stats_.bytes_written = offset_;
}

std::uint16_t Writer::addSchema(const Schema& schema) {
  if (closed_) throw McapError("addSchema after close()");
  schemas_.push_back(schema);
  const auto id = static_cast<std::uint16_t>(schemas_.size());
  emit(bytesOf([&](Bytes& b) { schemaRecord(b, id, schema); }));
  return id;
}

std::uint16_t Writer::addChannel(const Channel& channel) {
  if (closed_) throw McapError("addChannel after close()");
  if (channel.schema_id > schemas_.size()) {
    throw McapError("channel '" + channel.topic + "': unknown schema id " +
                    std::to_string(channel.schema_id));
  }
  channels_.push_back(channel);
  const auto id = static_cast<std::uint16_t>(channels_.size());
  emit(bytesOf([&](Bytes& b) { channelRecord(b, id, channel); }));
  return id;
}

void Writer::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                   std::uint64_t publish_time_ns, std::span<const std::uint8_t> data) {
  if (closed_) throw McapError("write after close()");
  if (channel_id == 0 || channel_id > channels_.size()) {
    throw McapError("unknown channel id " + std::to_string(channel_id));
  }
  // Time bound first, so that a chunk never spans more than chunk_span_ns of log time.
  if (!chunk_.empty() && log_time_ns >= chunk_start_ns_ &&
      log_time_ns - chunk_start_ns_ >= options_.chunk_span_ns) {
    flushChunk();
  }
  if (chunk_.empty()) {
    chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
  }
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  Bytes b(chunk_);
  b.record(kMessage, [&] {
    b.u16(channel_id);
    b.u32(sequence);
    b.u64(log_time_ns);
    b.u64(publish_time_ns);
    b.raw(data);
  });
  if (stats_.messages == 0) start_ns_ = end_ns_ = log_time_ns;
  start_ns_ = std::min(start_ns_, log_time_ns);
  end_ns_ = std::max(end_ns_, log_time_ns);
  ++channel_counts_[channel_id];
  ++stats_.messages;
  if (chunk_.size() >= options_.chunk_bytes) flushChunk();
}

void Writer::flushChunk() {
  if (chunk_.empty()) return;
  ChunkIndex ci;
  ci.start_time = chunk_start_ns_;
  ci.end_time = chunk_end_ns_;
  ci.offset = offset_;
  ci.records_size = chunk_.size();
  // The chunk and its message indexes in one buffer, one write: a kill leaves all of them or a
  // prefix that a streaming reader sees as a truncated last record.
  std::vector<std::uint8_t> buf;
  buf.reserve(chunk_.size() + 128);
  Bytes b(buf);
  b.record(kChunk, [&] {
    b.u64(chunk_start_ns_);
    b.u64(chunk_end_ns_);
    b.u64(chunk_.size());
    b.u32(crc32Update(0, chunk_));
    b.str("");  // uncompressed (see the header)
    b.u64(chunk_.size());
    b.raw(chunk_);
  });
  ci.length = buf.size();
  // No structured binding here: clang 14 cannot capture one in a lambda (C++20's P1091).
  for (const auto& channel_entries : chunk_index_) {
    const auto channel = channel_entries.first;
    const auto& entries = channel_entries.second;
    ci.index_offsets[channel] = offset_ + buf.size();
    b.record(kMessageIndex, [&] {
      b.u16(channel);
      b.map(entries, [&](std::uint64_t time, std::uint64_t off) {
        b.u64(time);
        b.u64(off);
      });
    });
  }
  ci.index_length = offset_ + buf.size() - ci.offset - ci.length;
  emit(buf);
  chunk_indexes_.push_back(std::move(ci));
  ++stats_.chunks;
  chunk_.clear();
  chunk_index_.clear();
}

void Writer::close() {
  if (closed_) return;
  flushChunk();
  closed_ = true;
  std::vector<std::uint8_t> buf;
  Bytes b(buf);
  b.record(kDataEnd, [&] { b.u32(data_crc_); });
  emit(buf);
  in_data_ = false;

  // The summary, grouped by opcode; each group's place for its SummaryOffset record.
  const std::uint64_t summary_start = offset_;
  buf.clear();
  struct Group {
    std::uint8_t op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t op, auto&& f) {
    const std::size_t before = buf.size();
    f();
    if (buf.size() > before) groups.push_back({op, summary_start + before, buf.size() - before});
  };
  group(kSchema, [&] {
    for (std::size_t i = 0; i < schemas_.size(); ++i) {
      schemaRecord(b, static_cast<std::uint16_t>(i + 1), schemas_[i]);
    }
  });
  group(kChannel, [&] {
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      channelRecord(b, static_cast<std::uint16_t>(i + 1), channels_[i]);
    }
  });
  group(kStatistics, [&] {
    b.record(kStatistics, [&] {
      b.u64(stats_.messages);
      b.u16(static_cast<std::uint16_t>(schemas_.size()));
      b.u32(static_cast<std::uint32_t>(channels_.size()));
      b.u32(0);  // attachments
      b.u32(0);  // metadata
      b.u32(stats_.chunks);
      b.u64(start_ns_);
      b.u64(end_ns_);
      b.map(channel_counts_, [&](std::uint16_t channel, std::uint64_t n) {
        b.u16(channel);
        b.u64(n);
      });
    });
  });
  group(kChunkIndex, [&] {
    for (const ChunkIndex& ci : chunk_indexes_) {
      b.record(kChunkIndex, [&] {
        b.u64(ci.start_time);
        b.u64(ci.end_time);
        b.u64(ci.offset);
        b.u64(ci.length);
        b.map(ci.index_offsets, [&](std::uint16_t channel, std::uint64_t off) {
          b.u16(channel);
          b.u64(off);
        });
        b.u64(ci.index_length);
        b.str("");
        b.u64(ci.records_size);  // compressed size: the same, uncompressed
        b.u64(ci.records_size);
      });
    }
  });
  const std::uint64_t summary_offset_start = summary_start + buf.size();
  for (const Group& g : groups) {
    b.record(kSummaryOffset, [&] {
      b.u8(g.op);
      b.u64(g.start);
      b.u64(g.length);
    });
  }
  // The footer's summary CRC covers the summary, the summary offsets and the footer up to the
  // CRC field itself.
  b.u8(kFooter);
  b.u64(8 + 8 + 4);
  b.u64(summary_start);
  b.u64(summary_offset_start);
  b.u32(crc32Update(0, buf));
  b.raw(kMagic);
  emit(buf);
}

}  // namespace irpos::mcap
