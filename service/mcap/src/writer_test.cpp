#include "irpos/mcap/writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string_view>

#include "irpos/mcap/reader.hpp"

namespace irpos::mcap {
namespace {

// Keeps every byte, like a file, and can fail on demand like a full disk.
class MemoryOutput final : public Output {
 public:
  explicit MemoryOutput(std::vector<std::uint8_t>& bytes, std::size_t limit = SIZE_MAX)
      : bytes_(bytes), limit_(limit) {}
  void write(std::span<const std::uint8_t> b) override {
    if (bytes_.size() + b.size() > limit_) {
      throw McapError("cannot write 'mem': No space left on device");
    }
    bytes_.insert(bytes_.end(), b.begin(), b.end());
  }

 private:
  std::vector<std::uint8_t>& bytes_;
  std::size_t limit_;
};

// The library's field reader, as a cursor over the file.
using Cursor = Fields;

std::span<const std::uint8_t> span(const std::vector<std::uint8_t>& b, std::size_t at,
                                   std::size_t n) {
  return {b.data() + at, n};
}

std::vector<std::uint8_t> payload(std::string_view s) {
  return {s.begin(), s.end()};
}

constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

TEST(McapCrc32, IsTheIsoHdlcCrc) {
  const auto check = payload("123456789");
  EXPECT_EQ(crc32Update(0, check), 0xCBF43926u);  // the CRC catalogue's check value
  // Incremental equals at once.
  const auto a = payload("1234"), b = payload("56789");
  EXPECT_EQ(crc32Update(crc32Update(0, a), b), 0xCBF43926u);
  EXPECT_EQ(crc32Update(0, {}), 0u);
  // Long enough for the eight-byte steps, split at an odd place: zlib.crc32 gives 0xb0c0df2a.
  std::vector<std::uint8_t> ramp;
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 256; ++i) ramp.push_back(static_cast<std::uint8_t>(i));
  }
  EXPECT_EQ(crc32Update(0, ramp), 0xb0c0df2au);
  const std::span<const std::uint8_t> all(ramp);
  EXPECT_EQ(crc32Update(crc32Update(0, all.first(333)), all.subspan(333)), 0xb0c0df2au);
}

