// Independent check of irpos.dbc: the npm DBC parser `candied` (not ours) decodes the frames
// irpos-can-fixture wrote, and every signal must match what the C++ encoder was given, within
// half the signal's DBC factor. Run by ctest (can_dbc_candied); needs IRPOS_DBC, IRPOS_FRAMES,
// IRPOS_README.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import {test} from 'node:test';

import {Can, Dbc} from 'candied';

import {crc8} from './crc8.mjs';

const db = new Dbc().load(fs.readFileSync(process.env.IRPOS_DBC, 'utf8'));
const {frames} = JSON.parse(fs.readFileSync(process.env.IRPOS_FRAMES, 'utf8'));
const can = new Can();
can.database = db;

test('CRC-8/SAE-J1850 check value', () => {
  assert.equal(crc8([...Buffer.from('123456789')]), 0x4b);
});

test('the DBC has the five messages at the default base', () => {
  const ids = [...db.messages.values()].map((m) => m.id).sort();
  assert.deepEqual(ids, [0x300, 0x301, 0x302, 0x303, 0x304]);
});

test('fixture is not empty', () => assert.ok(frames.length >= 20));

// The LED-set frame (issue #16): one per fix, after its quality frame, every set id kind.
test('fixture has an LED-set frame per fix', () => {
  const sets = frames.filter((f) => f.id === 0x304);
  assert.equal(sets.length, frames.filter((f) => f.id === 0x302).length);
  assert.deepEqual([...new Set(sets.map((f) => f.expect.LedSet))].sort((a, b) => a - b),
                   [0, 3, 254, 255]);
});

for (const [n, f] of frames.entries()) {
  test(`frame ${n} (0x${f.id.toString(16)}) decodes to the encoder's input`, () => {
    const msg = can.decode(can.createFrame(f.id, f.data));
    assert.ok(msg, 'no message for this id in the DBC');
    const def = [...db.messages.values()].find((m) => m.id === f.id);
    for (const [name, want] of Object.entries(f.expect)) {
      const sig = msg.boundSignals.get(name);
      assert.ok(sig, `signal ${name} missing`);
      const spec = def.signals.get(name);
      const got = sig.rawValue * spec.factor + spec.offset;
      const tol = spec.factor / 2 + 1e-9;
      assert.ok(Math.abs(got - want) <= tol, `${name}: decoded ${got}, encoder given ${want}`);
    }
    const dataId = 0x1e00 + (f.id - 0x300);
    const crc = crc8([dataId & 0xff, dataId >> 8, ...f.data.slice(1)]);
    assert.equal(msg.boundSignals.values().next().value.rawValue, crc, 'E2E CRC of byte 0');
  });
}

// can_bridge/README.md's signal table must say what the DBC says, row for row.
test('README signal table matches the DBC', () => {
  const readme = fs.readFileSync(process.env.IRPOS_README, 'utf8').split('\n');
  const rows = readme.filter((l) => /^\| base\+\d \| \w+ \| \d/.test(l));
  const want = [];
  for (const m of db.messages.values()) {
    for (const s of m.signals.values()) {
      want.push(`| base+${m.id - 0x300} | ${s.name} | ${s.startBit} | ${s.length} | ` +
                `${s.signed ? 'yes' : 'no'} | ${s.factor} | ${s.unit || '-'} | ${s.min} .. ${s.max} |`);
    }
  }
  assert.deepEqual(rows, want);
});
