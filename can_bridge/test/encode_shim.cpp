// C shim over the C++ encoder for decoder_c99_test.c.
#include "encode_shim.h"

#include <Eigen/Geometry>
#include <cstring>

#include "irpos/can/frames.hpp"

namespace {

irpos::can::EncoderState g_state;    // the test is single-threaded
irpos::can::EncoderConfig g_config;  // default config, base set by irpos_shim_reset

void copyOut(const irpos::can::CanFrame& f, irpos_shim_frame* out) {
  out->id = f.id;
  std::memcpy(out->data, f.data.data(), 8);
}

}  // namespace

extern "C" void irpos_shim_reset(uint32_t base_id) {
  g_state = {};
  g_config = {};
  g_config.base_id = base_id;
}

extern "C" void irpos_shim_encode_fix(const irpos_shim_fix* in,
                                      irpos_shim_frame out[IRPOS_SHIM_FIX_FRAMES]) {
  constexpr double kCdegToRad = 3.14159265358979323846 / 18000.0;
  irpos::vision::Fix fix;
  fix.status = static_cast<irpos::vision::FixStatus>(in->status);
  fix.position_m = Eigen::Vector3d(in->pos_mm[0], in->pos_mm[1], in->pos_mm[2]) / 1000.0;
  fix.orientation = Eigen::AngleAxisd(in->ypr_cdeg[0] * kCdegToRad, Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(in->ypr_cdeg[1] * kCdegToRad, Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(in->ypr_cdeg[2] * kCdegToRad, Eigen::Vector3d::UnitX());
  fix.residual_px = in->residual_cpx / 100.0;
  const double s_m = in->sigma_mm / 1000.0;
  fix.position_cov_m2 = Eigen::Matrix3d::Identity() * (s_m * s_m / 3.0);
  fix.led_set = in->led_set;
  const auto frames = irpos::can::encodeFix(fix, g_state, g_config);
  static_assert(frames.size() == IRPOS_SHIM_FIX_FRAMES);
  for (int i = 0; i < IRPOS_SHIM_FIX_FRAMES; ++i)
    copyOut(frames[static_cast<std::size_t>(i)], &out[i]);
}

extern "C" void irpos_shim_encode_status(int have_fix, uint8_t last_status, int64_t age_ms,
                                         int writer_conflict, irpos_shim_frame* out) {
  irpos::can::StatusInput in;
  in.writer_conflict = writer_conflict != 0;
  in.have_fix = have_fix != 0;
  in.last_status = static_cast<irpos::vision::FixStatus>(last_status);
  in.age_ms = age_ms;
  copyOut(irpos::can::encodeStatus(in, g_state, g_config), out);
}
