// What every streaming session (/stream.mjpg, /ws, /foxglove) bounds its sending with, so that a
// slow client gets the latest message, never a backlog:
//  - SendGate: the next message is written only while the socket holds at most `limit`
//    unacknowledged bytes (SIOCOUTQ; 0 for /stream.mjpg: drained), so the kernel's send buffer
//    (autotuned to megabytes) holds no queue either; a socket that does not get there within the
//    write timeout is closed.
//  - LatestSlots: behind the message being written wait at most one message per slot (a kind of
//    message, a channel), each replaced by a newer one; taken round-robin, so no slot starves.
#pragma once

#include <linux/sockios.h>
#include <sys/ioctl.h>

#include <chrono>
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

namespace irpos::dashboard {

class SendGate {
 public:
  using Clock = std::chrono::steady_clock;
  enum class Verdict {
    kWrite,     // the socket has room: write now
    kWait,      // look again after kPoll
    kTimedOut,  // no room for longer than the timeout: close the client
  };
  // How often a socket without room is looked at again: small against a frame interval.
  static constexpr std::chrono::milliseconds kPoll{10};

  // `fd`: the TCP socket; `limit`: unacknowledged bytes allowed for a write to start.
  Verdict check(int fd, int limit, Clock::duration timeout, Clock::time_point now = Clock::now()) {
    int unacknowledged = 0;
    // A socket that cannot tell (not TCP) is written to; its writes still time out.
    if (::ioctl(fd, SIOCOUTQ, &unacknowledged) != 0 || unacknowledged <= limit) {
      full_since_ = {};
      return Verdict::kWrite;
    }
    if (full_since_ == Clock::time_point{}) full_since_ = now;
    return now - full_since_ > timeout ? Verdict::kTimedOut : Verdict::kWait;
  }

  // check(); on kWait also arms `timer` for kPoll, with `polling` true until it fires and calls
  // `retry` (which holds the session). The caller writes on kWrite and closes on kTimedOut.
  template <class Timer, class Retry>
  Verdict checkOrPoll(int fd, int limit, Clock::duration timeout, Timer& timer, bool& polling,
                      Retry retry) {
    const Verdict verdict = check(fd, limit, timeout);
    if (verdict == Verdict::kWait) {
      polling = true;
      timer.expires_after(kPoll);
      timer.async_wait([&polling, retry = std::move(retry)](const auto& /*ec*/) mutable {
        polling = false;
        retry();
      });
    }
    return verdict;
  }

 private:
  Clock::time_point full_since_{};  // first check that found no room; 0: none since the last write
};

template <class T>
class LatestSlots {
 public:
  explicit LatestSlots(std::size_t slots) : slots_(slots) {}

  std::size_t size() const { return slots_.size(); }
  bool empty() const { return pending_ == 0; }

  // Puts `value` into `slot`; true when it replaced one not sent yet (that one is dropped).
  bool put(std::size_t slot, T value) {
    const bool replaced = slots_[slot].has_value();
    if (!replaced) ++pending_;
    slots_[slot] = std::move(value);
    return replaced;
  }
  // Drops what waits in `slot` (an unsubscribed channel).
  void clear(std::size_t slot) {
    if (slots_[slot].has_value()) --pending_;
    slots_[slot].reset();
  }
  // The next waiting message and its slot, round-robin from the slot after the last one taken.
  std::optional<std::pair<std::size_t, T>> take() {
    for (std::size_t k = 1; pending_ > 0 && k <= slots_.size(); ++k) {
      const std::size_t i = (last_ + k) % slots_.size();
      if (!slots_[i].has_value()) continue;
      last_ = i;
      --pending_;
      std::pair<std::size_t, T> out{i, std::move(*slots_[i])};
      slots_[i].reset();
      return out;
    }
    return std::nullopt;
  }

 private:
  std::vector<std::optional<T>> slots_;
  std::size_t pending_ = 0;  // slots holding a message
  std::size_t last_ = 0;     // the slot taken last (round-robin start)
};

}  // namespace irpos::dashboard
