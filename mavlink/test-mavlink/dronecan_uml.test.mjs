// The host half of the DroneCAN system test: what irpos-mavlink put on a real kernel's vcan0 in
// user-mode-linux (tests/system/dronecan_uml_driver.cpp: candump -L, the body estimates the
// service published, the times of what the driver did), decoded by the DroneCAN decoder written
// from the spec (dronecan_spec.mjs, checked against the spec's own values in
// dronecan_spec.test.mjs) and the MAVLink inside by node-mavlink. Needs IRPOS_UML_DIR.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { decodeAll, sequenceGaps } from './decode.mjs';
import {
  BitReader, GET_NODE_INFO, getNodeInfoResponse, NODE_STATUS, nodeStatus, readCandump, reassemble,
  TARGETTED, targetted,
} from './dronecan_spec.mjs';

const dir = process.env.IRPOS_UML_DIR;
const dump = readFileSync(join(dir, 'dronecan_dump.log'), 'utf8');
const frames = readCandump(dump);
const bodies = JSON.parse(readFileSync(join(dir, 'bodies.json'), 'utf8'));
const { events } = JSON.parse(readFileSync(join(dir, 'events.json'), 'utf8'));
const mavlinkLog = readFileSync(join(dir, 'mavlink.log'), 'utf8');
const OURS = 100, FC = 10, GUI = 127;
const SLACK_S = 0.5;  // scheduling of an emulated kernel on a shared 2-core host

const signatureOf = (d) => {
  if (!d.service && d.typeId === 341) return NODE_STATUS;
  if (!d.service && d.typeId === 3001) return TARGETTED;
  if (d.service && d.typeId === 1) return GET_NODE_INFO;
  return null;
};
const { transfers, errors } = reassemble(frames, signatureOf);
const ours = transfers.filter((t) => t.source === OURS);
const statuses = ours.filter((t) => !t.service && t.typeId === 341);
const tunnel = ours.filter((t) => !t.service && t.typeId === 3001);

test('every frame follows the transport rules: tail bytes, toggles, transfer CRCs', () => {
  // candump -d reports frames its own socket lost; with those the capture proves nothing.
  assert.deepEqual(dump.split('\n').filter((l) => /DROPCOUNT/.test(l)), [], 'the capture lost frames');
  assert.ok(frames.length > 1000, `only ${frames.length} frames captured`);
  assert.deepEqual(errors, []);
  for (const f of frames) assert.ok(f.id < 2 ** 29);
});

test('NodeStatus every second from node 100, also while no estimate comes', () => {
  const span = events.end - statuses[0].t;
  assert.ok(statuses.length >= span - 1, `${statuses.length} NodeStatus in ${span.toFixed(1)} s`);
  assert.ok(statuses[0].t <= tunnel[0].t, 'announced at once, before any tunnelled frame');
  const gaps = statuses.slice(1).map((s, i) => s.t - statuses[i].t).sort((a, b) => a - b);
  const median = gaps[gaps.length >> 1];
  assert.ok(Math.abs(median - 1) < 0.05, `median period ${median} s`);
  // The median holds the schedule to the spec's 1 s; a single gap may stretch while the emulated
  // kernel is starved (seen: 1.9 s, then 0.3 s back on the grid), but never towards the 3 s
  // after which a node counts as offline (NodeStatus OFFLINE_TIMEOUT_MS).
  assert.ok(gaps.at(-1) <= 2, `longest gap ${gaps.at(-1)} s`);
  const decoded = statuses.map((s) => nodeStatus(new BitReader(s.payload)));
  for (const n of decoded) {
    assert.equal(n.health, 0, 'HEALTH_OK');
    assert.equal(n.mode, 0, 'MODE_OPERATIONAL');
  }
  for (let i = 1; i < decoded.length; i++) assert.ok(decoded[i].uptime >= decoded[i - 1].uptime);
  assert.ok(Math.abs(decoded.at(-1).uptime - decoded[0].uptime - (statuses.length - 1)) <= 2);
  statuses.forEach((s, i) => assert.equal(s.transferId, (statuses[0].transferId + i) % 32));
  assert.ok(statuses.filter((s) => s.t > events.service_stopped).length >= 3,
            'NodeStatus goes on after the estimates stopped');
});

