// Hand-over from the DDS listener to the link thread, as the CAN bridge's FixSlot: the latest
// sample wins, the listener never waits. An eventfd wakes the link thread, which polls it with
// the transport's descriptor (incoming TIMESYNC requests are answered at once).
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>

#include "irpos/mavlink/body_sample.hpp"

namespace irpos::mavlink {

class BodySlot {
 public:
  BodySlot();  // throws std::system_error if no eventfd can be made
  ~BodySlot();
  BodySlot(const BodySlot&) = delete;
  BodySlot& operator=(const BodySlot&) = delete;

  // Listener side. An unread sample is replaced (counted).
  void put(const BodySample& sample);
  void publisherLost();  // liveliness lost or deadline missed: reported until the next put()
  void stop();

  // Link side.
  std::optional<BodySample> take();
  bool hasSample() const;
  bool sourceLost() const;
  bool stopped() const;
  std::uint64_t replaced() const;
  int wakeFd() const { return event_fd_; }  // readable after put/publisherLost/stop
  void clearWake();                         // reads the eventfd's count away

 private:
  void wake();

  int event_fd_ = -1;
  mutable std::mutex mutex_;
  std::optional<BodySample> sample_;
  bool source_lost_ = false;
  bool stopped_ = false;
  std::uint64_t replaced_ = 0;
};

}  // namespace irpos::mavlink