// Writes two channels over several chunks and checks every record against the spec.
TEST(McapWriter, FileFollowsTheSpecWithIndexAndSummary) {
  std::vector<std::uint8_t> file;
  WriterOptions o;
  o.profile = "ros2";
  o.library = "irpos test";
  o.chunk_bytes = 300;  // a few messages per chunk
  {
    Writer w(std::make_unique<MemoryOutput>(file), o);
    const auto s = w.addSchema({"geometry_msgs/msg/PoseStamped", "ros2msg", "float64 x\n"});
    const auto c1 = w.addChannel({s, "/irpos/pose", "cdr", {{"offered_qos_profiles", ""}}});
    const auto c2 = w.addChannel({0, "/irpos/fix_json", "json", {}});
    ASSERT_EQ(c1, 1);
    ASSERT_EQ(c2, 2);
    for (std::uint32_t i = 0; i < 20; ++i) {
      const auto data = payload("message " + std::to_string(i));
      w.write(i % 3 == 0 ? c2 : c1, i, 1000 + i * 10, 900 + i * 10, data);
    }
    w.close();
    EXPECT_EQ(w.stats().messages, 20U);
    EXPECT_GT(w.stats().chunks, 2U);
  }
  ASSERT_GT(file.size(), 16U);
  ASSERT_TRUE(std::equal(kMagic.begin(), kMagic.end(), file.begin()));
  ASSERT_TRUE(std::equal(kMagic.begin(), kMagic.end(), file.end() - 8));

  // Footer: the last record before the trailing magic, 20 bytes of content.
  const std::size_t footer = file.size() - 8 - 9 - 20;
  ASSERT_EQ(file[footer], 0x02);
  Cursor f(file, footer + 9, file.size() - 8);
  const auto summary_start = static_cast<std::size_t>(f.le(8));
  const auto summary_offset_start = static_cast<std::size_t>(f.le(8));
  const auto summary_crc = static_cast<std::uint32_t>(f.le(4));
  EXPECT_EQ(summary_crc,
            crc32Update(0, span(file, summary_start, footer + 9 + 16 - summary_start)));

  // Data section: header, schema, channels, chunks each followed by message indexes, DataEnd.
  const auto data = records(file, 8, summary_start);
  ASSERT_GE(data.size(), 5U);
  EXPECT_EQ(data[0].op, 0x01);
  Cursor h(file, data[0].content, data[0].content + data[0].length);
  EXPECT_EQ(h.str(), "ros2");
  EXPECT_EQ(h.str(), "irpos test");
  EXPECT_EQ(data[1].op, 0x03);
  EXPECT_EQ(data[2].op, 0x04);
  EXPECT_EQ(data[3].op, 0x04);
  const Record& end = data.back();
  ASSERT_EQ(end.op, 0x0F);
  EXPECT_EQ(Cursor(file, end.content, end.content + 4).le(4),
            crc32Update(0, span(file, 0, end.start)));

  std::vector<std::size_t> chunk_offsets;
  std::map<std::size_t, std::size_t> message_index_records;  // offset -> channel
  std::uint64_t messages = 0, last_time = 0;
  for (std::size_t i = 4; i + 1 < data.size(); ++i) {
    const Record& r = data[i];
    if (r.op == 0x07) {
      message_index_records[r.start] =
          static_cast<std::size_t>(Cursor(file, r.content, r.content + 2).le(2));
      continue;
    }
    ASSERT_EQ(r.op, 0x06) << "record " << i;
    chunk_offsets.push_back(r.start);
    Cursor c(file, r.content, r.content + r.length);
    const auto start = c.le(8), stop = c.le(8), size = static_cast<std::size_t>(c.le(8));
    const auto crc = static_cast<std::uint32_t>(c.le(4));
    EXPECT_EQ(c.str(), "");
    ASSERT_EQ(c.le(8), size);
    const std::size_t body = c.at();
    EXPECT_EQ(crc, crc32Update(0, span(file, body, size)));
    // Its messages, and the message indexes after it pointing at them.
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> seen;
    for (const Record& m : records(file, body, body + size)) {
      ASSERT_EQ(m.op, 0x05);
      Cursor mc(file, m.content, m.content + m.length);
      const auto channel = static_cast<std::uint16_t>(mc.le(2));
      const auto seq = mc.le(4);
      const auto log_time = mc.le(8);
      const auto publish_time = mc.le(8);
      EXPECT_EQ(log_time, 1000 + seq * 10);
      EXPECT_EQ(publish_time, 900 + seq * 10);
      EXPECT_EQ(channel, seq % 3 == 0 ? 2 : 1);
      EXPECT_GE(log_time, start);
      EXPECT_LE(log_time, stop);
      EXPECT_GT(log_time, last_time);
      last_time = log_time;
      seen[channel].emplace_back(log_time, m.start - body);
      ++messages;
    }
    for (std::size_t k = 0; k < seen.size(); ++k) {
      const Record& mi = data[i + 1 + k];
      ASSERT_EQ(mi.op, 0x07);
      Cursor mc(file, mi.content, mi.content + mi.length);
      const auto channel = static_cast<std::uint16_t>(mc.le(2));
      const auto bytes = mc.le(4);
      std::vector<std::pair<std::uint64_t, std::uint64_t>> entries;
      for (std::uint64_t e = 0; e < bytes / 16; ++e) {
        const auto t = mc.le(8);
        entries.emplace_back(t, mc.le(8));
      }
      EXPECT_EQ(entries, seen[channel]) << "channel " << channel;
    }
  }
  EXPECT_EQ(messages, 20U);

  // Summary: schema, channels, statistics, chunk indexes, grouped; then one offset per group.
  const auto summary = records(file, summary_start, summary_offset_start);
  std::vector<std::uint8_t> ops;
  for (const Record& r : summary) ops.push_back(r.op);
  std::vector<std::uint8_t> want = {0x03, 0x04, 0x04, 0x0B};
  want.insert(want.end(), chunk_offsets.size(), 0x08);
  EXPECT_EQ(ops, want);
  const Record& stats = summary[3];
  Cursor st(file, stats.content, stats.content + stats.length);
  EXPECT_EQ(st.le(8), 20U);  // messages
  EXPECT_EQ(st.le(2), 1U);   // schemas
  EXPECT_EQ(st.le(4), 2U);   // channels
  EXPECT_EQ(st.le(4), 0U);   // attachments
  EXPECT_EQ(st.le(4), 0U);   // metadata
  EXPECT_EQ(st.le(4), chunk_offsets.size());
  EXPECT_EQ(st.le(8), 1000U);
  EXPECT_EQ(st.le(8), 1190U);
  EXPECT_EQ(st.le(4), 2U * 10);  // two (channel, count) entries
  EXPECT_EQ(st.le(2), 1U);
  EXPECT_EQ(st.le(8), 13U);
  EXPECT_EQ(st.le(2), 2U);
  EXPECT_EQ(st.le(8), 7U);
  for (std::size_t k = 0; k < chunk_offsets.size(); ++k) {
    const Record& r = summary[4 + k];
    Cursor ci(file, r.content, r.content + r.length);
    ci.skip(16);
    EXPECT_EQ(ci.le(8), chunk_offsets[k]);
    const auto chunk_length = ci.le(8);
    EXPECT_EQ(file[chunk_offsets[k]], 0x06);
    EXPECT_EQ(Cursor(file, chunk_offsets[k] + 1, file.size()).le(8) + 9, chunk_length);
    const auto map_bytes = ci.le(4);
    std::uint64_t index_total = 0;
    for (std::uint64_t e = 0; e < map_bytes / 10; ++e) {
      const auto channel = ci.le(2);
      const auto off = static_cast<std::size_t>(ci.le(8));
      ASSERT_TRUE(message_index_records.count(off)) << "offset " << off;
      EXPECT_EQ(message_index_records[off], channel);
      index_total += 9 + Cursor(file, off + 1, file.size()).le(8);
    }
    EXPECT_EQ(ci.le(8), index_total);
    EXPECT_EQ(ci.str(), "");
    EXPECT_EQ(ci.le(8), ci.le(8));  // compressed == uncompressed size
  }
  const auto offsets = records(file, summary_offset_start, footer);
  ASSERT_EQ(offsets.size(), 4U);  // schema, channel, statistics, chunk index groups
  for (const Record& r : offsets) {
    ASSERT_EQ(r.op, 0x0E);
    Cursor so(file, r.content, r.content + r.length);
    const auto op = static_cast<std::uint8_t>(so.le(1));
    const auto start = static_cast<std::size_t>(so.le(8));
    const auto length = static_cast<std::size_t>(so.le(8));
    const auto group = records(file, start, start + length);
    ASSERT_FALSE(group.empty());
    for (const Record& g : group) EXPECT_EQ(g.op, op);
    EXPECT_EQ(group.back().start + 9 + group.back().length, start + length);
  }
}

