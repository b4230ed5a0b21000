// The host half of the UML CAN system test: the frames irpos-can-bridge wrote on vcan0
// (candump -L logs) are decoded with irpos.dbc by the npm DBC parser candied (independent of
// our encoder and of the C decoder) and compared with what the DDS recorder inside UML got and
// with the failures the driver caused (can_uml_driver.cpp). Needs IRPOS_DBC, IRPOS_UML_DIR.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import {test} from 'node:test';

import {Can, Dbc} from 'candied';

import {crc8} from './crc8.mjs';

const dir = process.env.IRPOS_UML_DIR;
const db = new Dbc().load(fs.readFileSync(process.env.IRPOS_DBC, 'utf8'));
const can = new Can();
can.database = db;
const {events} = JSON.parse(fs.readFileSync(path.join(dir, 'events.json'), 'utf8'));
const fixes = JSON.parse(fs.readFileSync(path.join(dir, 'fixes.json'), 'utf8'));
const STALE_TIMEOUT_S = 0.1;  // the bridge's defaults
const HEARTBEAT_S = 0.1;
const SLACK_S = 0.1;  // scheduling under UML on a shared 2-core machine
// The reopen backoff is at most 1 s (unit-tested on an injected clock); the rest is room for the
// emulated kernel crawling under host load (seen: `ip link add` taking 6 s on a busy machine).
const RESUME_BOUND_S = 5;

// candump -L: "(1797199075.417742) vcan0 303#A1B2...".
function readDump(file) {
  const frames = [];
  for (const line of fs.readFileSync(path.join(dir, file), 'utf8').split('\n')) {
    const m = /^\((\d+\.\d+)\) vcan0 ([0-9A-F]+)#([0-9A-F]*)$/.exec(line.trim());
    if (!m) continue;
    const data = [...Buffer.from(m[3], 'hex')];
    const id = parseInt(m[2], 16);
    const msg = can.decode(can.createFrame(id, data));
    assert.ok(msg, `frame 0x${m[2]} is not in the DBC`);
    const def = [...db.messages.values()].find((d) => d.id === id);
    const raw = {};
    for (const [name, s] of msg.boundSignals) raw[name] = s.rawValue;
    const phys = {};
    for (const [name, spec] of def.signals) phys[name] = raw[name] * spec.factor + spec.offset;
    const dataId = 0x1e00 + (id - 0x300);
    frames.push({t: parseFloat(m[1]), id, data, phys, crcOk: crc8([dataId & 0xff, dataId >> 8,
                                                                 ...data.slice(1)]) === data[0]});
  }
  return frames;
}

const dump1 = readDump('dump.log');
const dump2 = readDump('dump2.log');
const all = [...dump1, ...dump2];
const status = (fs) => fs.filter((f) => f.id === 0x303);
const positions = (fs) => fs.filter((f) => f.id === 0x300);

// Complete groups: position, orientation, quality, LED set in a row with one group counter.
function groups(frames) {
  const out = [];
  for (let i = 0; i + 3 < frames.length; i++) {
    const [p, o, q, s] = frames.slice(i, i + 4);
    if (p.id === 0x300 && o.id === 0x301 && q.id === 0x302 && s.id === 0x304 &&
        [o.phys.OriGroup, q.phys.QualGroup, s.phys.SetGroup].every((g) => g === p.phys.PosGroup)) {
      out.push({t: p.t, p: p.phys, o: o.phys, q: q.phys, s: s.phys});
      i += 3;
    }
  }
  return out;
}

// Z-Y-X Euler angles of a quaternion (w, x, y, z), degrees, as can_bridge/README.md defines.
function ypr([w, x, y, z]) {
  const n = Math.hypot(w, x, y, z);
  [w, x, y, z] = [w / n, x / n, y / n, z / n];
  const r10 = 2 * (x * y + w * z), r00 = 1 - 2 * (y * y + z * z);
  const r20 = 2 * (x * z - w * y), r21 = 2 * (y * z + w * x), r22 = 1 - 2 * (x * x + y * y);
  const deg = 180 / Math.PI;
  return [Math.atan2(r10, r00) * deg, Math.asin(Math.max(-1, Math.min(1, -r20))) * deg,
          Math.atan2(r21, r22) * deg];
}
const angleDiff = (a, b) => Math.abs(((a - b + 540) % 360) - 180);

