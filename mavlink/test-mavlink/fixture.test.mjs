// irpos-mavlink-fixture's frames (known body poses) decoded by node-mavlink: every field as meant.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { decodeAll, rpyDeg, DIAG, sequenceGaps } from './decode.mjs';

const dir = process.env.IRPOS_FIXTURE_DIR;
const cases = JSON.parse(readFileSync(join(dir, 'cases.json'), 'utf8'));
// Floats on the wire: 24-bit mantissas, so a relative part (2^-23 ≈ 1.2e-7) on top of `tol`.
const near = (got, want, tol, what) => {
  const bound = tol + Math.abs(want) * 2.4e-7;
  assert.ok(Math.abs(got - want) <= bound, `${what}: got ${got}, want ${want} (±${bound})`);
};

async function decoded(file) {
  const { packets, crcErrors } = await decodeAll(readFileSync(join(dir, file)));
  assert.equal(crcErrors, 0, 'node-mavlink refused a CRC');
  assert.ok(packets.length > 0);
  for (const p of packets) {
    assert.equal(p.magic, 0xfd, 'MAVLink 2');
    assert.equal(p.sysid, 1);
    assert.equal(p.compid, 197, 'MAV_COMP_ID_VISUAL_INERTIAL_ODOMETRY');
    assert.notEqual(p.name, '?', `message ${p.msgid} unknown to node-mavlink`);
  }
  assert.deepEqual(sequenceGaps(packets), [], 'sequence numbers increase by one');
  return packets;
}

function checkCommon(packets, expect) {
  const hb = packets.find((p) => p.name === 'HEARTBEAT').data;
  assert.equal(hb.type, 18, 'MAV_TYPE_ONBOARD_CONTROLLER');
  assert.equal(hb.autopilot, 8, 'MAV_AUTOPILOT_INVALID');
  assert.equal(hb.mavlinkVersion, 3);
  const answer = packets.find((p) => p.name === 'TIMESYNC' && p.data.tc1 !== 0n).data;
  assert.equal(answer.ts1, 123456789n, 'the request ts1 comes back');
  assert.equal(answer.tc1, BigInt(expect.timesync_answer_tc1), 'our clock, ns');
  assert.equal(answer.targetSystem, 1);
  const request = packets.find((p) => p.name === 'TIMESYNC' && p.data.tc1 === 0n);
  assert.ok(request, 'we ask for the FC clock too');
  const origin = packets.find((p) => p.name === 'SET_GPS_GLOBAL_ORIGIN').data;
  assert.equal(origin.latitude, cases.gps_origin.latitude);
  assert.equal(origin.longitude, cases.gps_origin.longitude);
  assert.equal(origin.altitude, cases.gps_origin.altitude);
  // Heartbeats: ACTIVE while valid estimates go out, CRITICAL after an invalid one.
  const states = new Set(packets.filter((p) => p.name === 'HEARTBEAT').map((p) => p.data.systemStatus));
  assert.ok(states.has(4) && states.has(5), `MAV_STATE_ACTIVE and CRITICAL seen: ${[...states]}`);
}

test('ODOMETRY: every field as meant, CRC accepted, sequence increasing', async () => {
  const packets = await decoded('odometry.bin');
  checkCommon(packets, cases.odometry);
  const odo = packets.filter((p) => p.name === 'ODOMETRY').map((p) => p.data);
  assert.equal(odo.length, cases.odometry.positions.length, 'invalid estimates are not sent');
  odo.forEach((m, i) => {
    const e = cases.odometry.positions[i];
    assert.equal(m.timeUsec, BigInt(e.time_usec), `${e.name} time_usec`);
    assert.equal(m.frameId, 20, 'MAV_FRAME_LOCAL_FRD');
    assert.equal(m.childFrameId, 12, 'MAV_FRAME_BODY_FRD');
    assert.equal(m.estimatorType, 2, 'MAV_ESTIMATOR_TYPE_VISION');
    assert.equal(m.resetCounter, e.reset_counter);
    assert.equal(m.quality, e.quality);
    [m.x, m.y, m.z].forEach((v, k) => near(v, e.xyz[k], 1e-6, `${e.name} xyz[${k}]`));
    near(Math.hypot(...m.q), 1, 1e-6, `${e.name} |q|`);
    rpyDeg(m.q).forEach((v, k) => near(v, e.rpy_deg[k], 1e-4, `${e.name} rpy[${k}]`));
    if (e.v_body) {
      [m.vx, m.vy, m.vz].forEach((v, k) => near(v, e.v_body[k], 1e-6, `${e.name} v[${k}]`));
      [0, 6, 11].forEach((d, k) => near(m.velocityCovariance[d], e.vel_var[k], 1e-9,
        `${e.name} velocity variance ${k}`));
    } else {
      assert.ok(Number.isNaN(m.vx) && Number.isNaN(m.velocityCovariance[0]),
        `${e.name}: unknown velocity is NaN`);
    }
    assert.ok(Number.isNaN(m.rollspeed), 'angular rates unknown');
    if (e.pose_var) {
      DIAG.forEach((d, k) => near(m.poseCovariance[d], e.pose_var[k], 1e-9,
        `${e.name} pose variance ${k}`));
    }
  });
});

test('VISION_POSITION_ESTIMATE: NED position, Euler angles, covariance', async () => {
  const packets = await decoded('vision.bin');
  checkCommon(packets, cases.vision);
  const vpe = packets.filter((p) => p.name === 'VISION_POSITION_ESTIMATE').map((p) => p.data);
  assert.equal(vpe.length, cases.vision.positions.length);
  assert.equal(packets.filter((p) => p.name === 'ODOMETRY').length, 0);
  vpe.forEach((m, i) => {
    const e = cases.vision.positions[i];
    assert.equal(m.usec, BigInt(e.time_usec));
    assert.equal(m.resetCounter, e.reset_counter);
    [m.x, m.y, m.z].forEach((v, k) => near(v, e.xyz[k], 1e-6, `${e.name} xyz[${k}]`));
    [m.roll, m.pitch, m.yaw].forEach((v, k) =>
      near((v * 180) / Math.PI, e.rpy_deg[k], 1e-4, `${e.name} rpy[${k}]`));
    if (e.pose_var) {
      DIAG.forEach((d, k) => near(m.covariance[d], e.pose_var[k], 1e-9, `${e.name} var ${k}`));
    }
  });
});
