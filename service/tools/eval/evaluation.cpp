#include "evaluation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "body_track.hpp"
#include "irpos/common/percentile.hpp"
#include "irpos/replay/replay.hpp"
#include "irpos/sim/scenario.hpp"

namespace irpos::eval {
namespace {

class SimSource final : public FrameSource {
 public:
  explicit SimSource(const sim::Scenario& s) : scenario_(s) {}
  const std::string& name() const override { return scenario_.name(); }
  std::size_t size() const override { return scenario_.frameCount(); }
  FrameSample get(std::size_t i) const override {
    sim::SimFrame f = scenario_.frame(i);
    FrameSample s;
    s.image = std::move(f.image);
    s.info = {f.sequence, f.stamp_ns};
    s.world_from_camera = f.truth.world_from_camera;
    s.group_distance_m = f.truth.group_distance_m;
    s.fix_expected = f.truth.fix_expected;
    s.continues_previous = f.truth.continues_previous;
    return s;
  }

 private:
  const sim::Scenario& scenario_;
};

class ReplaySource final : public FrameSource {
 public:
  ReplaySource(const replay::ReplayReader& r, std::string name, bool continuous)
      : reader_(r), name_(std::move(name)), continuous_(continuous) {}
  const std::string& name() const override { return name_; }
  std::size_t size() const override { return reader_.size(); }
  FrameSample get(std::size_t i) const override {
    replay::ReplayFrame f = reader_.read(i);
    FrameSample s;
    s.image = std::move(f.image);
    s.info = {f.sequence, f.stamp_ns};
    s.error = f.error;
    // Also where the recording marked a scene break (or its run reset the pipeline).
    s.continues_previous = continuous_ && !f.discontinuity;
    if (f.truth) {
      s.world_from_camera = f.truth->world_from_camera;
      s.group_distance_m = f.truth->group_distance_m;
      s.fix_expected = f.truth->fix_expected;
    }
    return s;
  }

