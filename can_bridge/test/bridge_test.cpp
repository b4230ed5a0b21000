// The bridge's logic with a fake socket and an injected clock: failsafe timing, heartbeat,
// drop-oldest on a full TX queue, rate limit, reopening with backoff, fatal without AF_CAN.
#include "irpos/can/bridge.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <memory>

namespace irpos::can {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// Records every frame written with the fake time; scripted failures.
struct FakeBus {
  struct Written {
    CanFrame frame;
    std::int64_t at_ns;
  };
  std::vector<Written> written;
  std::deque<OpenStatus> open_results;  // next results of open(), Ok when empty
  std::vector<std::int64_t> open_attempts;
  std::int64_t accept = -1;  // frames accepted before ENOBUFS, -1: unlimited
  bool link_down = false;    // writes fail with ENETDOWN
  ErrorFrames next_errors;
  std::int64_t now = 0;
};

class FakeSocket final : public CanSocket {
 public:
  explicit FakeSocket(FakeBus& bus) : bus_(bus) {}
  OpenStatus open(std::string& error) override {
    bus_.open_attempts.push_back(bus_.now);
    OpenStatus st = OpenStatus::Ok;
    if (!bus_.open_results.empty()) {
      st = bus_.open_results.front();
      bus_.open_results.pop_front();
    }
    open_ = st == OpenStatus::Ok;
    if (!open_) error = "fake open failure";
    return st;
  }
  void close() override { open_ = false; }
  bool isOpen() const override { return open_; }
  WriteStatus write(const CanFrame& frame, std::string& error) override {
    if (bus_.link_down) {
      error = "Network is down";
      return WriteStatus::LinkDown;
    }
    if (bus_.accept == 0) return WriteStatus::QueueFull;
    if (bus_.accept > 0) --bus_.accept;
    bus_.written.push_back({frame, bus_.now});
    return WriteStatus::Ok;
  }
  ErrorFrames drainErrorFrames() override { return std::exchange(bus_.next_errors, {}); }

 private:
  FakeBus& bus_;
  bool open_ = false;
};

vision::Fix validFix(double x) {
  vision::Fix f;
  f.status = vision::FixStatus::Ok;
  f.position_m = {x, 2.0, 1.5};
  return f;
}

struct Rig {
  explicit Rig(BridgeOptions o = {})
      : bridge(o, std::make_unique<FakeSocket>(bus), slot, [this] { return bus.now; }) {}
  void at(std::int64_t t_ms) { bus.now = t_ms * kMs; }
  void fix(double x) { slot.put(validFix(x), bus.now); }
  // Steps now and at every time step() asks for before `until_ms` (as the CAN thread does),
  // then sets the clock to until_ms.
  void runUntil(std::int64_t until_ms) {
    for (;;) {
      const std::int64_t next = bridge.step();
      if (next >= until_ms * kMs) break;
      bus.now = std::max(bus.now, next);
    }
    bus.now = until_ms * kMs;
  }
  std::vector<FakeBus::Written> frames(FrameOffset o) const {
    std::vector<FakeBus::Written> out;
    for (const auto& w : bus.written) {
      if (w.frame.id == 0x300u + static_cast<std::uint32_t>(o)) out.push_back(w);
    }
    return out;
  }
  static BridgeState state(const CanFrame& status) {
    return static_cast<BridgeState>(status.data[2] & 0x0F);
  }
  static std::int16_t posX(const CanFrame& f) {
    return static_cast<std::int16_t>(f.data[2] | (f.data[3] << 8));
  }

