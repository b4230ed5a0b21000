// irpos-mavlink-fixture DIR: runs the link on known body poses with a capturing transport and
// writes DIR/odometry.bin and DIR/vision.bin (the bytes as they would go on the wire) and
// DIR/cases.json (what every position frame is meant to say, written by hand from the poses, not
// computed by our conversion), for the independent node-mavlink decoder (test-mavlink/).
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "irpos/mavlink/dronecan.hpp"
#include "irpos/mavlink/link.hpp"

namespace {

using namespace irpos::mavlink;
constexpr std::int64_t kMs = 1'000'000;
constexpr double kDeg = std::numbers::pi / 180;
constexpr std::int64_t kSystemStart = 1'700'000'000'000 * kMs;  // Unix time of the run, ns

// The CAN frames of the DroneCAN tunnel for every frame written, as {"id": n, "data": [...]}.
nlohmann::json g_dronecan = nlohmann::json::array();
std::uint8_t g_tunnel_transfer_id = 0;

class Capture : public Transport {
 public:
  explicit Capture(std::vector<std::uint8_t>& bytes, std::vector<std::vector<std::uint8_t>>& in,
                   bool tunnel = false)
      : bytes_(bytes), in_(in), tunnel_(tunnel) {}
  OpenStatus open(std::string&) override {
    open_ = true;
    return OpenStatus::Ok;
  }
  void close() override { open_ = false; }
  bool isOpen() const override { return open_; }
  WriteStatus write(std::span<const std::uint8_t> f, std::string&) override {
    bytes_.insert(bytes_.end(), f.begin(), f.end());
    if (tunnel_) {
      for (const auto& c : dronecan::tunnelFrames({}, g_tunnel_transfer_id, f)) {
        g_dronecan.push_back(
            {{"id", c.id}, {"data", std::vector<int>(c.data.begin(), c.data.begin() + c.length)}});
      }
    }
    return WriteStatus::Ok;
  }
  ReadResult read(std::span<std::uint8_t> buffer, std::string&) override {
    if (in_.empty()) return {0, false};
    const std::vector<std::uint8_t> b = in_.front();
    in_.erase(in_.begin());
    std::copy(b.begin(), b.end(), buffer.begin());
    return {b.size(), false};
  }
  int pollFd() const override { return -1; }
  std::string describe() const override { return "capture"; }

 private:
  std::vector<std::uint8_t>& bytes_;
  std::vector<std::vector<std::uint8_t>>& in_;
  bool tunnel_;
  bool open_ = false;
};

struct Case {
  std::string name;
  double yaw_enu_deg;       // heading about ENU up (0: facing east, 90: facing north)
  Eigen::Vector3d tilt;     // FLU body rotation (axis * angle deg) applied after the heading
  Eigen::Vector3d pos_enu;  // m
  Eigen::Vector3d vel_enu;  // m/s
  bool velocity_valid;
  nlohmann::json expected;  // by hand, NED / FRD
};

Eigen::Quaterniond rot(const Eigen::Vector3d& axis_deg) {
  const double angle = axis_deg.norm();
  if (angle == 0) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle * kDeg, axis_deg / angle));
}

BodySample sampleOf(const Case& c, std::int64_t steady, std::int64_t system, std::uint8_t reset) {
  BodySample s;
  s.stamp_ns = system - 5 * kMs;
  s.received_ns = steady;
  s.valid = true;
  s.reset_counter = reset;
  s.quality = 80;
  s.position_enu = c.pos_enu;
  s.world_from_body = rot({0, 0, c.yaw_enu_deg}) * rot(c.tilt);
  // Level poses: position (E N U) 0.01 0.04 0.09 m^2; rotation about E N U 4e-4 9e-4 1e-4.
  const double diag[6] = {0.01, 0.04, 0.09, 4e-4, 9e-4, 1e-4};
  for (int i = 0; i < 6; ++i) s.pose_covariance[static_cast<std::size_t>(i * 7)] = diag[i];
  s.velocity_enu = c.vel_enu;
  s.velocity_covariance = {0.01, 0, 0, 0, 0.04, 0, 0, 0, 0.09};
  s.velocity_valid = c.velocity_valid;
  return s;
}