// Each MAVLink frame starts a Targetted transfer: the packets node-mavlink finds are mapped back
// to the transfer (and its capture time) holding their first byte.
async function tunnelPackets() {
  const bytes = [];
  const starts = [];  // [byte offset, transfer]
  for (const t of tunnel) {
    starts.push([bytes.length, t]);
    bytes.push(...targetted(t.payload).buffer);
  }
  const { packets, crcErrors } = await decodeAll(Buffer.from(bytes));
  let at = 0, k = 0;
  for (const p of packets) {
    while (k + 1 < starts.length && starts[k + 1][0] <= at) k++;
    p.t = starts[k][1].t;
    at += 10 + p.payloadLength + 2 + (p.signed ? 13 : 0);
  }
  return { packets, crcErrors, bytes: bytes.length };
}

test('the tunnel: Targetted broadcasts to node 10 carrying MAVLink 2 that node-mavlink accepts', async () => {
  assert.ok(tunnel.length > 200);
  tunnel.forEach((t, i) => {
    const m = targetted(t.payload);
    assert.equal(m.protocol, 1, 'MAVLINK2');
    assert.equal(m.targetNode, FC);
    assert.equal(m.serialId, 0);
    assert.ok(m.buffer.length >= 1 && m.buffer.length <= 120);
    assert.equal(t.priority, 16);
    assert.equal(t.transferId, (tunnel[0].transferId + i) % 32, 'transfer ids count up mod 32');
  });
  const { packets, crcErrors } = await tunnelPackets();
  assert.equal(crcErrors, 0);
  assert.deepEqual(sequenceGaps(packets), [], 'sequence +1 per frame');
  assert.ok(packets.every((p) => p.sysid === 1 && p.compid === 197));
});

// ENU/FLU -> NED/FRD, written here again: p_ned = (y, x, -z); R_ned_frd = A R_enu_flu F with
// A the axis swap and F = diag(1, -1, -1); the velocity in the body FRD frame.
const A = [[0, 1, 0], [1, 0, 0], [0, 0, -1]];
const F = [[1, 0, 0], [0, -1, 0], [0, 0, -1]];
const mul = (a, b) => a.map((row) => b[0].map((_, j) => row.reduce((s, v, k) => s + v * b[k][j], 0)));
const mulv = (a, v) => a.map((row) => row.reduce((s, x, k) => s + x * v[k], 0));
const tr = (a) => a[0].map((_, j) => a.map((row) => row[j]));
function rot([w, x, y, z]) {
  const n = Math.hypot(w, x, y, z);
  [w, x, y, z] = [w / n, x / n, y / n, z / n];
  return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
          [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
          [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]];
}
const f32 = (got, want, what) => {
  const bound = 1e-6 + Math.abs(want) * 2.4e-7;
  assert.ok(Math.abs(got - want) <= bound, `${what}: got ${got}, want ${want}`);
};

test('ODOMETRY through the tunnel equals what irpos-service published, in NED/FRD', async () => {
  const { packets } = await tunnelPackets();
  const byStamp = new Map(bodies.map((b) => [(BigInt(b.stamp_ns) / 1000n).toString(), b]));
  // Only what the test's DDS recorder also heard can be compared: irpos-mavlink may match the
  // service before the recorder does (a CI run's first ODOMETRY came 604 ms before the recorder's
  // first estimate). Inside the recorded span every ODOMETRY must match.
  const stamps = bodies.map((b) => BigInt(b.stamp_ns) / 1000n);
  const first = stamps.reduce((a, b) => (b < a ? b : a));
  const last = stamps.reduce((a, b) => (b > a ? b : a));
  const all = packets.filter((p) => p.name === 'ODOMETRY');
  const odo = all.filter((p) => BigInt(p.data.timeUsec) >= first && BigInt(p.data.timeUsec) <= last);
  assert.ok(odo.length >= 150, `${odo.length} ODOMETRY inside the recorded span`);
  assert.ok(all.every((p) => BigInt(p.data.timeUsec) <= last || p.t <= events.service_stopped),
            'no ODOMETRY newer than the last estimate published');
  let worstAngle = 0;
  for (const { data: m, t } of odo) {
    const b = byStamp.get(m.timeUsec.toString());
    assert.ok(b, `ODOMETRY ${m.timeUsec} (at ${t}) matches no published body estimate`);
    assert.equal(b.status, 0, 'only valid estimates are sent');
    const [x, y, z] = b.pos;
    [m.x, m.y, m.z].forEach((v, k) => f32(v, [y, x, -z][k], `position ${k}`));
    const want = mul(mul(A, rot(b.quat)), F);
    const got = rot(m.q);
    for (let i = 0; i < 3; i++) {
      for (let j = 0; j < 3; j++) {
        worstAngle = Math.max(worstAngle, Math.abs(got[i][j] - want[i][j]));
        assert.ok(Math.abs(got[i][j] - want[i][j]) < 1e-6, `R[${i}][${j}] at ${m.timeUsec}`);
      }
    }
    if (b.vel_valid) {
      const v = mulv(tr(want), mulv(A, b.vel));
      [m.vx, m.vy, m.vz].forEach((g, k) => f32(g, v[k], `velocity ${k}`));
    } else {
      assert.ok(Number.isNaN(m.vx), 'no velocity yet: NaN');
    }
    f32(m.poseCovariance[0], b.pose_var[1], 'north variance = ENU y variance');
    f32(m.poseCovariance[6], b.pose_var[0], 'east variance = ENU x variance');
    f32(m.poseCovariance[11], b.pose_var[2], 'down variance');
    assert.equal(m.frameId, 20, 'MAV_FRAME_LOCAL_FRD');
    assert.equal(m.childFrameId, 12, 'MAV_FRAME_BODY_FRD');
    assert.equal(m.resetCounter, b.reset_counter);
    assert.equal(m.quality, b.quality);
  }
  const valid = bodies.filter((b) => b.status === 0).length;
  console.log(`${odo.length} ODOMETRY (of ${valid} valid estimates, cap 50 Hz; ` +
              `${all.length - odo.length} before the recorder's first) all match; ` +
              `worst rotation matrix element difference ${worstAngle.toExponential(2)}`);
  assert.ok(!odo.some((p) => p.t > events.service_stopped + 0.2 + SLACK_S),
            'no position after the estimates stopped (stale timeout 200 ms)');
  const beats = packets.filter((p) => p.name === 'HEARTBEAT');
  const after = beats.filter((p) => p.t > events.service_stopped + 0.2 + SLACK_S);
  assert.ok(after.length >= 2, 'heartbeats go on');
  assert.equal(after.at(-1).data.systemStatus, 5, 'MAV_STATE_CRITICAL');
});

