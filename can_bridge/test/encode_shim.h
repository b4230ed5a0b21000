/* C interface to the C++ encoder, so a C99 test program can decode what irpos_can_frames emits. */
#ifndef IRPOS_CAN_ENCODE_SHIM_H
#define IRPOS_CAN_ENCODE_SHIM_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  uint32_t id;     /* CAN identifier */
  uint8_t data[8]; /* payload */
} irpos_shim_frame;

/* Inputs in the wire units, so the test can compare exactly. */
typedef struct {
  int32_t pos_mm[3];    /* x, y, z, mm */
  int32_t ypr_cdeg[3];  /* yaw, pitch, roll, 0.01 deg */
  uint8_t status;       /* FixStatus code */
  int32_t residual_cpx; /* residual, 0.01 px */
  int32_t sigma_mm;     /* sqrt(trace(cov)), mm */
  uint8_t led_set;      /* Fix::led_set, 255 = not known */
} irpos_shim_fix;

#define IRPOS_SHIM_FIX_FRAMES 4 /* position, orientation, quality, LED set */

void irpos_shim_reset(uint32_t base_id); /* fresh encoder state and config */
void irpos_shim_encode_fix(const irpos_shim_fix* fix, irpos_shim_frame out[IRPOS_SHIM_FIX_FRAMES]);
void irpos_shim_encode_status(int have_fix, uint8_t last_status, int64_t age_ms,
                              int writer_conflict, irpos_shim_frame* out);

#ifdef __cplusplus
}
#endif

#endif
