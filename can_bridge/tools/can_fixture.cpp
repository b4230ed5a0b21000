// irpos-can-fixture OUT.json: encodes a few fixes and status frames and writes the frames with
// the values the encoder was given (DBC units), for the independent DBC decoder test
// (test-dbc/dbc.test.mjs, npm package candied).
#include <Eigen/Geometry>
#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "irpos/can/frames.hpp"

namespace {

using irpos::can::CanFrame;
using nlohmann::json;

json frameJson(const CanFrame& f, json expect) {
  return {{"id", f.id}, {"extended", f.extended}, {"data", f.data}, {"expect", std::move(expect)}};
}

struct Input {
  double x, y, z;           // m
  double yaw, pitch, roll;  // deg
  irpos::vision::FixStatus status;
  double residual_px;
  double sigma_mm;
  bool tracking;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: irpos-can-fixture OUT.json\n");
    return 2;
  }
  using irpos::vision::FixStatus;
  const Input inputs[] = {
      {1.2344, -5.6786, 2.5, 45.004, -10.0, 179.99, FixStatus::Ok, 0.37, 12.3, false},
      {-32.767, 32.767, -0.0004, -179.99, 89.9, -0.006, FixStatus::Ok, 655.34, 65534, true},
      {12.0, 8.5, 1.75, 123.456, 30.0, -45.0, FixStatus::Implausible, 2.25, 250.4, false},
      {0, 0, 0, 0, 0, 0, FixStatus::NoLeds, 0, 0, false},
  };
  constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
  irpos::can::EncoderState st;
  const irpos::can::EncoderConfig cfg;
  json frames = json::array();
  int group = 0;
  for (const Input& in : inputs) {
    irpos::vision::Fix fix;
    fix.status = in.status;
    fix.position_m = {in.x, in.y, in.z};
    fix.orientation = Eigen::AngleAxisd(in.yaw * kDegToRad, Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(in.pitch * kDegToRad, Eigen::Vector3d::UnitY()) *
                      Eigen::AngleAxisd(in.roll * kDegToRad, Eigen::Vector3d::UnitX());
    fix.residual_px = in.residual_px;
    const double s_m = in.sigma_mm / 1000.0;
    fix.position_cov_m2 = Eigen::Matrix3d::Identity() * (s_m * s_m / 3.0);
    fix.tracking = in.tracking;
    // Every set id kind: the one tripod, another set, the last id, not known.
    constexpr std::array<std::uint8_t, 4> kSets{0, 3, 254, irpos::vision::kNoLedSet};
    fix.led_set = kSets[static_cast<std::size_t>(group) % kSets.size()];
    const auto f = irpos::can::encodeFix(fix, st, cfg);
    frames.push_back(frameJson(f[0], {{"PosGroup", group},
                                      {"PosX", in.x * 1000},
                                      {"PosY", in.y * 1000},
                                      {"PosZ", in.z * 1000}}));
    frames.push_back(frameJson(
        f[1], {{"OriGroup", group}, {"Yaw", in.yaw}, {"Pitch", in.pitch}, {"Roll", in.roll}}));
    frames.push_back(frameJson(f[2], {{"QualGroup", group},
                                      {"FixStatus", static_cast<int>(in.status)},
                                      {"PosClamped", 0},
                                      {"Tracking", in.tracking ? 1 : 0},
                                      {"Residual", in.residual_px},
                                      {"PosSigma", in.sigma_mm}}));
    frames.push_back(frameJson(f[3], {{"SetGroup", group}, {"LedSet", fix.led_set}}));
    const int age = 40 * group;
    const bool conflict = group % 2 == 1;  // WriterConflict both ways
    frames.push_back(
        frameJson(irpos::can::encodeStatus({true, in.status, age, false, conflict}, st, cfg),
                  {{"StatLastGroup", group},
                   {"WriterConflict", conflict ? 1 : 0},
                   {"BridgeState", in.status == FixStatus::Ok ? 0 : 1},
                   {"LastFixStatus", static_cast<int>(in.status)},
                   {"FixAge", age},
                   {"FixCount", group + 1},
                   {"InvalidFixCount", group < 2 ? 0 : group - 1}}));
    ++group;
  }
  std::ofstream out(argv[1]);
  out << json{{"frames", frames}}.dump(1) << '\n';
  return out.good() ? 0 : 1;
}
