/* libFuzzer target: the C99 flight-controller CAN decoder (can_bridge/fc/irpos_can.h), built as
 * C99 as a firmware would build it. Input: byte 0 picks the base identifier; then 12-byte
 * records, one frame each:
 *   byte 0      bits 0-2: identifier offset from the base (0..7; 5..7 are not ours)
 *               bit 3: write the correct E2E CRC into data[0], so the fuzzer reaches the alive
 *               counter and group logic without having to find CRCs
 *               bits 4-7: frame length 0..15 (only 8 is valid)
 *   bytes 1-2   milliseconds since the previous frame (12 bits; the tick wraps early)
 *   byte 3      the timeout passed to the freshness queries, ms
 *   bytes 4-11  frame data */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "irpos_can.h"

int LLVMFuzzerTestOneInput(const uint8_t* input, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t* input, size_t size) {
  static const uint32_t kBases[4] = {0x300u, 0x000u, 0x7FCu, 0x1FFFFFF0u};
  irpos_can_rx rx;
  uint32_t now_ms = 0xFFFFF000u;
  size_t i;
  if (size == 0) return 0;
  irpos_can_init(&rx, kBases[input[0] & 3u]);
  for (i = 1; i + 12 <= size; i += 12) {
    const uint8_t* r = input + i;
    const uint32_t offset = r[0] & 7u;
    uint8_t data[8];
    int result;
    memcpy(data, r + 4, 8);
    if ((r[0] & 8u) && offset <= IRPOS_CAN_OFF_LED_SET) data[0] = irpos_can_e2e_crc(offset, data);
    now_ms += (uint32_t)r[1] | ((uint32_t)(r[2] & 0x0Fu) << 8);
    result = irpos_can_rx_frame(&rx, rx.base_id + offset, data, (uint8_t)(r[0] >> 4), now_ms);
    /* The documented results and invariants. */
    if (result < IRPOS_CAN_ERR_REPEAT || result > IRPOS_CAN_LED_SET) abort();
    if ((rx.pend_mask & ~0x17u) != 0u || rx.fix.group > 15u || rx.status.last_group > 15u) abort();
    if (result == IRPOS_CAN_FIX && rx.fix.rx_ms != now_ms) abort();
    if (irpos_can_fix_fresh(&rx, now_ms, r[3]) && !rx.fix.valid) abort();
    (void)irpos_can_link_alive(&rx, now_ms, r[3]);
  }
  return 0;
}
