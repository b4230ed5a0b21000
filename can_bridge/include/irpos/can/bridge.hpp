// The CAN side of irpos-can-bridge: takes fixes from a FixSlot, encodes them (frames.hpp),
// sends status/heartbeat frames with the failsafe state, and writes through a CanSocket with a
// small bounded pending queue, reopening the socket with backoff when the interface goes away.
// Driven by step() on the bridge's own thread; the clock is injected so tests control time.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "irpos/can/can_socket.hpp"
#include "irpos/can/fix_slot.hpp"
#include "irpos/can/frames.hpp"
#include "irpos/common/backoff.hpp"

namespace irpos::can {

using Clock = std::function<std::int64_t()>;  // now, nanoseconds (steady)

struct BridgeOptions {
  EncoderConfig encoder;                           // base id, extended ids (stale_after_ms: below)
  std::int64_t stale_timeout_ns = 100'000'000;     // no fix for longer: status says Stale
  std::int64_t heartbeat_period_ns = 100'000'000;  // status frame period (10 Hz)
  std::int64_t min_fix_interval_ns = 0;        // rate limit: at least this between fixes, 0: none
  std::size_t pending_fixes = 4;               // fixes waiting for a full TX queue, at most
  std::int64_t retry_ns = 2'000'000;           // retry after ENOBUFS (TX queue full)
  std::int64_t reopen_min_ns = 100'000'000;    // first reopen backoff
  std::int64_t reopen_max_ns = 1'000'000'000;  // backoff doubles up to this
  bool record_latency = false;                 // keep receive -> write latencies (latencies())
};

// What the bridge has done since start (the can_status topic).
struct BridgeCounters {
  std::uint64_t fixes_received = 0;      // fixes taken from the slot
  std::uint64_t fixes_sent = 0;          // fixes whose three frames were all written
  std::uint64_t fixes_skipped = 0;       // replaced in the slot before being taken
  std::uint64_t fixes_dropped = 0;       // pending fixes dropped: oldest on a full queue, link down
  std::uint64_t frames_sent = 0;         // frames written (fix and status)
  std::uint64_t status_frames_sent = 0;  // of those, status frames
  std::uint64_t tx_queue_full = 0;       // writes refused with ENOBUFS/EAGAIN
  std::uint64_t write_errors = 0;        // other failed writes (link down included)
  std::uint64_t error_frames = 0;        // CAN error frames received
  std::uint64_t bus_off = 0;             // of those, bus-off
  std::uint64_t controller_errors = 0;   // of those, controller problems
  std::uint64_t reconnects = 0;          // successful reopenings after a failure
  BridgeState state = BridgeState::Stale;  // what the status frames say now
  bool link_up = false;                    // the socket is open
  bool fatal = false;                      // no AF_CAN: the bridge cannot work on this kernel
  bool have_fix = false;                   // a fix has been received
  bool publisher_alive = false;            // DDS liveliness of the fix writer
  std::int64_t last_fix_ns = 0;            // when the last fix was received (steady), if have_fix
  std::string last_error;                  // last error message, empty if none
};

class Bridge {
 public:
  // Throws std::invalid_argument for options that cannot work (bad ids, zero periods).
  Bridge(const BridgeOptions& options, std::unique_ptr<CanSocket> socket, FixSlot& slot,
         Clock clock);

  // Does everything due now: reopen, error frames, take a fix, status frame, write. Returns
  // the steady time by which it must be called again (earlier if the slot gets an event).
  std::int64_t step();

  BridgeCounters counters() const;  // thread-safe snapshot
  // Receive -> last write of the fix returned, nanoseconds, one per fix sent (record_latency).
  std::vector<std::int64_t> latencies() const;

 private:
  struct Pending {
    std::vector<CanFrame> frames;  // what is left to write of this item
    bool is_fix = false;           // a fix's three frames (else a status frame)
    std::int64_t received_ns = 0;  // fix: when the listener took it
  };

  void reopen(std::int64_t now);
  void linkLost(std::int64_t now, const std::string& why);
  common::Backoff reopenBackoff() const;  // options_.reopen_min_ns .. reopen_max_ns
  void takeFix(std::int64_t now);
  void sendStatusIfDue(std::int64_t now);
  void flush();
  void enqueue(Pending item);
  StatusInput statusInput(std::int64_t now) const;
  void noteError(const std::string& message);

  BridgeOptions options_;
  std::unique_ptr<CanSocket> socket_;
  FixSlot& slot_;
  Clock clock_;
  EncoderState encoder_;
  std::deque<Pending> pending_;
  bool opened_once_ = false;         // the socket was open at least once (then reopen = reconnect)
  std::int64_t reopen_at_ = 0;       // next open attempt while closed
  std::uint64_t open_failures_ = 0;  // consecutive failed opens (1 after a lost link)
  std::int64_t retry_at_ = -1;       // next write attempt after ENOBUFS, -1: none
  std::int64_t next_heartbeat_ = 0;
  std::int64_t last_fix_taken_ = 0;  // for the rate limit
  bool have_fix_ = false;
  vision::FixStatus last_status_ = vision::FixStatus::NoLeds;
  std::int64_t last_fix_ns_ = 0;  // receive time of the last fix
  bool sent_status_once_ = false;
  BridgeState last_sent_state_ = BridgeState::Stale;
  bool last_sent_conflict_ = false;  // WriterConflict of the last status frame
  std::string last_open_error_;      // to log a repeated reopen failure once

  std::int64_t next_error_log_ = 0;          // error frames are logged at most once a second
  std::uint64_t unlogged_error_frames_ = 0;  // error frames since the last log line

  BridgeCounters work_;  // the CAN thread's counters, copied to published_ after each step
  mutable std::mutex counters_mutex_;  // guards published_ and latencies_ for readers
  BridgeCounters published_;
  std::vector<std::int64_t> latencies_;
};

}  // namespace irpos::can
