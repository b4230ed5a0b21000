/* irpos_can.h - header-only C99 decoder for the irpos position frames (flight-controller side).
 *
 * Layout: can_bridge/irpos.dbc (the single source of truth) and can_bridge/README.md.
 * No malloc, no floating point, no dependencies beyond <stdint.h>/<string.h>. Copy this file.
 *
 * Usage:
 *   static irpos_can_rx rx;
 *   irpos_can_init(&rx, 0x300u);               // base identifier configured on the bridge
 *   // in the CAN RX handler / task, for every classic frame (id without IDE/RTR flags):
 *   int r = irpos_can_rx_frame(&rx, id, data, len, now_ms);
 *   if (r == IRPOS_CAN_FIX) { rx.fix holds a complete, CRC-checked group }
 *   // in the control loop:
 *   if (irpos_can_fix_fresh(&rx, now_ms, 100u)) { use rx.fix.pos_mm[0..2], rx.fix.ypr_cdeg[] }
 *   else { fall back: the position is stale, invalid or was never received }
 *
 * What is checked per frame: length 8, the E2E CRC-8 (SAE J1850 over the 16-bit Data ID and
 * bytes 1..7), and the 4-bit alive counter per identifier: a repeated counter is rejected
 * (IRPOS_CAN_ERR_REPEAT), a jump is accepted and counted in rx.lost_frames. A position is
 * published only when the position, orientation and quality frames of one group counter have
 * all arrived; a frame of another group discards the partial group (rx.discarded_groups), so x of
 * fix n is never combined with y of fix n+1. now_ms is any free-running millisecond tick; it may
 * wrap (unsigned differences are used). After more than IRPOS_CAN_RESYNC_MS without a frame of an
 * identifier (e.g. a bridge restart, whose counters start at 0 again) its alive counter is taken
 * as is, not checked. fix.valid ignores the *_CLAMPED flags: a clamped value sits at its range
 * limit; check fix.flags if that matters to you.
 * The LED-set frame (base + 4, issue #16) is optional: a fix completes with the three frames
 * above; fix.led_set is the set id of that group's LED-set frame, IRPOS_CAN_NO_LED_SET until it
 * arrives (bridges before it never send it). The bridge sends it right after the quality frame:
 * when it comes after its group completed, it sets rx.fix.led_set and returns IRPOS_CAN_LED_SET.
 * A decoder before this frame ignores base + 4 (IRPOS_CAN_IGNORED) and keeps working.
 * Not re-entrant: call irpos_can_rx_frame from one context, or guard rx.
 */
#ifndef IRPOS_CAN_H
#define IRPOS_CAN_H

#include <stdint.h>
#include <string.h>

