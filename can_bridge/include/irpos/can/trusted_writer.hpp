// One trusted writer of irpos/fix (issue #12): without DDS Security anyone on the network can
// publish the fix, and two writers' samples would interleave on the flight controller's bus. The
// bridge locks onto the first writer it matches and refuses every sample of any other, so a
// second program (or a second service on the same domain) never changes a CAN frame. With DDS
// Security on, access control admits only the permitted service anyway.
#pragma once

#include <cstdint>
#include <mutex>
#include <set>
#include <string>

namespace irpos::can {

// What the bridge reports about the fix writers (the can_status topic, the dashboard).
struct WriterTrust {
  std::string trusted;                // the locked writer's GUID, empty while none
  std::uint64_t refused_samples = 0;  // samples of other writers, dropped since start
  std::uint32_t foreign_writers = 0;  // other writers matched now
  std::uint64_t foreign_seen = 0;     // other writers seen since start
  // "none" (no writer locked), "trusted" (one writer), "conflict" (others matched now).
  std::string state() const;
};

// Writers are named by their GUID text. Thread-safe (DDS listener threads, the status thread).
class TrustedWriter {
 public:
  // What a call changed, for the caller's log line (each said once per writer).
  enum class Event {
    None,     // nothing new
    Locked,   // this writer is now the trusted one
    Foreign,  // a writer other than the trusted one, seen for the first time
  };

  // A writer of the fix matched: locks onto it when none is locked and it was never refused.
  Event matched(const std::string& writer);
  // A writer went away. The trusted one releases the lock: the next writer that matches (a
  // restarted service) is trusted; writers refused before stay refused.
  // True when it was the trusted writer.
  bool unmatched(const std::string& writer);
  // The DDS liveliness of `writer` changed. While the trusted one is not alive, a writer never
  // seen before that matches (or sends) takes its place, as after unmatched().
  void livelinessChanged(const std::string& writer, bool alive);
  // A sample of `writer`: true to forward it. A sample before its match callback locks as
  // matched() would. `event` tells what changed.
  bool accept(const std::string& writer, Event& event);

  WriterTrust snapshot() const;

 private:
  Event see(const std::string& writer);  // under mutex_

  mutable std::mutex mutex_;
  std::string trusted_;
  bool trusted_alive_ = true;      // the trusted writer's DDS liveliness
  std::set<std::string> refused_;  // every foreign writer seen (they stay refused)
  std::set<std::string> matched_;  // writers matched now, the trusted one included
  std::uint64_t refused_samples_ = 0;
};

}  // namespace irpos::can