test('every frame decodes and passes its E2E CRC', () => {
  assert.ok(dump1.length > 500, `only ${dump1.length} frames in dump.log`);
  assert.ok(dump2.length > 20, `only ${dump2.length} frames in dump2.log`);
  for (const f of all) assert.ok(f.crcOk, `CRC of 0x${f.id.toString(16)} at ${f.t}`);
});

// A group is matched only against the fixes the test's reader got within MATCH_WINDOW_S of it
// (both stamped on UML's wall clock; either path may lag under host load). A group whose fix the
// reader never saw may stay unmatched only where the reader's frame sequences have a gap near it,
// one group per missing sequence; anything else unmatched is a wrong value on CAN.
const MATCH_WINDOW_S = 1.0;

// For each i with fixes[i + 1].seq - fixes[i].seq > 1: the sequences the reader missed there.
function readerGaps() {
  // Before its first fix: the reader matched the service's writer after the service had
  // published some (its sequences start at 0), and a group of such a fix can reach candump just
  // after the reader's first fix arrived.
  const gaps = [{from: -Infinity, to: fixes[0].t, left: fixes[0].seq}];
  for (let i = 0; i + 1 < fixes.length; i++) {
    const missing = fixes[i + 1].seq - fixes[i].seq - 1;
    if (missing > 0) gaps.push({from: fixes[i].t, to: fixes[i + 1].t, left: missing});
  }
  return gaps;
}

// The index of the fix group `g` carries: the first fix at or after `from` that arrived within the
// window and equals the group's position within the resolution; -1 if there is none.
function matchGroup(g, from) {
  const near = (f) => f.status === 0 && [0, 1, 2].every(
      (a) => Math.abs(f.pos[a] * 1000 - [g.p.PosX, g.p.PosY, g.p.PosZ][a]) <= 0.5 + 1e-6);
  for (let j = from; j < fixes.length && fixes[j].t <= g.t + MATCH_WINDOW_S; j++) {
    if (fixes[j].t >= g.t - MATCH_WINDOW_S && near(fixes[j])) return j;
  }
  return -1;
}

test('positions and orientations equal the published fixes within the resolution', () => {
  const first = fixes[0].t, last = fixes[fixes.length - 1].t;
  const gs = groups(dump1).filter((g) => g.t < events.kill && g.t > first && g.t < last &&
                                         g.q.FixStatus === 0);
  // The driver waits for 200 fixes sent before the kill; some fall outside [first, last].
  assert.ok(gs.length >= 150, `only ${gs.length} complete valid groups before the kill`);
  const gaps = readerGaps();
  let k = 0, matched = 0, unseen = 0, worstPos = 0, worstAng = 0;
  for (const g of gs) {
    // The fixes come in order on both paths: search forward from the last match.
    const j = matchGroup(g, k);
    if (j < 0) {
      const gap = gaps.find((x) => x.left > 0 && x.from <= g.t + MATCH_WINDOW_S &&
                                   x.to >= g.t - MATCH_WINDOW_S);
      assert.ok(gap, `group at ${g.t} (x ${g.p.PosX} mm) matches no published fix within ` +
                     `${MATCH_WINDOW_S} s and the reader missed no fix then`);
      gap.left--;
      unseen++;
      continue;
    }
    const f = fixes[j];
    for (let a = 0; a < 3; a++) {
      worstPos = Math.max(worstPos, Math.abs(f.pos[a] * 1000 - [g.p.PosX, g.p.PosY, g.p.PosZ][a]));
    }
    // The set id the service published (the sim's one tripod: set 0) made it through DDS.
    assert.equal(g.s.LedSet, f.led_set, `group at ${g.t}: LED set`);
    const want = ypr(f.quat);
    const got = [g.o.Yaw, g.o.Pitch, g.o.Roll];
    for (let a = 0; a < 3; a++) {
      const d = angleDiff(got[a], want[a]);
      worstAng = Math.max(worstAng, d);
      assert.ok(d <= 0.005 + 1e-6, `group at ${g.t}: angle ${a} ${got[a]} vs ${want[a]}`);
    }
    k = j + 1;
    matched++;
  }
  console.log(`${matched} groups matched published fixes, ${unseen} carried fixes the reader ` +
              `missed; worst |position error| ${worstPos.toFixed(3)} mm (resolution 1 mm), ` +
              `worst angle ${worstAng.toFixed(4)} deg`);
  assert.ok(matched >= 150, `only ${matched} groups matched`);
});

