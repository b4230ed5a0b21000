// libFuzzer target: the MAVLink parser of irpos-mavlink (what a flight controller, or anything on
// its UDP port, sends us), and the link that acts on what it parses (TIMESYNC answers, HEARTBEAT).
// Input: byte 0 sets the chunk size (1..32) the bytes are fed in; the rest is the byte stream.
// Oracle: every frame parsed, written again by encodeFrame, parses back to the same message.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "irpos/mavlink/link.hpp"

namespace {

using namespace irpos::mavlink;

// A transport whose input is the fuzz bytes, in chunks; what the link writes is parsed too.
class FuzzTransport : public Transport {
 public:
  FuzzTransport(const std::uint8_t* data, std::size_t size, std::size_t chunk)
      : data_(data), size_(size), chunk_(chunk) {}
  OpenStatus open(std::string&) override { return OpenStatus::Ok; }
  void close() override {}
  bool isOpen() const override { return true; }
  WriteStatus write(std::span<const std::uint8_t> f, std::string&) override {
    if (own_.feed(f).size() != 1) std::abort();  // each write is exactly one valid frame
    return WriteStatus::Ok;
  }
  ReadResult read(std::span<std::uint8_t> buffer, std::string&) override {
    const std::size_t n = std::min({chunk_, size_ - at_, buffer.size()});
    std::memcpy(buffer.data(), data_ + at_, n);
    at_ += n;
    return {n, false};
  }
  int pollFd() const override { return -1; }
  std::string describe() const override { return "fuzz"; }
  bool done() const { return at_ == size_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t chunk_;
  std::size_t at_ = 0;
  Parser own_;
};

void checkRoundTrip(const Frame& f) {
  const std::optional<MessageSpec> spec = findSpec(f.message_id);
  if (!spec) std::abort();  // the parser passes known messages only
  const std::size_t n = std::min<std::size_t>(f.payload_length, spec->max_length);
  const auto bytes = encodeFrame(*spec, f.header, std::span(f.payload).first(n));
  Parser p;
  const std::vector<Frame> again = p.feed(bytes);
  if (again.size() != 1 || again[0].message_id != f.message_id ||
      again[0].header.sequence != f.header.sequence ||
      !std::equal(f.payload.begin(), f.payload.begin() + static_cast<std::ptrdiff_t>(n),
                  again[0].payload.begin())) {
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + (data[0] & 31u);
  ++data;
  --size;
  Parser parser;
  for (std::size_t i = 0; i < size; i += chunk) {
    for (const Frame& f : parser.feed(std::span(data + i, std::min(chunk, size - i)))) {
      if (f.payload_length > kMaxPayload) std::abort();
      checkRoundTrip(f);
      readHeartbeat(f);
      readTimesync(f);
    }
  }
  // The same bytes through a link: it answers what it must, never crashes or loops.
  BodySlot slot;
  std::int64_t now = 1'000'000'000;
  auto transport = std::make_unique<FuzzTransport>(data, size, chunk);
  FuzzTransport& t = *transport;
  Link link(
      {}, std::move(transport), slot, [&] { return now; }, [&] { return now; });
  for (int steps = 0; steps < 10'000 && !t.done(); ++steps) {
    link.step();
    now += 10'000'000;
  }
  return 0;
}
