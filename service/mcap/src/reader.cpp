#include "irpos/mcap/reader.hpp"

#include <algorithm>

namespace irpos::mcap {
namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

Channel channelOf(std::span<const std::uint8_t> b, const Record& r, std::uint16_t& id) {
  Fields f(b, r.content, r.content + r.length);
  id = static_cast<std::uint16_t>(f.le(2));
  Channel c;
  c.schema_id = static_cast<std::uint16_t>(f.le(2));
  c.topic = f.str();
  c.message_encoding = f.str();
  const std::size_t map_end = f.at() + static_cast<std::size_t>(f.le(4));
  while (f.at() < map_end) {
    std::string k = f.str();
    c.metadata[k] = f.str();
  }
  return c;
}

MessageRecord messageOf(std::span<const std::uint8_t> b, const Record& r) {
  Fields f(b, r.content, r.content + r.length);
  MessageRecord m;
  m.channel_id = static_cast<std::uint16_t>(f.le(2));
  m.sequence = static_cast<std::uint32_t>(f.le(4));
  m.log_time_ns = f.le(8);
  m.publish_time_ns = f.le(8);
  m.data.assign(b.begin() + static_cast<std::ptrdiff_t>(f.at()),
                b.begin() + static_cast<std::ptrdiff_t>(r.content + r.length));
  return m;
}

}  // namespace

std::uint64_t Fields::le(int n) {
  need(static_cast<std::size_t>(n));
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= std::uint64_t{b_[at_ + static_cast<std::size_t>(i)]} << (8 * i);
  at_ += static_cast<std::size_t>(n);
  return v;
}

std::string Fields::str() {
  const auto n = static_cast<std::size_t>(le(4));
  need(n);
  std::string s(reinterpret_cast<const char*>(b_.data() + at_), n);
  at_ += n;
  return s;
}

void Fields::skip(std::size_t n) {
  need(n);
  at_ += n;
}

void Fields::need(std::size_t n) const {
  if (n > end_ - at_) throw McapError("malformed MCAP record at byte " + std::to_string(at_));
}

std::vector<Record> records(std::span<const std::uint8_t> bytes, std::size_t begin,
                            std::size_t end) {
  std::vector<Record> out;
  end = std::min(end, bytes.size());
  std::size_t at = begin;
  while (at < end && end - at >= 9) {
    std::uint64_t len = 0;
    for (int i = 0; i < 8; ++i)
      len |= std::uint64_t{bytes[at + 1 + static_cast<std::size_t>(i)]} << (8 * i);
    if (len > end - at - 9) break;
    out.push_back({bytes[at], at, at + 9, static_cast<std::size_t>(len)});
    at += 9 + static_cast<std::size_t>(len);
  }
  return out;
}

StreamRead readStream(std::span<const std::uint8_t> file) {
  if (file.size() < 8 || !std::equal(kMagic, kMagic + 8, file.begin())) {
    throw McapError("not an MCAP file: no leading magic");
  }
  StreamRead out;
  for (const Record& r : records(file, 8, file.size())) {
    if (r.op == 0x04) {
      std::uint16_t id = 0;
      Channel c = channelOf(file, r, id);
      out.channels.emplace(id, std::move(c));
    } else if (r.op == 0x05) {
      out.messages.push_back(messageOf(file, r));
    } else if (r.op == 0x06) {
      Fields f(file, r.content, r.content + r.length);
      f.le(8);
      f.le(8);
      const std::uint64_t size = f.le(8);
      const auto crc = static_cast<std::uint32_t>(f.le(4));
      if (!f.str().empty()) throw McapError("compressed chunk: not supported by this reader");
      const std::uint64_t n = f.le(8);
      if (n != size || n > f.left())
        throw McapError("malformed chunk at byte " + std::to_string(r.start));
      const auto body = file.subspan(f.at(), static_cast<std::size_t>(n));
      if (crc != 0 && crc32Update(0, body) != crc) {
        throw McapError("chunk at byte " + std::to_string(r.start) + ": CRC mismatch");
      }
      for (const Record& m : records(file, f.at(), f.at() + static_cast<std::size_t>(n))) {
        if (m.op == 0x05) out.messages.push_back(messageOf(file, m));
      }
    } else if (r.op == 0x0F) {
      break;  // DataEnd: the summary repeats the channels
    }
  }
  // Magic, Footer (opcode, length, 20 bytes), magic at the end.
  constexpr std::size_t kTail = 1 + 8 + 20 + 8;
  out.complete = file.size() >= 8 + kTail && std::equal(kMagic, kMagic + 8, file.end() - 8) &&
                 file[file.size() - kTail] == 0x02;
  return out;
}

}  // namespace irpos::mcap