#ifdef __cplusplus
extern "C" {
#endif

#define IRPOS_CAN_OFF_POSITION 0u      /* base + 0 */
#define IRPOS_CAN_OFF_ORIENTATION 1u   /* base + 1 */
#define IRPOS_CAN_OFF_QUALITY 2u       /* base + 2 */
#define IRPOS_CAN_OFF_STATUS 3u        /* base + 3 */
#define IRPOS_CAN_OFF_LED_SET 4u       /* base + 4, sent with each fix after the quality frame */
#define IRPOS_CAN_DATA_ID_BASE 0x1E00u /* E2E Data ID = 0x1E00 + offset */

#ifndef IRPOS_CAN_RESYNC_MS
#define IRPOS_CAN_RESYNC_MS 500u /* silence after which an alive counter is not checked */
#endif

#define IRPOS_CAN_NA_S16 (-32768) /* signed signal not available (NaN at the bridge) */
#define IRPOS_CAN_NA_U16 65535u   /* unsigned signal not available / no fix yet */
#define IRPOS_CAN_NO_LED_SET 255u /* fix.led_set: not known (or no LED-set frame received) */

/* Quality flags (quality frame byte 3). */
#define IRPOS_CAN_FLAG_POS_CLAMPED 0x01u
#define IRPOS_CAN_FLAG_ORI_CLAMPED 0x02u
#define IRPOS_CAN_FLAG_RESIDUAL_CLAMPED 0x04u
#define IRPOS_CAN_FLAG_SIGMA_CLAMPED 0x08u
#define IRPOS_CAN_FLAG_INVALID_INPUT 0x10u
#define IRPOS_CAN_FLAG_TRACKING 0x20u

#define IRPOS_CAN_STATE_OK 0u
#define IRPOS_CAN_STATE_INVALID 1u
#define IRPOS_CAN_STATE_STALE 2u

/* irpos_can_rx_frame results: >= 0 accepted, < 0 rejected. */
#define IRPOS_CAN_IGNORED 0       /* not one of our identifiers */
#define IRPOS_CAN_PARTIAL 1       /* part of a group, stored */
#define IRPOS_CAN_FIX 2           /* a group completed: rx->fix updated */
#define IRPOS_CAN_STATUS 3        /* status frame: rx->status updated */
#define IRPOS_CAN_LED_SET 4       /* LED-set frame of the last fix: rx->fix.led_set updated */
#define IRPOS_CAN_ERR_LEN (-1)    /* not 8 bytes */
#define IRPOS_CAN_ERR_CRC (-2)    /* CRC mismatch */
#define IRPOS_CAN_ERR_REPEAT (-3) /* same alive counter as the previous frame of this id */

typedef struct {
  int16_t pos_mm[3];     /* x, y, z, world frame, mm (IRPOS_CAN_NA_S16: not available) */
  int16_t ypr_cdeg[3];   /* yaw, pitch, roll (Z-Y-X), 0.01 deg (NA as above) */
  uint8_t fix_status;    /* irpos FixStatus: 0 = Ok, see the DBC value table */
  uint8_t flags;         /* IRPOS_CAN_FLAG_* */
  uint16_t residual_cpx; /* RMS reprojection error, 0.01 px (NA_U16: not available) */
  uint16_t sigma_mm;     /* sqrt(trace(position covariance)), mm (NA_U16: not available) */
  uint8_t group;         /* the group counter, 0..15 */
  uint8_t led_set;       /* LED set of the pose, 0..254; IRPOS_CAN_NO_LED_SET: not known */
  uint8_t valid;         /* 1: fix_status Ok and no invalid input */
  uint32_t rx_ms;        /* tick when the group completed */
} irpos_can_fix;

typedef struct {
  uint8_t state;           /* IRPOS_CAN_STATE_* as seen by the bridge */
  uint8_t age_clamped;     /* 1: the fix age is >= 65534 ms */
  uint8_t writer_conflict; /* 1: another writer of the fix is matched; the bridge refuses it and
                              forwards only the trusted one (0 from bridges before issue #12) */
  uint8_t last_fix_status; /* FixStatus of the bridge's last fix, 255 = none */
  uint16_t age_ms;         /* age of the bridge's last fix when sent, ms (65535 = none) */
  uint8_t fixes_sent;      /* fixes sent, mod 256 */
  uint8_t invalid_fixes;   /* of those not valid, mod 256 */
  uint8_t last_group;      /* group counter of the bridge's last fix */
  uint32_t rx_ms;          /* tick when received */
} irpos_can_status;

typedef struct {
  uint32_t base_id;          /* identifier of the position frame */
  uint8_t last_alive[5];     /* last alive counter per frame type (offsets 0..4) */
  uint8_t seen[5];           /* 1 once a frame of that type was accepted */
  uint32_t last_rx_ms[5];    /* tick of the last accepted frame per type */
  uint8_t pend_group;        /* group counter of the partial group */
  uint8_t pend_mask;         /* bit per frame type received for pend_group */
  irpos_can_fix pend;        /* the partial group */
  irpos_can_fix fix;         /* the last complete group (valid when have_fix) */
  irpos_can_status status;   /* the last status frame (valid when have_status) */
  uint8_t have_fix;          /* 1 once a complete group was received */
  uint8_t have_status;       /* 1 once a status frame was received */
  uint32_t crc_errors;       /* frames rejected for their CRC */
  uint32_t repeated_frames;  /* frames rejected for a repeated alive counter */
  uint32_t lost_frames;      /* frames missing according to alive-counter jumps */
  uint32_t discarded_groups; /* partial groups dropped because another group started */
} irpos_can_rx;

/* CRC-8/SAE-J1850 (poly 0x1D, init 0xFF, xorout 0xFF), continued from `crc` (pass 0xFF first;
 * the final xor is applied by irpos_can_crc8_final). */
static inline uint8_t irpos_can_crc8_update(uint8_t crc, const uint8_t* p, uint32_t n) {
  uint32_t i;
  int b;
  for (i = 0; i < n; ++i) {
    crc = (uint8_t)(crc ^ p[i]);
    for (b = 0; b < 8; ++b) crc = (uint8_t)(((uint32_t)crc << 1) ^ ((crc & 0x80u) ? 0x1Du : 0u));
  }
  return crc;
}
static inline uint8_t irpos_can_crc8_final(uint8_t crc) {
  return (uint8_t)(crc ^ 0xFFu);
}

/* The E2E CRC expected in byte 0 of a frame of type `offset`. */
static inline uint8_t irpos_can_e2e_crc(uint32_t offset, const uint8_t* data) {
  uint8_t id[2];
  uint8_t crc;
  id[0] = (uint8_t)((IRPOS_CAN_DATA_ID_BASE + offset) & 0xFFu);
  id[1] = (uint8_t)((IRPOS_CAN_DATA_ID_BASE + offset) >> 8);
  crc = irpos_can_crc8_update(0xFFu, id, 2u);
  crc = irpos_can_crc8_update(crc, data + 1, 7u);
  return irpos_can_crc8_final(crc);
}

static inline int16_t irpos_can_s16(const uint8_t* p) {
  uint16_t u = (uint16_t)(p[0] | ((uint16_t)p[1] << 8));
  return (int16_t)(u >= 0x8000u ? -(int32_t)(0x10000u - u)
                                : (int32_t)u); /* no impl.-defined cast */
}
static inline uint16_t irpos_can_u16(const uint8_t* p) {
  return (uint16_t)(p[0] | ((uint16_t)p[1] << 8));
}

static inline void irpos_can_init(irpos_can_rx* rx, uint32_t base_id) {
  memset(rx, 0, sizeof *rx);
  rx->base_id = base_id;
}

static inline int irpos_can_rx_frame(irpos_can_rx* rx, uint32_t id, const uint8_t* data,
                                     uint8_t len, uint32_t now_ms) {
  uint32_t off;
  uint8_t alive, group;
  if (id < rx->base_id || id - rx->base_id > IRPOS_CAN_OFF_LED_SET) return IRPOS_CAN_IGNORED;
  off = id - rx->base_id;
  if (len != 8u) return IRPOS_CAN_ERR_LEN;
  if (irpos_can_e2e_crc(off, data) != data[0]) {
    ++rx->crc_errors;
    return IRPOS_CAN_ERR_CRC;
  }
  alive = (uint8_t)(data[1] & 0x0Fu);
  group = (uint8_t)(data[1] >> 4);
  if (rx->seen[off] && (uint32_t)(now_ms - rx->last_rx_ms[off]) <= IRPOS_CAN_RESYNC_MS) {
    uint8_t delta = (uint8_t)((alive - rx->last_alive[off]) & 0x0Fu);
    if (delta == 0u) {
      ++rx->repeated_frames;
      return IRPOS_CAN_ERR_REPEAT;
    }
    rx->lost_frames += (uint32_t)(delta - 1u);
  }
  rx->seen[off] = 1u;
  rx->last_alive[off] = alive;
  rx->last_rx_ms[off] = now_ms;

  if (off == IRPOS_CAN_OFF_STATUS) {
    rx->status.state = (uint8_t)(data[2] & 0x0Fu);
    rx->status.age_clamped = (uint8_t)((data[2] >> 4) & 1u);
    rx->status.writer_conflict = (uint8_t)((data[2] >> 5) & 1u);
    rx->status.last_fix_status = data[3];
    rx->status.age_ms = irpos_can_u16(data + 4);
    rx->status.fixes_sent = data[6];
    rx->status.invalid_fixes = data[7];
    rx->status.last_group = group;
    rx->status.rx_ms = now_ms;
    rx->have_status = 1u;
    return IRPOS_CAN_STATUS;
  }
  if (off == IRPOS_CAN_OFF_LED_SET && rx->have_fix && rx->fix.group == group &&
      (rx->pend_mask == 0u || rx->pend_group != group)) {
    rx->fix.led_set = data[2]; /* the usual order: after its group completed */
    return IRPOS_CAN_LED_SET;
  }
  if (rx->pend_mask != 0u && rx->pend_group != group) {
    ++rx->discarded_groups; /* never mix frames of two fixes */
    rx->pend_mask = 0u;
  }
  if (rx->pend_mask == 0u) rx->pend.led_set = IRPOS_CAN_NO_LED_SET; /* a new group */
  rx->pend_group = group;
  if (off == IRPOS_CAN_OFF_LED_SET) {
    rx->pend.led_set = data[2]; /* came before the rest of its group */
  } else if (off == IRPOS_CAN_OFF_POSITION) {
    rx->pend.pos_mm[0] = irpos_can_s16(data + 2);
    rx->pend.pos_mm[1] = irpos_can_s16(data + 4);
    rx->pend.pos_mm[2] = irpos_can_s16(data + 6);
  } else if (off == IRPOS_CAN_OFF_ORIENTATION) {
    rx->pend.ypr_cdeg[0] = irpos_can_s16(data + 2);
    rx->pend.ypr_cdeg[1] = irpos_can_s16(data + 4);
    rx->pend.ypr_cdeg[2] = irpos_can_s16(data + 6);
  } else {
    rx->pend.fix_status = data[2];
    rx->pend.flags = data[3];
    rx->pend.residual_cpx = irpos_can_u16(data + 4);
    rx->pend.sigma_mm = irpos_can_u16(data + 6);
  }
  rx->pend_mask = (uint8_t)(rx->pend_mask | (1u << off));
  if ((rx->pend_mask & 0x07u) != 0x07u) return IRPOS_CAN_PARTIAL;
  rx->pend.group = group;
  rx->pend.valid =
      (uint8_t)(rx->pend.fix_status == 0u && !(rx->pend.flags & IRPOS_CAN_FLAG_INVALID_INPUT));
  rx->pend.rx_ms = now_ms;
  rx->fix = rx->pend;
  rx->have_fix = 1u;
  rx->pend_mask = 0u;
  return IRPOS_CAN_FIX;
}

/* Milliseconds since the last complete group, or UINT32_MAX if none was received. */
static inline uint32_t irpos_can_fix_age_ms(const irpos_can_rx* rx, uint32_t now_ms) {
  return rx->have_fix ? (uint32_t)(now_ms - rx->fix.rx_ms) : UINT32_MAX;
}

/* 1 if the last complete group is valid and at most timeout_ms old (by the local tick). */
static inline int irpos_can_fix_fresh(const irpos_can_rx* rx, uint32_t now_ms,
                                      uint32_t timeout_ms) {
  return rx->have_fix && rx->fix.valid && irpos_can_fix_age_ms(rx, now_ms) <= timeout_ms;
}

/* 1 if a status (heartbeat) frame arrived within timeout_ms: the bridge is alive. */
static inline int irpos_can_link_alive(const irpos_can_rx* rx, uint32_t now_ms,
                                       uint32_t timeout_ms) {
  return rx->have_status && (uint32_t)(now_ms - rx->status.rx_ms) <= timeout_ms;
}

#ifdef __cplusplus
}
#endif

#endif /* IRPOS_CAN_H */