test('a TIMESYNC request of the flight controller in the tunnel is answered in the tunnel', async () => {
  const { packets } = await tunnelPackets();
  const answers = packets.filter((p) => p.name === 'TIMESYNC' && p.data.ts1 === 4242n);
  assert.equal(answers.length, 1);
  assert.ok(answers[0].data.tc1 > 0n, 'our time in tc1');
  // Each cansend is a process start in the emulated kernel: timed from the request's last frame.
  const lastRequestFrame = frames.filter((f) => f.id === 0x100bb90a).at(-1);
  assert.ok(lastRequestFrame, 'the request in the capture');
  assert.ok(answers[0].t - lastRequestFrame.t < 1 + SLACK_S, `answered after ${answers[0].t - lastRequestFrame.t} s`);
});

test('GetNodeInfo of the GUI tool is answered with our name, version and unique id', () => {
  const requests = transfers.filter((t) => t.service && t.request && t.source === GUI);
  assert.deepEqual(requests.map((r) => [r.destination, r.transferId]), [[OURS, 5], [99, 6]]);
  const responses = transfers.filter((t) => t.service && !t.request);
  assert.equal(responses.length, 1, 'one answer: node 99 is not on the bus, we are not node 99');
  const r = responses[0];
  assert.equal(r.source, OURS);
  assert.equal(r.destination, GUI);
  assert.equal(r.typeId, 1);
  assert.equal(r.transferId, 5, 'the request\'s transfer id');
  assert.equal(r.priority, 30, 'the request\'s priority');
  // Spec: a server answers within 0.5 s; the emulated kernel gets some slack.
  assert.ok(r.tEnd - requests[0].t < 0.5 + SLACK_S, `answered after ${r.tEnd - requests[0].t} s`);
  const info = getNodeInfoResponse(r.payload);
  assert.equal(info.name, 'org.irpos.mavlink');
  const version = /irpos-mavlink (\d+)\.(\d+)\./.exec(mavlinkLog);
  assert.ok(version, 'the version in irpos-mavlink\'s log');
  assert.deepEqual([info.software.major, info.software.minor], [+version[1], +version[2]]);
  assert.equal(info.software.flags, 0, 'no vcs_commit, no image_crc');
  assert.deepEqual([info.hardware.major, info.hardware.minor], [0, 0]);
  assert.equal(info.hardware.uniqueId.length, 16);
  assert.ok(info.hardware.uniqueId.some((b) => b !== 0), 'a unique id');
  assert.deepEqual(info.hardware.certificate, []);
  assert.equal(info.status.health, 0);
  assert.equal(info.status.mode, 0);
  const before = statuses.filter((s) => s.t <= r.t).at(-1);
  const uptime = nodeStatus(new BitReader(before.payload)).uptime;
  assert.ok(info.status.uptime >= uptime && info.status.uptime <= uptime + 2, 'uptime as NodeStatus');
});