  FakeBus bus;
  FixSlot slot;
  Bridge bridge;
};

TEST(Bridge, HeartbeatWithoutFixSaysStale) {
  Rig r;
  r.runUntil(1000);
  const auto status = r.frames(FrameOffset::Status);
  ASSERT_EQ(status.size(), 10u);  // 0, 100, ..., 900 ms at 10 Hz
  for (std::size_t i = 0; i < status.size(); ++i) {
    EXPECT_EQ(status[i].at_ns, static_cast<std::int64_t>(i) * 100 * kMs);
    EXPECT_EQ(Rig::state(status[i].frame), BridgeState::Stale);
  }
  EXPECT_TRUE(r.frames(FrameOffset::Position).empty());
}

TEST(Bridge, FixesGoOutAtOnceAndStatusTurnsOk) {
  Rig r;
  r.runUntil(5);
  r.fix(1.234);
  r.runUntil(10);
  const auto pos = r.frames(FrameOffset::Position);
  ASSERT_EQ(pos.size(), 1u);
  EXPECT_EQ(pos[0].at_ns, 5 * kMs);
  EXPECT_EQ(Rig::posX(pos[0].frame), 1234);
  EXPECT_EQ(r.frames(FrameOffset::Orientation).size(), 1u);
  EXPECT_EQ(r.frames(FrameOffset::Quality).size(), 1u);
  EXPECT_EQ(r.frames(FrameOffset::LedSet).size(), 1u);  // the fourth frame of the fix
  const auto status = r.frames(FrameOffset::Status);
  ASSERT_EQ(status.size(), 2u);  // t=0 Stale, then the change to Ok right away
  EXPECT_EQ(Rig::state(status[1].frame), BridgeState::Ok);
  EXPECT_EQ(status[1].at_ns, 5 * kMs);
  const BridgeCounters c = r.bridge.counters();
  EXPECT_EQ(c.fixes_received, 1u);
  EXPECT_EQ(c.fixes_sent, 1u);
  EXPECT_EQ(c.frames_sent, 6u);  // 4 of the fix + 2 status
  EXPECT_EQ(c.status_frames_sent, 2u);
  EXPECT_EQ(c.state, BridgeState::Ok);
}

// Fixes at 60 Hz until 500 ms, then none: the status frame says Stale 100 ms after the last
// fix (not at the next heartbeat), then at 10 Hz, until fixes return.
TEST(Bridge, StaleExactlyAfterTheTimeoutThenAtHeartbeatRate) {
  Rig r;
  std::int64_t last_fix_ns = 0;
  for (std::int64_t t = 0; t <= 500; t += 16) {
    r.runUntil(t);
    r.fix(1.0);
    last_fix_ns = r.bus.now;
  }
  r.runUntil(1500);
  std::vector<FakeBus::Written> stale;
  for (const auto& s : r.frames(FrameOffset::Status)) {
    if (s.at_ns > last_fix_ns + 100 * kMs) {
      EXPECT_EQ(Rig::state(s.frame), BridgeState::Stale) << s.at_ns;
      stale.push_back(s);
    } else if (s.at_ns > 0) {
      EXPECT_EQ(Rig::state(s.frame), BridgeState::Ok) << s.at_ns;
    }
  }
  ASSERT_GE(stale.size(), 9u);
  EXPECT_GT(stale[0].at_ns - last_fix_ns, 100 * kMs);
  EXPECT_LE(stale[0].at_ns - last_fix_ns, 101 * kMs);
  for (std::size_t i = 1; i < stale.size(); ++i) {
    EXPECT_EQ(stale[i].at_ns - stale[i - 1].at_ns, 100 * kMs);
  }
  // Fixes return: Ok at once.
  r.fix(2.0);
  r.runUntil(1501);
  const auto status = r.frames(FrameOffset::Status);
  EXPECT_EQ(Rig::state(status.back().frame), BridgeState::Ok);
  EXPECT_EQ(status.back().at_ns, 1500 * kMs);
}

TEST(Bridge, PublisherLostIsStaleAtOnceAndInvalidFixIsInvalid) {
  Rig r;
  r.fix(1.0);
  r.runUntil(20);
  r.slot.publisherLost();  // liveliness lost: no waiting for the age timeout
  r.runUntil(21);
  auto status = r.frames(FrameOffset::Status);
  EXPECT_EQ(Rig::state(status.back().frame), BridgeState::Stale);
  EXPECT_EQ(status.back().at_ns, 20 * kMs);
  vision::Fix bad = validFix(1.0);
  bad.status = vision::FixStatus::NoTriplet;
  r.slot.put(bad, r.bus.now);
  r.runUntil(30);
  status = r.frames(FrameOffset::Status);
  EXPECT_EQ(Rig::state(status.back().frame), BridgeState::Invalid);
  EXPECT_EQ(r.bridge.counters().state, BridgeState::Invalid);
  EXPECT_EQ(r.frames(FrameOffset::Position).size(), 2u);  // invalid fixes are sent too (quality)
}

// The trusted writer's fix is the proof that it lives: the status topic's "publisher alive" is
// false from a DDS loss until its next fix, with no separate call (one lock per sample).
TEST(FixSlot, AFixMakesThePublisherAliveAgainAfterALoss) {
  FixSlot slot;
  EXPECT_FALSE(slot.publisherAlive());
  slot.put(validFix(1.0), 0);
  EXPECT_TRUE(slot.publisherAlive());
  slot.setPublisherAlive(false);  // its liveliness was lost
  slot.publisherLost();
  EXPECT_FALSE(slot.publisherAlive());
  slot.put(validFix(1.0), 10 * kMs);
  EXPECT_TRUE(slot.publisherAlive());
  EXPECT_FALSE(slot.sourceLost());
}

// Another writer of the fix matched (the DDS listener refuses it): the status frame says so at
// once, not at the next heartbeat, and the fixes still go out; the bit clears when it leaves.
TEST(Bridge, WriterConflictIsOnTheStatusFrameAtOnce) {
  Rig r;
  r.fix(1.0);
  r.runUntil(20);
  auto status = r.frames(FrameOffset::Status);
  EXPECT_EQ(status.back().frame.data[2] & kStatusWriterConflict, 0);
  const std::size_t before = status.size();
  r.slot.setForeignWriters(1);
  r.runUntil(21);
  status = r.frames(FrameOffset::Status);
  ASSERT_EQ(status.size(), before + 1);
  EXPECT_EQ(status.back().at_ns, 20 * kMs);
  EXPECT_EQ(status.back().frame.data[2] & kStatusWriterConflict, kStatusWriterConflict);
  EXPECT_EQ(Rig::state(status.back().frame), BridgeState::Ok);
  r.runUntil(250);  // heartbeats keep it
  r.fix(2.0);
  r.runUntil(260);
  status = r.frames(FrameOffset::Status);
  EXPECT_EQ(status.back().frame.data[2] & kStatusWriterConflict, kStatusWriterConflict);
  r.slot.setForeignWriters(0);
  r.runUntil(261);
  status = r.frames(FrameOffset::Status);
  EXPECT_EQ(status.back().at_ns, 260 * kMs);
  EXPECT_EQ(status.back().frame.data[2] & kStatusWriterConflict, 0);
}

// The TX queue stays full: at most tx_pending_fixes fixes wait, the oldest is dropped and
// counted; when the queue drains, the newest fixes go out in order, none blocked.
TEST(Bridge, FullTxQueueDropsOldestPendingFix) {
  BridgeOptions o;
  o.pending_fixes = 3;
  Rig r(o);
  r.runUntil(1);  // initial status frame written
  r.bus.accept = 0;
  for (int i = 0; i < 6; ++i) {
    r.at(10 + i);
    r.fix(0.001 * (i + 1));  // x = 1 .. 6 mm
    r.bridge.step();
  }
  BridgeCounters c = r.bridge.counters();
  EXPECT_EQ(c.fixes_received, 6u);
  EXPECT_EQ(c.fixes_dropped, 3u);
  EXPECT_GE(c.tx_queue_full, 6u);
  EXPECT_EQ(c.fixes_sent, 0u);
  r.bus.accept = -1;  // the bus drains
  r.at(20);
  r.bridge.step();
  const auto pos = r.frames(FrameOffset::Position);
  ASSERT_EQ(pos.size(), 3u);
  EXPECT_EQ(Rig::posX(pos[0].frame), 4);
  EXPECT_EQ(Rig::posX(pos[1].frame), 5);
  EXPECT_EQ(Rig::posX(pos[2].frame), 6);
  EXPECT_EQ(r.frames(FrameOffset::LedSet).size(), 3u);  // dropped with its fix, sent with it
  c = r.bridge.counters();
  EXPECT_EQ(c.fixes_sent, 3u);
  EXPECT_EQ(c.fixes_dropped, 3u);
}

TEST(Bridge, QueueFullRetriesSoonWithoutNewFixes) {
  Rig r;
  r.runUntil(1);
  r.bus.accept = 1;  // one frame of the group goes, then the queue is full
  r.fix(1.0);
  r.at(2);
  const std::int64_t next = r.bridge.step();
  EXPECT_EQ(next, 2 * kMs + BridgeOptions{}.retry_ns);
  r.bus.accept = -1;
  r.runUntil(10);
  EXPECT_EQ(r.frames(FrameOffset::Quality).size(), 1u);
  EXPECT_EQ(r.bridge.counters().fixes_sent, 1u);
}

TEST(Bridge, RateLimitSendsTheNewestFixAtMostAtTheRate) {
  BridgeOptions o;
  o.min_fix_interval_ns = 50 * kMs;  // 20 Hz
  Rig r(o);
  for (std::int64_t t = 0; t < 200; t += 10) {  // 100 Hz in
    r.runUntil(t);
    r.fix(0.001 * static_cast<double>(t));
  }
  r.runUntil(260);
  const auto pos = r.frames(FrameOffset::Position);
  ASSERT_EQ(pos.size(), 5u);  // at 0, 50, 100, 150, 200 ms
  for (std::size_t i = 0; i < pos.size(); ++i) {
    EXPECT_EQ(pos[i].at_ns, static_cast<std::int64_t>(i) * 50 * kMs);
    const int newest = std::min<int>(static_cast<int>(i) * 50, 190);  // x = t mm
    EXPECT_EQ(Rig::posX(pos[i].frame), newest) << i;
  }
  EXPECT_EQ(r.bridge.counters().fixes_skipped, 15u);  // 20 in, 5 out
}

TEST(Bridge, LinkDownReopensWithBackoffAndResumes) {
  Rig r;
  r.fix(1.0);
  r.runUntil(10);
  ASSERT_EQ(r.frames(FrameOffset::Position).size(), 1u);
  r.bus.link_down = true;
  r.bus.open_results = {OpenStatus::InterfaceDown, OpenStatus::InterfaceDown,
                        OpenStatus::NoSuchInterface};
  r.fix(2.0);
  r.runUntil(11);  // the write fails: closed, reopen at +100 ms
  EXPECT_FALSE(r.bridge.counters().link_up);
  r.bus.link_down = false;
  for (std::int64_t t = 11; t < 2000; t += 16) {  // fixes keep coming meanwhile
    r.runUntil(t);
    r.fix(3.0);
  }
  // Attempts at 110 (down), 310 (down, +200), 710 (missing, +400), 1510 (ok, +800).
  ASSERT_EQ(r.bus.open_attempts.size(), 5u);  // the first open at t=0, then four
  EXPECT_EQ(r.bus.open_attempts[1], 110 * kMs);
  EXPECT_EQ(r.bus.open_attempts[2], 310 * kMs);
  EXPECT_EQ(r.bus.open_attempts[3], 710 * kMs);
  EXPECT_EQ(r.bus.open_attempts[4], 1510 * kMs);
  const BridgeCounters c = r.bridge.counters();
  EXPECT_EQ(c.reconnects, 1u);
  EXPECT_TRUE(c.link_up);
  EXPECT_GE(c.write_errors, 1u);
  EXPECT_GT(c.fixes_dropped, 50u);  // the fixes while the link was down
  const auto pos = r.frames(FrameOffset::Position);
  EXPECT_GT(pos.back().at_ns, 1510 * kMs);
  EXPECT_EQ(Rig::posX(pos.back().frame), 3000);
}

TEST(Bridge, BackoffIsCappedAndMissingInterfaceIsRetriedFromStart) {
  Rig r;
  r.bus.open_results.assign(12, OpenStatus::NoSuchInterface);
  r.runUntil(8000);
  const auto& a = r.bus.open_attempts;
  ASSERT_GE(a.size(), 9u);
  for (std::size_t i = 1; i < a.size(); ++i) EXPECT_LE(a[i] - a[i - 1], 1000 * kMs);
  EXPECT_EQ(a[a.size() - 1] - a[a.size() - 2], 1000 * kMs);
  EXPECT_FALSE(r.bridge.counters().fatal);
  EXPECT_EQ(r.bridge.counters().last_error, "fake open failure");
}

TEST(Bridge, NoAfCanIsFatal) {
  Rig r;
  r.bus.open_results = {OpenStatus::NoAfCan};
  r.bridge.step();
  EXPECT_TRUE(r.bridge.counters().fatal);
  EXPECT_TRUE(r.bus.written.empty());
}

TEST(Bridge, ErrorFramesAreCounted) {
  Rig r;
  r.runUntil(1);
  r.bus.next_errors = {3, 1, 2, "bus-off"};
  r.runUntil(200);
  const BridgeCounters c = r.bridge.counters();
  EXPECT_EQ(c.error_frames, 3u);
  EXPECT_EQ(c.bus_off, 1u);
  EXPECT_EQ(c.controller_errors, 2u);
  EXPECT_EQ(c.last_error, "CAN error frame: bus-off");
}

TEST(Bridge, LatencyIsReceiveToLastWrite) {
  BridgeOptions o;
  o.record_latency = true;
  Rig r(o);
  r.runUntil(1);
  r.slot.put(validFix(1.0), r.bus.now - 3 * kMs);  // taken by the listener 3 ms ago
  r.runUntil(2);
  ASSERT_EQ(r.bridge.latencies().size(), 1u);
  EXPECT_EQ(r.bridge.latencies()[0], 3 * kMs);
}

TEST(Bridge, RejectsUnworkableOptions) {
  FixSlot slot;
  FakeBus bus;
  BridgeOptions o;
  o.heartbeat_period_ns = 0;
  EXPECT_THROW(Bridge(o, std::make_unique<FakeSocket>(bus), slot, [] { return 0; }),
               std::invalid_argument);
  o = {};
  o.encoder.base_id = 0x7FE;
  EXPECT_THROW(Bridge(o, std::make_unique<FakeSocket>(bus), slot, [] { return 0; }),
               std::invalid_argument);
}

}  // namespace
}  // namespace irpos::can
