// What irpos-mavlink sent over UDP in the system test (tests/system/mavlink_test.cpp), fed by a
// DDS writer of BodyState, decoded by node-mavlink: every ODOMETRY field as the test wrote it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { decodeAll, rpyDeg, sequenceGaps } from './decode.mjs';

const dir = process.env.IRPOS_CAPTURE_DIR;
const expected = JSON.parse(readFileSync(join(dir, 'udp_expected.json'), 'utf8')).positions;
const near = (got, want, what) => {
  const bound = 1e-6 + Math.abs(want) * 2.4e-7;
  assert.ok(Math.abs(got - want) <= bound, `${what}: got ${got}, want ${want}`);
};

test('UDP capture: CRC accepted, sequence increasing, ODOMETRY as written on DDS', async () => {
  const { packets, crcErrors } = await decodeAll(readFileSync(join(dir, 'udp_capture.bin')));
  assert.equal(crcErrors, 0);
  assert.deepEqual(sequenceGaps(packets), [], 'sequence +1 per frame (UDP on loopback: no loss)');
  const byTime = new Map(expected.map((e) => [e.time_usec, e]));
  const odo = packets.filter((p) => p.name === 'ODOMETRY').map((p) => p.data);
  assert.ok(odo.length >= 30, `${odo.length} of ${expected.length} estimates`);
  for (const m of odo) {
    const e = byTime.get(m.timeUsec.toString());
    assert.ok(e, `ODOMETRY with time_usec ${m.timeUsec} was never written`);
    [m.x, m.y, m.z].forEach((v, k) => near(v, e.xyz[k], `xyz[${k}]`));
    rpyDeg(m.q).forEach((v, k) => assert.ok(Math.abs(v - e.rpy_deg[k]) < 1e-4, `rpy[${k}] ${v}`));
    [m.vx, m.vy, m.vz].forEach((v, k) => near(v, e.v_body[k], `v[${k}]`));
    assert.equal(m.frameId, 20);
    assert.equal(m.childFrameId, 12);
    assert.equal(m.resetCounter, 1);
    assert.equal(m.quality, 90);
    near(m.poseCovariance[0], 0.01, 'x variance');
    near(m.velocityCovariance[6], 0.04, 'vy variance');
  }
  const beats = packets.filter((p) => p.name === 'HEARTBEAT');
  assert.ok(beats.length >= 4);
  assert.equal(beats.at(-1).data.systemStatus, 5, 'MAV_STATE_CRITICAL once estimates stop');
});
