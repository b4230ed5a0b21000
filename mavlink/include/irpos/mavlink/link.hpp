// The MAVLink side of irpos-mavlink, shaped as the CAN bridge's Bridge (can_bridge/src/bridge.cpp):
// takes body samples from a BodySlot, writes ODOMETRY (or VISION_POSITION_ESTIMATE) at most at
// the configured rate, HEARTBEAT at 1 Hz whatever happens (its system_status tells the failsafe
// state), answers and sends TIMESYNC, optionally SET_GPS_GLOBAL_ORIGIN; stale or invalid
// estimates are not sent. Reopens the transport with backoff. Driven by step() on the link's own
// thread; both clocks are injected so tests control time.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "irpos/common/backoff.hpp"
#include "irpos/mavlink/body_slot.hpp"
#include "irpos/mavlink/frame.hpp"
#include "irpos/mavlink/messages.hpp"
#include "irpos/mavlink/timesync.hpp"
#include "irpos/mavlink/transport.hpp"

namespace irpos::mavlink {

using Clock = std::function<std::int64_t()>;  // now, nanoseconds

enum class PositionMessage { Odometry, VisionPositionEstimate };
// Whose clock the position messages' timestamps are in: ours (the flight controller maps them
// with its own TIMESYNC to us: PX4) or the flight controller's (mapped by our TIMESYNC to it).
enum class TimeBase { Local, FlightController };

struct GpsOrigin {
  double latitude_deg = 0;   // WGS84
  double longitude_deg = 0;  // WGS84
  double altitude_m = 0;     // above mean sea level
};

struct LinkOptions {
  std::uint8_t system_id = 1;                 // ours: the vehicle's, as for any onboard component
  std::uint8_t component_id = kMavCompIdVio;  // 197
  PositionMessage message = PositionMessage::Odometry;
  std::int64_t min_interval_ns = 20'000'000;    // rate cap: at most one position per this, 0: none
  std::int64_t stale_timeout_ns = 200'000'000;  // no sample for longer: positions stop
  std::int64_t heartbeat_period_ns = 1'000'000'000;  // HEARTBEAT period (1 Hz)
  std::int64_t timesync_period_ns = 1'000'000'000;   // our TIMESYNC requests, 0: none
  TimeBase time_base = TimeBase::Local;
  std::optional<GpsOrigin> gps_origin;                // sent periodically when set
  std::int64_t gps_origin_period_ns = 5'000'000'000;  // SET_GPS_GLOBAL_ORIGIN period
  std::int64_t reopen_min_ns = 100'000'000;           // first reopen backoff
  std::int64_t reopen_max_ns = 2'000'000'000;         // backoff doubles up to this
  TimesyncOptions timesync;                           // round-trip limit, smoothing
  bool record_latency = false;  // keep receive -> write latencies (latencies())
};

// The failsafe state HEARTBEAT.system_status carries.
enum class LinkState {
  NoEstimate,  // nothing received yet: MAV_STATE_STANDBY
  Active,      // fresh valid estimates are going out: MAV_STATE_ACTIVE
  Stale,       // none for longer than the stale timeout, or the publisher lost: MAV_STATE_CRITICAL
  Invalid,     // the newest estimate is not valid (no fix): MAV_STATE_CRITICAL
};

struct LinkCounters {
  std::uint64_t samples_received = 0;   // taken from the slot
  std::uint64_t samples_skipped = 0;    // replaced in the slot before being taken
  std::uint64_t samples_invalid = 0;    // not sent: status not OK
  std::uint64_t positions_sent = 0;     // ODOMETRY / VISION_POSITION_ESTIMATE written
  std::uint64_t positions_dropped = 0;  // not written: link down, queue full, write failed
  std::uint64_t heartbeats_sent = 0;
  std::uint64_t timesync_answered = 0;  // the FC's requests answered
  std::uint64_t timesync_requests = 0;  // ours sent
  std::uint64_t frames_sent = 0;        // every frame written
  std::uint64_t frames_received = 0;    // good frames of known messages
  std::uint64_t bad_crc = 0;            // received frames refused for their checksum
  std::uint64_t queue_full = 0;         // writes refused with EAGAIN
  std::uint64_t write_errors = 0;       // other failed writes (link down included)
  std::uint64_t reconnects = 0;         // successful reopenings after a loss
  LinkState state = LinkState::NoEstimate;
  bool link_up = false;           // the transport is open
  bool fc_seen = false;           // a flight controller's HEARTBEAT was received
  std::uint8_t fc_system_id = 0;  // its system id, if fc_seen
  bool time_synced = false;       // our TIMESYNC has an estimate of the FC's clock
  std::int64_t fc_offset_ns = 0;  // FC clock - ours, if time_synced
  std::string last_error;         // last error message, empty if none
};

class Link {
 public:
  // Throws std::invalid_argument for options that cannot work (zero periods, no transport).
  Link(const LinkOptions& options, std::unique_ptr<Transport> transport, BodySlot& slot,
       Clock steady, Clock system);

  // Does everything due now; returns the steady time by which it must be called again (earlier
  // if the slot or the transport has something).
  std::int64_t step();

  LinkCounters counters() const;                // thread-safe snapshot
  std::vector<std::int64_t> latencies() const;  // receive -> write returned, ns (record_latency)
  const Transport& transport() const { return *transport_; }

 private:
  void reopen(std::int64_t now);
  void linkLost(std::int64_t now, const std::string& why);
  void readInput();
  void handle(const Frame& f);
  void takeSample(std::int64_t now);
  void sendPosition(const BodySample& s);
  void sendHeartbeatIfDue(std::int64_t now);
  void sendTimesyncIfDue(std::int64_t now);
  void sendGpsOriginIfDue(std::int64_t now);
  LinkState stateAt(std::int64_t now) const;
  // Frames and writes one message; false if it was not written.
  bool send(const MessageSpec& spec, const std::vector<std::uint8_t>& payload);
  common::Backoff backoff() const;

  LinkOptions options_;
  std::unique_ptr<Transport> transport_;
  BodySlot& slot_;
  Clock steady_;
  Clock system_;
  Parser parser_;
  TimesyncEstimator timesync_;
  std::uint8_t sequence_ = 0;
  bool opened_once_ = false;
  std::int64_t reopen_at_ = 0;
  std::uint64_t open_failures_ = 0;
  std::string last_open_error_;
  std::int64_t next_heartbeat_ = 0;
  std::int64_t next_timesync_ = 0;
  std::int64_t next_gps_origin_ = 0;
  std::int64_t last_sent_position_ = 0;  // steady, for the rate cap
  bool sent_position_once_ = false;
  std::int64_t last_sample_ns_ = 0;  // steady receive time of the newest sample
  bool have_sample_ = false;
  bool last_valid_ = false;
  bool sent_heartbeat_once_ = false;
  LinkState last_sent_state_ = LinkState::NoEstimate;
  std::int64_t pending_request_ts1_ = 0;  // ts1 of our last TIMESYNC request, 0: none open

  LinkCounters work_;                  // the link thread's counters
  mutable std::mutex counters_mutex_;  // guards published_ and latencies_
  LinkCounters published_;
  std::vector<std::int64_t> latencies_;
};

}  // namespace irpos::mavlink