 private:
  const replay::ReplayReader& reader_;
  std::string name_;
  bool continuous_;
};

// The set of `site` with this id, or nullptr.
const vision::LedSet* setOf(const vision::SiteMap& site, int id) {
  for (const auto& s : site.sets) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

// Whether the fix's image points are its set's LEDs seen from the true pose.
bool rightSet(const vision::Fix& fix, const vision::Pose& world_from_camera,
              const vision::SiteMap& site, const vision::CameraModel& camera, double within_px) {
  const vision::LedSet* set = setOf(site, fix.led_set);
  if (set == nullptr) return false;
  const vision::Pose camera_from_world = world_from_camera.inverse();
  const auto leds = set->leds.imageOrder();
  for (std::size_t i = 0; i < 3; ++i) {
    const auto px = vision::project(camera, camera_from_world * (set->world_from_set * leds[i]));
    if (!px || cv::norm(*px - fix.image_points_px[i]) > within_px) return false;
  }
  return true;
}

// The true range of a frame: camera to the tripod, or with a site map to the nearest LED set.
std::optional<double> trueRange(const FrameSample& s, const Options& opt) {
  if (!s.world_from_camera) return std::nullopt;
  const Eigen::Vector3d& c = s.world_from_camera->translation;
  if (!opt.site) return (c - opt.world_from_tripod.translation).norm();
  std::optional<double> nearest;
  for (const auto& set : opt.site->sets) {
    const double r = (c - set.world_from_set.translation).norm();
    if (!nearest || r < *nearest) nearest = r;
  }
  return nearest;
}

struct Group {
  Row row;
  double sq_m = 0, sq_pct = 0;
  std::size_t with_truth = 0;
  std::vector<double> times_us;
  HandoverTally handover;
  JointFigures joint;  // sums of squares until the end
  double joint_sq_m = 0, single_sq_m = 0;
};

}  // namespace

std::unique_ptr<FrameSource> simSource(const sim::Scenario& scenario) {
  return std::make_unique<SimSource>(scenario);
}

std::unique_ptr<FrameSource> replaySource(const replay::ReplayReader& reader, std::string name,
                                          bool continuous) {
  return std::make_unique<ReplaySource>(reader, std::move(name), continuous);
}

vision::AttitudeObservation simulatedImu(const vision::Pose& world_from_camera,
                                         std::int64_t stamp_ns, std::size_t index, double sigma_deg,
                                         double mount_error_deg) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  std::mt19937_64 rng(0x696D75ULL ^ (index * 0x9E3779B97F4A7C15ULL));  // "imu"
  std::normal_distribution<double> noise(0.0, sigma_deg * kDeg);
  const Eigen::Vector3d truth =
      world_from_camera.rotation.inverse() * Eigen::Vector3d(0, 0, -1);  // gravity, camera frame
  // One draw a statement: two draws in one expression are unsequenced, and GCC (right to left)
  // and clang (left to right) would give the axes each other's noise. Z first: the order GCC
  // used, so the figures held in tests/integration/accuracy_test.cpp stay the same.
  const double z_rad = noise(rng);
  const double x_rad = noise(rng);
  const Eigen::Quaterniond error =
      Eigen::AngleAxisd(mount_error_deg * kDeg, Eigen::Vector3d::UnitX()) *
      Eigen::AngleAxisd(x_rad, Eigen::Vector3d::UnitX()) *
      Eigen::AngleAxisd(z_rad, Eigen::Vector3d::UnitZ());
  vision::AttitudeObservation a;
  a.gravity_camera = (error * truth).normalized();
  a.stamp_ns = stamp_ns;
  a.sigma_rad = sigma_deg * kDeg;
  return a;
}

std::vector<Row> evaluate(const FrameSource& source, const Processor& process, const Options& opt) {
  std::map<double, Group> groups;
  const std::size_t n =
      opt.max_frames > 0 ? std::min(opt.max_frames, source.size()) : source.size();
  auto last_report = std::chrono::steady_clock::now();
  if (opt.progress) opt.progress(0, n);  // the start, for the rate and the time left
  std::optional<BodyTrack> body;
  if (opt.body) body.emplace(*opt.body);
  for (std::size_t i = 0; i < n; ++i) {
    FrameSample s = source.get(i);
    if (opt.imu_sigma_deg > 0 && s.world_from_camera) {
      s.info.attitude = simulatedImu(*s.world_from_camera, s.info.stamp_ns, i, opt.imu_sigma_deg,
                                     opt.imu_mount_error_deg);
    }
    Group& g = groups[s.group_distance_m];
    if (opt.site && !g.row.identity_errors) g.row.identity_errors = 0;
    g.row.name = source.name();
    g.row.distance_m = s.group_distance_m;
    ++g.row.frames;
    if (s.error) {
      ++g.row.unreadable;
      ++g.row.statuses["UNREADABLE"];
      continue;
    }
    if (s.fix_expected && s.world_from_camera &&
        vision::checkOrientation(s.world_from_camera->rotation, s.info.stamp_ns, std::nullopt,
                                 opt.orientation, 0.0)) {
      // The vehicle is beyond the attitude the pipeline is configured to accept: every pose is
      // refused there by design, whatever the LEDs in view.
      s.fix_expected = false;
      ++g.row.beyond_attitude_bounds;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const vision::Fix fix = process(s.image, s.info, !s.continues_previous);
    g.times_us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    ++g.row.statuses[std::string(vision::toString(fix.status))];
    if (body) body->add(i, s, fix, trueRange(s, opt));
    if (opt.site &&
        g.handover.add(i, fix, s.world_from_camera, s.fix_expected, !s.continues_previous) &&
        body && body->lastRestart() != body::Restart::None &&
        body->lastRestart() != body::Restart::First) {
      g.handover.bodyRestartedAtHandover();
    }
    if (s.fix_expected && !fix.valid()) {
      ++g.row.missed[std::string(vision::toString(fix.status)) + ": " + std::string(fix.detail)];
      if (opt.on_missed) opt.on_missed(i, s, fix);
    }
    g.row.expected += s.fix_expected ? 1 : 0;
    if (fix.valid()) {
      ++(s.fix_expected ? g.row.valid : g.row.valid_unexpected);
      if (s.world_from_camera) {
        const double err = (fix.position_m - s.world_from_camera->translation).norm();
        vision::Pose origin = opt.world_from_tripod;
        bool wrong_set = false;
        if (opt.site) {
          const vision::LedSet* set = setOf(*opt.site, fix.led_set);
          if (set != nullptr) origin = set->world_from_set;
          wrong_set = !rightSet(fix, *s.world_from_camera, *opt.site, opt.camera, opt.identity_px);
          if (wrong_set) ++*g.row.identity_errors;
        }
        if (fix.leds_in_pose > 3 && opt.single_set_position) {
          if (const auto single = opt.single_set_position(fix)) {
            ++g.joint.frames;
            g.joint_sq_m += err * err;
            g.single_sq_m += (*single - s.world_from_camera->translation).squaredNorm();
          }
        }
        const double range = (s.world_from_camera->translation - origin.translation).norm();
        g.sq_m += err * err;
        g.sq_pct += std::pow(100.0 * err / range, 2);
        ++g.with_truth;
        g.row.max_error_m = std::max(g.row.max_error_m, err);
        if (wrong_set || err > opt.wrong_fraction * range) {
          ++g.row.wrong;
          if (opt.on_wrong) opt.on_wrong(i, s, fix);
        }
      }
    }
    if (opt.progress && std::chrono::steady_clock::now() - last_report > std::chrono::seconds(1)) {
      opt.progress(i + 1, n);
      last_report = std::chrono::steady_clock::now();
    }
  }
  if (opt.progress) opt.progress(n, n);
  const std::map<double, BodyFigures> body_figures =
      body ? body->figures(opt.body_max_range_m) : decltype(body_figures){};
  if (body && opt.body_csv != nullptr) body->writeCsv(opt.body_csv, source.name());
  std::vector<Row> rows;
  for (auto& [distance, g] : groups) {
    Row r = g.row;
    if (body) {
      const auto it = body_figures.find(distance);
      r.body = it != body_figures.end() ? it->second : BodyFigures{};
    }
    if (opt.site) {
      r.handover = g.handover.figures();
      if (body && !r.handover->resets) r.handover->resets = 0;
      r.joint = g.joint;
      if (g.joint.frames > 0) {
        const auto n_joint = static_cast<double>(g.joint.frames);
        r.joint->rms_m = std::sqrt(g.joint_sq_m / n_joint);
        r.joint->single_set_rms_m = std::sqrt(g.single_sq_m / n_joint);
      }
    }
    r.valid_rate = r.expected ? static_cast<double>(r.valid) / static_cast<double>(r.expected) : 0;
    r.wrong_rate = r.frames ? static_cast<double>(r.wrong) / static_cast<double>(r.frames) : 0;
    if (g.with_truth) {
      r.rms_error_m = std::sqrt(g.sq_m / static_cast<double>(g.with_truth));
      r.rms_error_pct = std::sqrt(g.sq_pct / static_cast<double>(g.with_truth));
    }
    r.median_time_us = common::percentile(g.times_us, 50);
    r.p99_time_us = common::percentile(g.times_us, 99);
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string formatTable(const std::vector<Row>& rows) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-16s %7s %7s %8s %8s %9s %8s %9s %9s\n", "scenario", "dist_m",
                "frames", "valid%", "wrong%", "rms_m", "rms%", "max_m", "med_us");
  out += line;
  for (const Row& r : rows) {
    std::snprintf(line, sizeof line, "%-16s %7.1f %7zu %8.2f %8.3f %9.4f %8.3f %9.4f %9.1f\n",
                  r.name.c_str(), r.distance_m, r.frames, 100.0 * r.valid_rate,
                  100.0 * r.wrong_rate, r.rms_error_m, r.rms_error_pct, r.max_error_m,
                  r.median_time_us);
    out += line;
  }
  if (std::any_of(rows.begin(), rows.end(),
                  [](const Row& r) { return r.identity_errors.has_value(); })) {
    std::snprintf(line, sizeof line,
                  "\nLED sets (a fix from a wrong set is wrong):\n%-16s %10s %10s %8s %10s %8s %8s "
                  "%10s %10s\n",
                  "scenario", "id_errors", "handovers", "max_gap", "max_jump_m", "resets", "joint",
                  "joint_rms", "single_rms");
    out += line;
    for (const Row& r : rows) {
      if (!r.identity_errors) continue;
      const HandoverFigures h = r.handover.value_or(HandoverFigures{});
      const JointFigures jf = r.joint.value_or(JointFigures{});
      std::snprintf(line, sizeof line, "%-16s %10zu %10zu %8zu %10.4f %8s %8zu %10.5f %10.5f\n",
                    r.name.c_str(), *r.identity_errors, h.handovers, h.max_gap_frames, h.max_jump_m,
                    h.resets ? std::to_string(*h.resets).c_str() : "-", jf.frames, jf.rms_m,
                    jf.single_set_rms_m);
      out += line;
    }
  }
  if (std::none_of(rows.begin(), rows.end(), [](const Row& r) { return r.body.has_value(); })) {
    return out;
  }
  std::snprintf(
      line, sizeof line,
      "\nbody (vehicle frame through the mounting):\n%-16s %7s %8s %10s %10s %8s %9s %10s "
      "%8s\n",
      "scenario", "dist_m", "v_frames", "v_rms_mps", "v_max_mps", "v_nees", "v_invalid",
      "pos_rms_m", "resets");
  out += line;
  for (const Row& r : rows) {
    if (!r.body) continue;
    const BodyFigures& b = *r.body;
    std::snprintf(line, sizeof line, "%-16s %7.1f %8zu %10.4f %10.4f %8.2f %9zu %10.4f %8zu\n",
                  r.name.c_str(), r.distance_m, b.velocity_frames, b.velocity_rms_mps,
                  b.velocity_max_mps, b.velocity_nees, b.velocity_invalid_frames, b.position_rms_m,
                  b.restarts);
    out += line;
  }
  return out;
}

std::string formatJson(const std::vector<Row>& rows, const std::string& pipeline_name) {
  nlohmann::json j;
  j["pipeline"] = pipeline_name;
  j["scenarios"] = nlohmann::json::array();
  for (const Row& r : rows) {
    j["scenarios"].push_back({{"name", r.name},
                              {"distance_m", r.distance_m},
                              {"frames", r.frames},
                              {"expected_frames", r.expected},
                              {"valid", r.valid},
                              {"valid_unexpected", r.valid_unexpected},
                              {"beyond_attitude_bounds", r.beyond_attitude_bounds},
                              {"wrong", r.wrong},
                              {"unreadable", r.unreadable},
                              {"valid_rate", r.valid_rate},
                              {"wrong_rate", r.wrong_rate},
                              {"rms_error_m", r.rms_error_m},
                              {"rms_error_pct", r.rms_error_pct},
                              {"max_error_m", r.max_error_m},
                              {"median_time_us", r.median_time_us},
                              {"p99_time_us", r.p99_time_us},
                              {"statuses", r.statuses},
                              {"missed", r.missed}});
    if (r.identity_errors) j["scenarios"].back()["identity_errors"] = *r.identity_errors;
    if (r.handover) {
      auto& h = j["scenarios"].back()["handover"];
      h = {{"handovers", r.handover->handovers},
           {"max_gap_frames", r.handover->max_gap_frames},
           {"max_jump_m", r.handover->max_jump_m}};
      if (r.handover->resets) h["resets"] = *r.handover->resets;
    }
    if (r.joint) {
      j["scenarios"].back()["joint"] = {{"frames", r.joint->frames},
                                        {"rms_error_m", r.joint->rms_m},
                                        {"single_set_rms_error_m", r.joint->single_set_rms_m}};
    }
    if (r.body) {
      j["scenarios"].back()["body"] = {{"velocity_frames", r.body->velocity_frames},
                                       {"velocity_rms_mps", r.body->velocity_rms_mps},
                                       {"velocity_max_mps", r.body->velocity_max_mps},
                                       {"velocity_nees", r.body->velocity_nees},
                                       {"velocity_invalid_frames", r.body->velocity_invalid_frames},
                                       {"position_rms_m", r.body->position_rms_m},
                                       {"restarts", r.body->restarts},
                                       {"max_range_m", r.body->max_range_m}};
    }
  }
  return j.dump(2);
}

}  // namespace irpos::eval