// What a kill -9 leaves: no summary, yet every closed chunk is complete and holds its messages.
TEST(McapWriter, ClosedChunksAreOnDiskBeforeClose) {
  std::vector<std::uint8_t> file;
  WriterOptions o;
  o.chunk_bytes = 1 << 20;
  o.chunk_span_ns = 100;  // a chunk per 100 ns of log time
  auto w = std::make_unique<Writer>(std::make_unique<MemoryOutput>(file), o);
  const auto c = w->addChannel({0, "/t", "json", {}});
  for (std::uint32_t i = 0; i < 10; ++i) w->write(c, i, i * 30, i * 30, payload("{}"));
  // 0..90 in one chunk, 120..210 in the next, 240..270 still open: 8 messages on disk.
  EXPECT_EQ(w->stats().chunks, 2U);
  const StreamRead on_disk = readStream(file);
  EXPECT_FALSE(on_disk.complete);
  ASSERT_EQ(on_disk.messages.size(), 8U);
  EXPECT_EQ(on_disk.messages.back().log_time_ns, 210U);
  w.reset();  // the destructor closes
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), file.end() - 8));
}

// A file cut anywhere (a kill -9 during a write) reads up to its last complete record, and the
// messages it gives are a prefix of the complete file's.
TEST(McapReader, AFileCutAnywhereReadsUpToItsLastCompleteRecord) {
  std::vector<std::uint8_t> file;
  WriterOptions o;
  o.chunk_bytes = 200;
  {
    Writer w(std::make_unique<MemoryOutput>(file), o);
    const auto c = w.addChannel({0, "/t", "json", {}});
    for (std::uint32_t i = 0; i < 30; ++i)
      w.write(c, i + 1, i, i, payload("{\"i\":" + std::to_string(i) + "}"));
  }
  const StreamRead whole = readStream(file);
  EXPECT_TRUE(whole.complete);
  ASSERT_EQ(whole.messages.size(), 30U);
  ASSERT_EQ(whole.channels.size(), 1U);
  EXPECT_EQ(whole.channels.at(1).topic, "/t");
  std::size_t last = 0;
  for (std::size_t cut = 8; cut < file.size(); ++cut) {
    const std::vector<std::uint8_t> part(file.begin(), file.begin() + static_cast<long>(cut));
    const StreamRead r = readStream(part);
    EXPECT_FALSE(r.complete) << cut;
    ASSERT_GE(r.messages.size(), last) << cut;
    for (std::size_t i = 0; i < r.messages.size(); ++i) {
      ASSERT_EQ(r.messages[i].sequence, i + 1) << cut;
    }
    last = r.messages.size();
  }
  EXPECT_EQ(last, 30U);  // cut inside the summary: every chunk is whole
  // A damaged chunk is named: a byte of the first chunk's last message changed.
  for (const Record& r : records(file, 8, file.size())) {
    if (r.op != 0x06) continue;
    file[r.content + r.length - 2] ^= 0xff;
    break;
  }
  EXPECT_THROW(readStream(file), McapError);
}

