/* The flight-controller decoder, compiled as strict C99, decoding what the C++ encoder emits. */
#include <stdio.h>

#include "encode_shim.h"
#include "irpos_can.h"

static int g_failures = 0;
#define CHECK(cond)                                          \
  do {                                                       \
    if (!(cond)) {                                           \
      printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond); \
      ++g_failures;                                          \
    }                                                        \
  } while (0)

#define BASE 0x300u

static int feed(irpos_can_rx* rx, const irpos_shim_frame* f, uint32_t now) {
  return irpos_can_rx_frame(rx, f->id, f->data, 8u, now);
}

static irpos_shim_fix sample(int32_t x) {
  irpos_shim_fix s;
  s.pos_mm[0] = x;
  s.pos_mm[1] = -5678;
  s.pos_mm[2] = 2500;
  s.ypr_cdeg[0] = 4500;
  s.ypr_cdeg[1] = -1000;
  s.ypr_cdeg[2] = 17999;
  s.status = 0u;
  s.residual_cpx = 123;
  s.sigma_mm = 42;
  s.led_set = 7u;
  return s;
}

static void test_round_trip(void) {
  irpos_can_rx rx;
  irpos_shim_frame f[IRPOS_SHIM_FIX_FRAMES];
  irpos_shim_fix s = sample(1234);
  irpos_can_init(&rx, BASE);
  irpos_shim_reset(BASE);
  irpos_shim_encode_fix(&s, f);
  CHECK(!irpos_can_fix_fresh(&rx, 0u, 100u));
  CHECK(feed(&rx, &f[0], 1000u) == IRPOS_CAN_PARTIAL);
  CHECK(feed(&rx, &f[1], 1000u) == IRPOS_CAN_PARTIAL);
  CHECK(feed(&rx, &f[2], 1000u) == IRPOS_CAN_FIX);
  CHECK(rx.fix.pos_mm[0] == 1234 && rx.fix.pos_mm[1] == -5678 && rx.fix.pos_mm[2] == 2500);
  CHECK(rx.fix.ypr_cdeg[0] == 4500 && rx.fix.ypr_cdeg[1] == -1000);
  CHECK(rx.fix.ypr_cdeg[2] == 17999);
  CHECK(rx.fix.fix_status == 0u && rx.fix.flags == 0u && rx.fix.valid);
  CHECK(rx.fix.residual_cpx == 123u && rx.fix.sigma_mm == 42u);
  CHECK(irpos_can_fix_fresh(&rx, 1100u, 100u));
  CHECK(!irpos_can_fix_fresh(&rx, 1101u, 100u));
  CHECK(irpos_can_fix_age_ms(&rx, 1050u) == 50u);
  CHECK(feed(&rx, &f[0], 1000u) == IRPOS_CAN_ERR_REPEAT); /* same frame again */
  CHECK(rx.repeated_frames == 1u);
}

static void test_bad_crc(void) {
  irpos_can_rx rx;
  irpos_shim_frame f[IRPOS_SHIM_FIX_FRAMES];
  irpos_shim_fix s = sample(1);
  int byte, bit;
  irpos_can_init(&rx, BASE);
  irpos_shim_reset(BASE);
  irpos_shim_encode_fix(&s, f);
  for (byte = 0; byte < 8; ++byte) {
    for (bit = 0; bit < 8; ++bit) { /* every single-bit error is caught */
      irpos_shim_frame bad = f[0];
      bad.data[byte] = (uint8_t)(bad.data[byte] ^ (1u << bit));
      CHECK(feed(&rx, &bad, 0u) == IRPOS_CAN_ERR_CRC);
    }
  }
  { /* a position frame presented as orientation fails: the Data ID differs */
    irpos_shim_frame moved = f[0];
    moved.id = BASE + 1u;
    CHECK(feed(&rx, &moved, 0u) == IRPOS_CAN_ERR_CRC);
  }
  CHECK(feed(&rx, &f[0], 0u) == IRPOS_CAN_PARTIAL);
  CHECK(rx.crc_errors == 65u && !rx.have_fix);
}

