// Hand-over from the DDS listener to the bridge's CAN thread: the latest fix wins, so the
// listener never waits for the CAN side and the CAN side always sends the freshest fix.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>

#include "irpos/vision/fix.hpp"

namespace irpos::can {

// A fix and when the DDS listener took it.
struct ReceivedFix {
  vision::Fix fix;               // as decoded from irpos/fix (detail empty)
  std::int64_t received_ns = 0;  // steady clock, when the listener took the sample
};

class FixSlot {
 public:
  // Listener side; never blocks beyond the slot's mutex. An unread fix is replaced (counted).
  // A fix comes from the trusted writer's own sample, the one proof that it is alive: it sets
  // publisherAlive() too.
  void put(const vision::Fix& fix, std::int64_t received_ns);
  // The publisher's liveliness was lost or its deadline missed: reported until the next put().
  void publisherLost();
  // The trusted writer's liveliness for the status topic only: false at a DDS loss, true again
  // at its next put() (DDS's "alive" events can name the wrong writer, trusted_writer.hpp).
  void setPublisherAlive(bool alive);
  // Other writers of the fix matched now (refused by the listener), for the CAN status frame;
  // a change is an event (the status frame goes out at once).
  void setForeignWriters(std::uint32_t count);

  // CAN side.
  std::optional<ReceivedFix> take();
  bool hasFix() const;
  bool sourceLost() const;  // publisherLost() since the last put()
  bool publisherAlive() const;
  std::uint32_t foreignWriters() const;
  std::uint64_t replaced() const;  // fixes replaced before they were taken
  // Count of put()/publisherLost()/stop() calls (and foreign-writer changes) so far.
  std::uint64_t events() const;
  // Waits until deadline_ns (steady clock) or until events() differs from `seen` (read before
  // the caller last looked at the slot, so nothing that came meanwhile is slept through).
  void waitUntil(std::int64_t deadline_ns, std::uint64_t seen);
  void stop();
  bool stopped() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<ReceivedFix> fix_;
  bool source_lost_ = false;
  bool publisher_alive_ = false;
  std::uint32_t foreign_writers_ = 0;  // other writers of the fix matched now
  bool stopped_ = false;
  std::uint64_t events_ = 0;  // put/lost/stop calls, so waitUntil sees every one
  std::uint64_t replaced_ = 0;
};

}  // namespace irpos::can