TEST(McapWriter, FullDiskIsAnErrorNamingTheReason) {
  std::vector<std::uint8_t> file;
  WriterOptions o;
  o.chunk_bytes = 64;
  Writer w(std::make_unique<MemoryOutput>(file, 400), o);
  const auto c = w.addChannel({0, "/t", "json", {}});
  try {
    for (std::uint32_t i = 0; i < 100; ++i) w.write(c, i, i, i, payload("0123456789abcdef"));
    FAIL() << "no error";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos);
  }
}

TEST(McapWriter, MisuseIsNamed) {
  std::vector<std::uint8_t> file;
  Writer w(std::make_unique<MemoryOutput>(file), {});
  EXPECT_THROW(w.addChannel({3, "/t", "cdr", {}}), McapError);  // schema 3 does not exist
  EXPECT_THROW(w.write(1, 0, 0, 0, {}), McapError);             // no channel 1
  w.close();
  EXPECT_THROW(w.addChannel({0, "/t", "json", {}}), McapError);
}

TEST(McapFileOutput, ErrorsNameThePathAndTheReason) {
  const std::string bad = "/proc/self/no/such/dir/x.mcap";
  try {
    FileOutput out(bad);
    FAIL() << "opened " << bad;
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
  // /dev/full: every write fails with ENOSPC, as on a full disk.
  FileOutput full("/dev/full");
  const auto bytes = payload("x");
  try {
    full.write(bytes);
    FAIL() << "wrote to /dev/full";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("'/dev/full': No space left on device"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace irpos::mcap
