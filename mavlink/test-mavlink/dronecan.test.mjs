// The ODOMETRY stream as irpos-mavlink's DroneCAN transport puts it on the CAN bus
// (tools/mavlink_fixture.cpp: dronecan.json), reassembled by a DroneCAN decoder written here from
// the specification (nothing shared with the C++ encoder), then the MAVLink inside decoded by
// node-mavlink: the same frames as over UDP or serial.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { decodeAll, sequenceGaps } from './decode.mjs';

const dir = process.env.IRPOS_FIXTURE_DIR;
const frames = JSON.parse(readFileSync(join(dir, 'dronecan.json'), 'utf8'));
const cases = JSON.parse(readFileSync(join(dir, 'cases.json'), 'utf8'));

const TARGETTED_ID = 3001;
const TARGETTED_SIGNATURE = 0xb138e7ea72a2a2e9n;

// CRC-16-CCITT-FALSE over the signature (8 bytes little-endian), then the payload.
function crc16(bytes, crc = 0xffff) {
  for (const b of bytes) {
    crc ^= b << 8;
    for (let i = 0; i < 8; i++) crc = crc & 0x8000 ? ((crc << 1) ^ 0x1021) & 0xffff : (crc << 1) & 0xffff;
  }
  return crc;
}
const signatureBytes = [...Array(8)].map((_, i) => Number((TARGETTED_SIGNATURE >> BigInt(8 * i)) & 0xffn));

// Frames -> transfers, per the spec: tail byte = start(7) end(6) toggle(5) transfer id(4..0).
function reassemble(list) {
  const transfers = [];
  let current = null;
  for (const { id, data } of list) {
    assert.ok(id < 2 ** 29, 'a 29-bit identifier');
    const typeId = (id >> 8) & 0xffff;
    assert.equal(typeId, TARGETTED_ID);
    assert.equal((id >> 7) & 1, 0, 'a message broadcast');
    const tail = data[data.length - 1];
    const start = (tail >> 7) & 1, end = (tail >> 6) & 1, toggle = (tail >> 5) & 1;
    const tid = tail & 0x1f;
    if (start) {
      assert.equal(current, null, 'a transfer started inside another');
      assert.equal(toggle, 0, 'the first frame has toggle 0');
      current = { tid, toggle: 0, source: id & 0x7f, priority: id >>> 24, bytes: [] };
    } else {
      assert.ok(current, 'a frame without a start');
      assert.equal(tid, current.tid, 'transfer id constant within a transfer');
      assert.equal(toggle, current.toggle ^ 1, 'toggle alternates');
      current.toggle = toggle;
    }
    if (!end) assert.equal(data.length, 8, 'every frame but the last is full');
    current.bytes.push(...data.slice(0, -1));
    if (end) {
      let payload = current.bytes;
      if (!start) {
        const wire = payload[0] | (payload[1] << 8);
        payload = payload.slice(2);
        assert.equal(crc16(payload, crc16(signatureBytes)), wire, 'transfer CRC');
      }
      transfers.push({ ...current, payload });
      current = null;
    }
  }
  assert.equal(current, null, 'the last transfer ended');
  return transfers;
}

// uavcan.tunnel.Targetted: protocol u8, target_node u7, serial_id i5, options u4, baudrate u24,
// then the buffer (tail array). The first three bytes hold 8+7+5+4 bits, most significant first.
function targetted(p) {
  const head = (p[0] << 16) | (p[1] << 8) | p[2];
  const serial = (head >> 4) & 0x1f;
  return {
    protocol: head >>> 16,
    targetNode: (head >> 9) & 0x7f,
    serialId: serial & 0x10 ? serial - 32 : serial,
    options: head & 0x0f,
    baudrate: p[3] | (p[4] << 8) | (p[5] << 16),
    buffer: p.slice(6),
  };
}

test('DroneCAN tunnel: frames reassembled from the spec, MAVLink inside decoded by node-mavlink', async () => {
  const transfers = reassemble(frames);
  assert.ok(transfers.length > 10);
  const bytes = [];
  transfers.forEach((t, i) => {
    assert.equal(t.source, 100, 'our node id');
    assert.equal(t.priority, 16);
    assert.equal(t.tid, i % 32, 'transfer ids count up mod 32');
    const m = targetted(t.payload);
    assert.equal(m.protocol, 1, 'uavcan.tunnel.Protocol MAVLINK2');
    assert.equal(m.targetNode, 10, 'to the flight controller');
    assert.equal(m.serialId, 0);
    assert.ok(m.buffer.length >= 1 && m.buffer.length <= 120);
    bytes.push(...m.buffer);
  });
  const { packets, crcErrors } = await decodeAll(Buffer.from(bytes));
  assert.equal(crcErrors, 0);
  assert.deepEqual(sequenceGaps(packets), []);
  const odo = packets.filter((p) => p.name === 'ODOMETRY');
  assert.equal(odo.length, cases.odometry.positions.length);
  odo.forEach((p, i) => assert.equal(p.data.timeUsec, BigInt(cases.odometry.positions[i].time_usec)));
});