test('after the SIGKILL: STALE/INVALID within the timeout plus a heartbeat, at 10 Hz', () => {
  const after = status(dump1).filter((f) => f.t > events.kill && f.t < events.restart);
  const firstBad = after.find((f) => f.phys.BridgeState !== 0);
  assert.ok(firstBad, 'no STALE/INVALID status frame after the kill');
  const delay = firstBad.t - events.kill;
  console.log(`first non-OK status frame ${(delay * 1000).toFixed(1)} ms after the SIGKILL ` +
              `(bound ${(STALE_TIMEOUT_S + HEARTBEAT_S) * 1000} ms + ${SLACK_S * 1000} ms slack)`);
  assert.ok(delay <= STALE_TIMEOUT_S + HEARTBEAT_S + SLACK_S, `${delay} s`);
  const later = after.filter((f) => f.t > firstBad.t);
  for (const f of later) assert.notEqual(f.phys.BridgeState, 0, `OK at ${f.t} with no service`);
  const span = events.restart - firstBad.t;
  assert.ok(later.length >= Math.floor(span / HEARTBEAT_S) - 2,
            `${later.length} status frames in ${span.toFixed(2)} s`);
  for (let i = 1; i < later.length; i++) {
    assert.ok(later[i].t - later[i - 1].t <= HEARTBEAT_S + SLACK_S, `heartbeat gap at ${later[i].t}`);
  }
  const stray = positions(dump1).filter((f) => f.t > firstBad.t && f.t < events.restart);
  assert.equal(stray.length, 0, 'position frames with the service dead');
});

test('fixes and OK status return after the restart', () => {
  const back = groups(dump1).filter((g) => g.t > events.restart && g.t < events.link_down);
  assert.ok(back.length >= 60, `${back.length} groups after the restart`);
  const ok = status(dump1).filter((f) => f.t > events.restart && f.t < events.link_down &&
                                         f.phys.BridgeState === 0);
  assert.ok(ok.length >= 5, 'no OK status after the restart');
});

test('vcan0 down/up: frames resume without restarting the bridge', () => {
  const during = dump1.filter((f) => f.t > events.link_down && f.t < events.link_up_issued);
  assert.equal(during.length, 0, 'frames while vcan0 was down');
  const back = groups(dump1).filter((g) => g.t > events.link_up_issued);
  assert.ok(back.length >= 10, `${back.length} groups after vcan0 came up`);
  const resumed = back[0].t - events.link_up;
  console.log(`fixes on CAN again ${(resumed * 1000).toFixed(0)} ms after vcan0 up ` +
              '(reopen backoff 0.1 s doubling to 1 s)');
  assert.ok(resumed < RESUME_BOUND_S, `${resumed} s`);
});

test('vcan0 deleted and re-added: frames resume on the new interface', () => {
  const back = groups(dump2).filter((g) => g.t > events.link_add);
  assert.ok(back.length >= 10, `${back.length} groups after vcan0 was re-added`);
  const resumed = back[0].t - events.link_add;
  console.log(`fixes on the re-added vcan0 ${(resumed * 1000).toFixed(0)} ms after it was added`);
  assert.ok(resumed < RESUME_BOUND_S, `${resumed} s`);
  const st = status(dump2).filter((f) => f.phys.BridgeState === 0);
  assert.ok(st.length >= 5, 'no OK status frames on the re-added vcan0');
});
