#include "irpos/mavlink/messages.hpp"

#include <bit>
#include <cstring>

namespace irpos::mavlink {
namespace {

static_assert(std::endian::native == std::endian::little, "MAVLink is little-endian; so are we");

// Appends fields in the order they are given (the caller lists them in wire order).
class PayloadWriter {
 public:
  explicit PayloadWriter(std::size_t size) { bytes_.reserve(size); }
  template <class T>
  PayloadWriter& put(T v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
    return *this;
  }
  template <class T, std::size_t N>
  PayloadWriter& put(const std::array<T, N>& a) {
    for (const T& v : a) put(v);
    return *this;
  }
  std::vector<std::uint8_t> take() { return std::move(bytes_); }

 private:
  std::vector<std::uint8_t> bytes_;
};

template <class T>
T get(const Frame& f, std::size_t offset) {
  T v;
  std::memcpy(&v, f.payload.data() + offset, sizeof(T));
  return v;
}

}  // namespace

std::vector<std::uint8_t> payloadOf(const Heartbeat& m) {
  return PayloadWriter(kHeartbeat.max_length)
      .put(m.custom_mode)
      .put(m.type)
      .put(m.autopilot)
      .put(m.base_mode)
      .put(m.system_status)
      .put(m.mavlink_version)
      .take();
}

std::vector<std::uint8_t> payloadOf(const Timesync& m) {
  return PayloadWriter(kTimesync.max_length)
      .put(m.tc1)
      .put(m.ts1)
      .put(m.target_system)
      .put(m.target_component)
      .take();
}

std::vector<std::uint8_t> payloadOf(const Odometry& m) {
  return PayloadWriter(kOdometry.max_length)
      .put(m.time_usec)
      .put(m.x)
      .put(m.y)
      .put(m.z)
      .put(m.q)
      .put(m.vx)
      .put(m.vy)
      .put(m.vz)
      .put(m.rollspeed)
      .put(m.pitchspeed)
      .put(m.yawspeed)
      .put(m.pose_covariance)
      .put(m.velocity_covariance)
      .put(m.frame_id)
      .put(m.child_frame_id)
      .put(m.reset_counter)  // extensions, in declaration order
      .put(m.estimator_type)
      .put(m.quality)
      .take();
}

std::vector<std::uint8_t> payloadOf(const VisionPositionEstimate& m) {
  return PayloadWriter(kVisionPositionEstimate.max_length)
      .put(m.usec)
      .put(m.x)
      .put(m.y)
      .put(m.z)
      .put(m.roll)
      .put(m.pitch)
      .put(m.yaw)
      .put(m.covariance)  // extensions
      .put(m.reset_counter)
      .take();
}

std::vector<std::uint8_t> payloadOf(const SetGpsGlobalOrigin& m) {
  return PayloadWriter(kSetGpsGlobalOrigin.max_length)
      .put(m.latitude)
      .put(m.longitude)
      .put(m.altitude)
      .put(m.target_system)
      .put(m.time_usec)  // extension
      .take();
}

std::optional<Heartbeat> readHeartbeat(const Frame& f) {
  if (f.message_id != kHeartbeat.id) return std::nullopt;
  Heartbeat m;
  m.custom_mode = get<std::uint32_t>(f, 0);
  m.type = f.payload[4];
  m.autopilot = f.payload[5];
  m.base_mode = f.payload[6];
  m.system_status = f.payload[7];
  m.mavlink_version = f.payload[8];
  return m;
}

std::optional<Timesync> readTimesync(const Frame& f) {
  if (f.message_id != kTimesync.id) return std::nullopt;
  Timesync m;
  m.tc1 = get<std::int64_t>(f, 0);
  m.ts1 = get<std::int64_t>(f, 8);
  m.target_system = f.payload[16];
  m.target_component = f.payload[17];
  return m;
}

}  // namespace irpos::mavlink
