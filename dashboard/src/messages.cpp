#include "messages.hpp"

#include <cctype>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace irpos::dashboard {
namespace {

using nlohmann::json;

json vec(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}

}  // namespace

std::string statusName(vision::FixStatus status) {
  std::string name(vision::toString(status));
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

FixRecord toFixRecord(const FrameView& frame, std::int64_t now_system_ns) {
  const vision::Fix& f = frame.fix;
  FixRecord r;
  r.seq = f.sequence;
  r.stamp_ns = frame.system_stamp_ns;
  r.status = f.status;
  r.position_m = f.position_m;
  r.orientation = f.orientation;
  r.range_m = f.range_m;
  r.led_set = f.led_set;
  r.joint_led_set = f.joint_led_set;
  r.leds_in_pose = f.leds_in_pose;
  r.sigma_m = f.position_cov_m2.diagonal().cwiseMax(0.0).cwiseSqrt();
  r.residual_px = f.residual_px;
  for (std::size_t i = 0; i < 3; ++i) {
    r.image_points_px[i] = {f.image_points_px[i].x, f.image_points_px[i].y};
  }
  r.latency_ms = static_cast<double>(now_system_ns - frame.system_stamp_ns) * 1e-6;
  r.processing_ms = f.timings.total_us * 1e-3;
  if (frame.truth_m != nullptr) r.truth_m = *frame.truth_m;
  return r;
}

std::string timestampText(std::int64_t ns) {
  const std::int64_t sec = ns >= 0 ? ns / 1'000'000'000 : -((-ns + 999'999'999) / 1'000'000'000);
  const std::int64_t us = (ns - sec * 1'000'000'000) / 1000;
  char text[40];
  std::snprintf(text, sizeof text, "%lld.%06lld", static_cast<long long>(sec),
                static_cast<long long>(us));
  return text;
}

std::string helloJson(const SceneInfo& s) {
  json leds = json::array();
  for (const auto& led : s.leds_m) leds.push_back(vec(led));
  // Every LED set the pipeline uses (the site map, or the one tripod as set 0), for the top and
  // side views: id and LEDs in the world frame, image order.
  json sets = json::array();
  for (const vision::LedSet& set : s.channels.site.sets) {
    json set_leds = json::array();
    for (const auto& led : set.leds.imageOrder()) set_leds.push_back(vec(set.world_from_set * led));
    sets.push_back({{"id", set.id}, {"leds_m", set_leds}});
  }
  const json j{{"type", "hello"},
               {"version", s.version},
               {"source", s.source},
               {"simulator", s.simulator},
               {"camera", {{"width", s.width_px}, {"height", s.height_px}}},
               {"tripod", {{"leds_m", leds}}},
               {"site", {{"sets", sets}}},
               {"volume", {{"min_m", vec(s.volume_min_m)}, {"max_m", vec(s.volume_max_m)}}}};
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::optional<Eigen::Quaterniond> unitQuaternion(const Eigen::Quaterniond& q) {
  const Eigen::Vector4d c = q.coeffs();
  if (!c.allFinite()) return std::nullopt;
  const double largest = c.cwiseAbs().maxCoeff();
  if (!(largest > 0)) return std::nullopt;
  const Eigen::Vector4d scaled = c / largest;  // largest component ±1: the norm is in [1, 2]
  return Eigen::Quaterniond(Eigen::Vector4d(scaled / scaled.norm()));
}

std::string fixJson(const FixRecord& f) {
  json points = json::array();
  for (const auto& p : f.image_points_px) points.push_back({p.x(), p.y()});
  const auto q = unitQuaternion(f.orientation);
  const json j{{"type", "fix"},
               {"seq", f.seq},
               {"stamp_ns", f.stamp_ns},
               {"status", statusName(f.status)},
               {"valid", f.status == vision::FixStatus::Ok && q.has_value()},
               {"position_m", vec(f.position_m)},
               {"orientation_q", q ? json{q->w(), q->x(), q->y(), q->z()} : json(nullptr)},
               {"range_m", f.range_m},
               {"led_set", f.led_set == vision::kNoLedSet ? json(nullptr) : json(f.led_set)},
               {"joint_led_set",
                f.joint_led_set == vision::kNoLedSet ? json(nullptr) : json(f.joint_led_set)},
               {"leds_in_pose", f.leds_in_pose},
               {"sigma_m", vec(f.sigma_m)},
               {"residual_px", f.residual_px},
               {"image_points_px", points},
               {"latency_ms", f.latency_ms},
               {"processing_ms", f.processing_ms},
               {"truth_m", f.truth_m ? vec(*f.truth_m) : json(nullptr)}};
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string statusJson(const StatusFigures& s) {
  json can = nullptr;
  if (s.can) {
    can = {{"state", s.can->state},
           {"sent", s.can->sent},
           {"dropped", s.can->dropped},
           {"errors", s.can->errors},
           {"reconnects", s.can->reconnects},
           {"age_s", s.can_age_s},
           {"interface", s.can->interface_name},
           {"last_error", s.can->last_error},
           {"writer_state", s.can->writer_state},
           {"refused", s.can->refused},
           {"foreign_writers", s.can->foreign_writers},
           {"received", s.can->received},
           {"skipped", s.can->skipped}};
  }
  const app::RecorderCounters& rec = s.stats.recorder;  // as in irpos/status and /metrics
  const json recorder{{"active", rec.active},
                      {"frames_written", rec.written},
                      {"frames_dropped", rec.dropped},
                      {"frames_unrecorded", rec.unrecorded},
                      {"failed", rec.failed}};
  const json j{
      {"type", "status"},
      {"fps_in", s.stats.fps_in},
      {"fps_out", s.stats.fps_out},
      {"dropped", s.stats.dropped},
      {"camera_state", app::toString(s.source.state)},
      {"last_error", s.source.last_error},
      {"fix_counts", s.fix_counts},
      {"uptime_s", s.stats.uptime_s},
      {"clients",
       {{"mjpeg", s.mjpeg_clients}, {"ws", s.ws_clients}, {"foxglove", s.foxglove_clients}}},
      {"can", can},
      {"recorder", recorder}};
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace irpos::dashboard