static void test_group_mixing(void) {
  irpos_can_rx rx;
  irpos_shim_frame a[IRPOS_SHIM_FIX_FRAMES], b[IRPOS_SHIM_FIX_FRAMES];
  irpos_shim_fix sa = sample(1111), sb = sample(2222);
  irpos_can_init(&rx, BASE);
  irpos_shim_reset(BASE);
  irpos_shim_encode_fix(&sa, a);                    /* group n */
  irpos_shim_encode_fix(&sb, b);                    /* group n + 1 */
  CHECK(feed(&rx, &a[0], 0u) == IRPOS_CAN_PARTIAL); /* x from group n */
  CHECK(feed(&rx, &b[1], 0u) == IRPOS_CAN_PARTIAL); /* discards group n */
  CHECK(feed(&rx, &b[2], 0u) == IRPOS_CAN_PARTIAL); /* no position of group n+1 yet */
  CHECK(!rx.have_fix && rx.discarded_groups == 1u);
  CHECK(rx.lost_frames == 0u); /* first frames seen on 0x301/0x302: no loss to count */
  CHECK(feed(&rx, &b[0], 0u) == IRPOS_CAN_FIX);
  CHECK(rx.have_fix && rx.fix.pos_mm[0] == 2222);
}

static void test_skip_and_status(void) {
  irpos_can_rx rx;
  irpos_shim_frame f1[IRPOS_SHIM_FIX_FRAMES], f2[IRPOS_SHIM_FIX_FRAMES], st;
  irpos_shim_fix s = sample(7);
  int i;
  irpos_can_init(&rx, BASE);
  irpos_shim_reset(BASE);
  irpos_shim_encode_fix(&s, f1);
  irpos_shim_encode_fix(&s, f2); /* lost on the bus */
  irpos_shim_encode_fix(&s, f2);
  for (i = 0; i < 3; ++i) feed(&rx, &f1[i], 10u);
  for (i = 0; i < 3; ++i) CHECK(feed(&rx, &f2[i], 20u) == (i == 2 ? IRPOS_CAN_FIX : 1));
  CHECK(rx.lost_frames == 3u);
  irpos_shim_encode_status(1, 0u, 30, 0, &st);
  CHECK(feed(&rx, &st, 0xFFFFFFF0u) == IRPOS_CAN_STATUS);
  CHECK(rx.status.state == IRPOS_CAN_STATE_OK && rx.status.age_ms == 30u);
  CHECK(rx.status.writer_conflict == 0u);
  CHECK(rx.status.fixes_sent == 3u && rx.status.last_group == 2u);
  CHECK(irpos_can_link_alive(&rx, 0x10u, 0x20u)); /* the tick wrapped */
  CHECK(!irpos_can_link_alive(&rx, 0x11u, 0x20u));
  irpos_shim_encode_status(0, 0u, 0, 1, &st); /* another writer of the fix matched */
  CHECK(feed(&rx, &st, 0u) == IRPOS_CAN_STATUS);
  CHECK(rx.status.state == IRPOS_CAN_STATE_STALE && rx.status.age_ms == IRPOS_CAN_NA_U16);
  CHECK(rx.status.writer_conflict == 1u && rx.status.age_clamped == 0u);
  CHECK(rx.status.last_fix_status == 255u);
  /* after a silence longer than IRPOS_CAN_RESYNC_MS the same counter is accepted (restart) */
  CHECK(feed(&rx, &st, 0u + IRPOS_CAN_RESYNC_MS) == IRPOS_CAN_ERR_REPEAT);
  CHECK(feed(&rx, &st, 1u + IRPOS_CAN_RESYNC_MS) == IRPOS_CAN_STATUS);
  CHECK(irpos_can_rx_frame(&rx, 0x2FFu, st.data, 8u, 0u) == IRPOS_CAN_IGNORED);
  CHECK(irpos_can_rx_frame(&rx, BASE + 5u, st.data, 8u, 0u) == IRPOS_CAN_IGNORED);
  CHECK(irpos_can_rx_frame(&rx, BASE, st.data, 7u, 0u) == IRPOS_CAN_ERR_LEN);
}