std::vector<Case> cases() {
  using nlohmann::json;
  return {
      {"facing_north",
       90,
       {0, 0, 0},
       {1, 2, 3},
       {0, 1, 0},
       true,
       // north 2 m, east 1 m, 3 m up; moving north = forward; roll about north, pitch about east
       json{{"xyz", {2, 1, -3}},
            {"rpy_deg", {0, 0, 0}},
            {"v_body", {1, 0, 0}},
            {"pose_var", {0.04, 0.01, 0.09, 9e-4, 4e-4, 1e-4}},
            {"vel_var", {0.04, 0.01, 0.09}}}},
      {"facing_east",
       0,
       {0, 0, 0},
       {-1.5, 0.5, 1.2},
       {1, 0, 0},
       true,
       json{{"xyz", {0.5, -1.5, -1.2}},
            {"rpy_deg", {0, 0, 90}},
            {"v_body", {1, 0, 0}},
            {"pose_var", {0.04, 0.01, 0.09, 4e-4, 9e-4, 1e-4}},
            {"vel_var", {0.01, 0.04, 0.09}}}},
      {"facing_west_moving_up",
       180,
       {0, 0, 0},
       {0, 0, 2},
       {0, 0, 0.5},
       true,
       json{{"xyz", {0, 0, -2}},
            {"rpy_deg", {0, 0, -90}},
            {"v_body", {0, 0, -0.5}},
            {"pose_var", {0.04, 0.01, 0.09, 4e-4, 9e-4, 1e-4}},
            {"vel_var", {0.01, 0.04, 0.09}}}},
      // FLU nose up = negative rotation about y (left)
      {"pitched_up_10_facing_east",
       0,
       {0, -10, 0},
       {0, 0, 1},
       {0, 0, 0},
       false,
       json{{"xyz", {0, 0, -1}}, {"rpy_deg", {0, 10, 90}}, {"v_body", nullptr}}},
      // FLU right wing down = left wing up = positive rotation about x (forward)
      {"rolled_right_20_facing_north",
       90,
       {20, 0, 0},
       {3, -4, 0.5},
       {0, 0, 0},
       false,
       json{{"xyz", {-4, 3, -0.5}},
            {"rpy_deg", {20, 0, 0}},
            {"v_body", nullptr},
            // at pitch 0 and yaw 0 Euler angle errors are rotations about north, east, down
            {"pose_var", {0.04, 0.01, 0.09, 9e-4, 4e-4, 1e-4}}}},
  };
}

// Runs one link over every case (and an invalid sample, which must not appear), with a
// TIMESYNC request from the "FC" and a GPS origin.
void run(PositionMessage message, std::vector<std::uint8_t>& out, nlohmann::json& expect) {
  std::int64_t steady = 1000 * kMs;
  std::int64_t system = kSystemStart;
  std::vector<std::vector<std::uint8_t>> incoming;
  Timesync request{0, 123'456'789, 0, 0};
  incoming.push_back(encodeFrame(kTimesync, {0, 1, 1}, payloadOf(request)));
  BodySlot slot;
  LinkOptions o;
  o.message = message;
  o.gps_origin = GpsOrigin{47.3977419, 8.5455938, 488.25};
  Link link(
      o, std::make_unique<Capture>(out, incoming, message == PositionMessage::Odometry), slot,
      [&] { return steady; }, [&] { return system; });
  link.step();  // heartbeat, TIMESYNC answer and request, origin
  expect["timesync_answer_tc1"] = std::to_string(system);
  std::uint8_t reset = 0;
  for (const Case& c : cases()) {
    steady += 40 * kMs;
    system += 40 * kMs;
    slot.put(sampleOf(c, steady, system, reset));
    link.step();
    nlohmann::json e = c.expected;
    e["name"] = c.name;
    e["time_usec"] = std::to_string((system - 5 * kMs) / 1000);
    e["reset_counter"] = reset;
    e["quality"] = 80;
    expect["positions"].push_back(e);
    ++reset;
    BodySample invalid = sampleOf(c, steady + 1, system, reset);
    invalid.valid = false;  // the failsafe: never on the wire
    steady += 40 * kMs;
    system += 40 * kMs;
    slot.put(invalid);
    link.step();
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: irpos-mavlink-fixture DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  nlohmann::json expect;
  std::vector<std::uint8_t> odometry, vision;
  run(PositionMessage::Odometry, odometry, expect["odometry"]);
  run(PositionMessage::VisionPositionEstimate, vision, expect["vision"]);
  expect["gps_origin"] = {{"latitude", 473977419}, {"longitude", 85455938}, {"altitude", 488250}};
  std::ofstream(dir + "/odometry.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(odometry.data()),
             static_cast<std::streamsize>(odometry.size()));
  std::ofstream(dir + "/vision.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(vision.data()),
             static_cast<std::streamsize>(vision.size()));
  std::ofstream(dir + "/cases.json") << expect.dump(2) << "\n";
  // The ODOMETRY stream as irpos-mavlink's DroneCAN transport puts it on the bus (node 100 ->
  // node 10, serial 0), for the test's own DroneCAN decoder.
  std::ofstream(dir + "/dronecan.json") << g_dronecan.dump() << "\n";
  return 0;
}
