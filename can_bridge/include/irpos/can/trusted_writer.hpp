// One trusted writer of irpos/fix (issue #12): without DDS Security anyone on the network can
// publish the fix, and two writers' samples would interleave on the flight controller's bus. The
// bridge locks onto the first writer it matches and refuses every sample of any other, so a
// second program (or a second service on the same domain) never changes a CAN frame. With DDS
// Security on, access control admits only the permitted service anyway.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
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

// Writers are named by their GUID text; `now_ns` is the caller's steady clock (pure: the tests
// give the times). Thread-safe (DDS listener threads, the status thread).
class TrustedWriter {
 public:
  // What a call changed, for the caller's log line (each said once per writer).
  enum class Event {
    None,     // nothing new
    Locked,   // this writer is now the trusted one
    Foreign,  // a writer other than the trusted one, seen for the first time
  };

  // `lease`: the liveliness lease the reader requested. A writer's loss is reported up to one
  // lease after it died, so that is how far back a loss reaches (livelinessLost).
  explicit TrustedWriter(std::chrono::nanoseconds lease) : lease_ns_(lease.count()) {}

  // A writer of the fix matched: locks onto it when none is locked and it was never refused.
  Event matched(const std::string& writer, std::int64_t now_ns);
  // A writer went away. The trusted one releases the lock: the next writer that matches (a
  // restarted service) is trusted; writers refused before stay refused, but for those first
  // seen after the trusted one was last heard of (see livelinessLost).
  // True when it was the trusted writer.
  bool unmatched(const std::string& writer, std::int64_t now_ns);
  // `writer` lost its DDS liveliness. While the trusted one is not alive, a writer never
  // seen before that matches (or sends) takes its place, as after unmatched(). The loss is
  // learnt up to a lease late: a writer first seen after both the trusted one's last sample and
  // the start of that lease (a service restarted quickly, before its old writer's loss was
  // reported) appeared when the trusted one was already silent, and may take its place too. A
  // writer seen while the trusted one still sent stays refused.
  // Only a loss is told: an "alive" event is not evidence. Fast DDS 2.9 can name the old writer
  // in the status of its successor's event (its handle and counts are those of the reader, not of
  // the writer that changed; Fast-DDS #4610). The trusted writer is alive again at its next
  // sample, which names its writer exactly.
  void livelinessLost(const std::string& writer, std::int64_t now_ns);
  // A sample of `writer`: true to forward it. A sample before its match callback locks as
  // matched() would. `event` tells what changed.
  bool accept(const std::string& writer, std::int64_t now_ns, Event& event);

  WriterTrust snapshot() const;

 private:
  struct Refusal {
    std::int64_t first_seen_ns = 0;  // when the writer was first seen (steady clock, ns)
    bool reprieved = false;          // appeared after the trusted one went silent: may lock
  };

  // Under mutex_. `sample`: a sample of the writer, the only proof that the trusted one lives.
  Event see(const std::string& writer, bool sample, std::int64_t now_ns);
  void heardTrusted(std::int64_t now_ns);  // under mutex_: a sample of the trusted one
  void reprieve(std::int64_t now_ns);      // under mutex_: the trusted one is gone

  mutable std::mutex mutex_;
  const std::int64_t lease_ns_;
  std::string trusted_;
  bool trusted_alive_ = true;               // the trusted writer's DDS liveliness
  std::int64_t trusted_heard_ns_ = 0;       // its last sample, or its lock (steady, ns)
  std::map<std::string, Refusal> refused_;  // every foreign writer seen (they stay refused)
  bool any_reprieved_ = false;              // some refusal is reprieved (heardTrusted's walk)
  std::set<std::string> matched_;           // writers matched now, the trusted one included
  std::uint64_t refused_samples_ = 0;
  std::uint64_t foreign_seen_ = 0;
};

}  // namespace irpos::can