/* Issue #16: the LED-set frame (base + 4) of a group, after the three (the bridge's order), before
 * them (another transmit order), or missing (a bridge before it). */
static void test_led_set(void) {
  irpos_can_rx rx;
  irpos_shim_frame f[IRPOS_SHIM_FIX_FRAMES];
  irpos_shim_fix s = sample(55);
  int i;
  irpos_can_init(&rx, BASE);
  irpos_shim_reset(BASE);
  irpos_shim_encode_fix(&s, f);
  CHECK(f[3].id == BASE + IRPOS_CAN_OFF_LED_SET);
  for (i = 0; i < 2; ++i) CHECK(feed(&rx, &f[i], 0u) == IRPOS_CAN_PARTIAL);
  CHECK(feed(&rx, &f[2], 0u) == IRPOS_CAN_FIX);
  CHECK(rx.fix.led_set == IRPOS_CAN_NO_LED_SET); /* not arrived yet */
  CHECK(feed(&rx, &f[3], 0u) == IRPOS_CAN_LED_SET);
  CHECK(rx.fix.led_set == 7u && rx.fix.pos_mm[0] == 55 && rx.discarded_groups == 0u);
  CHECK(feed(&rx, &f[3], 0u) == IRPOS_CAN_ERR_REPEAT);

  s.led_set = 3u; /* set frame first */
  irpos_shim_encode_fix(&s, f);
  CHECK(feed(&rx, &f[3], 10u) == IRPOS_CAN_PARTIAL);
  for (i = 0; i < 2; ++i) CHECK(feed(&rx, &f[i], 10u) == IRPOS_CAN_PARTIAL);
  CHECK(feed(&rx, &f[2], 10u) == IRPOS_CAN_FIX);
  CHECK(rx.fix.led_set == 3u && rx.discarded_groups == 0u);

  s.led_set = 254u; /* set frame lost or never sent: the fix is used, its set unknown */
  irpos_shim_encode_fix(&s, f);
  for (i = 0; i < 3; ++i) feed(&rx, &f[i], 20u);
  CHECK(rx.have_fix && rx.fix.valid && rx.fix.led_set == IRPOS_CAN_NO_LED_SET);

  s.led_set = 255u; /* the bridge knows no set: sent as such */
  irpos_shim_encode_fix(&s, f);
  for (i = 0; i < 4; ++i) feed(&rx, &f[i], 30u);
  CHECK(rx.fix.led_set == IRPOS_CAN_NO_LED_SET && rx.lost_frames == 1u);

  s.led_set = 9u; /* E2E like the other frames: a flipped bit, or a set frame of another group */
  irpos_shim_encode_fix(&s, f);
  for (i = 0; i < 3; ++i) feed(&rx, &f[i], 40u);
  f[3].data[2] = (uint8_t)(f[3].data[2] ^ 0x01u);
  CHECK(feed(&rx, &f[3], 40u) == IRPOS_CAN_ERR_CRC);
  CHECK(rx.fix.led_set == IRPOS_CAN_NO_LED_SET);
  {
    irpos_shim_frame g[IRPOS_SHIM_FIX_FRAMES];
    irpos_shim_encode_fix(&s, g); /* next group */
    CHECK(feed(&rx, &g[3], 40u) == IRPOS_CAN_PARTIAL);
    CHECK(rx.fix.led_set == IRPOS_CAN_NO_LED_SET); /* not attached to the last fix */
  }
}

int main(void) {
  test_round_trip();
  test_bad_crc();
  test_group_mixing();
  test_skip_and_status();
  test_led_set();
  if (g_failures == 0) printf("irpos_can C99 decoder: all checks passed\n");
  return g_failures == 0 ? 0 : 1;
}
