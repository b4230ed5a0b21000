// irpos-service --record-mcap read back by Foxglove's own MCAP library (@mcap/core, pinned in
// package.json): a simulator run stopped by SIGTERM (indexed reader: schemas, channels, counts
// against the service's own log, log times, the summary and index), a run killed with SIGKILL
// (streaming reader, up to the last complete chunk), and a full disk (/dev/full).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { open, readFile, stat, mkdtemp, writeFile, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { McapIndexedReader, McapStreamReader } from '@mcap/core';
import { startService, stopService } from './service.mjs';

const exe = process.env.IRPOS_SERVICE;
const xmlProfiles = process.env.IRPOS_XML_PROFILES;
assert.ok(exe, 'IRPOS_SERVICE must name the irpos-service binary');

// The channels the recording must have (the shared table, service/channels): topic -> schema
// name, schema encoding, message encoding.
const EXPECTED = {
  '/irpos/camera/image/compressed': ['sensor_msgs/msg/CompressedImage', 'ros2msg', 'cdr'],
  '/irpos/pose_cov': ['geometry_msgs/msg/PoseWithCovarianceStamped', 'ros2msg', 'cdr'],
  '/irpos/body_pose_cov': ['geometry_msgs/msg/PoseWithCovarianceStamped', 'ros2msg', 'cdr'],
  '/tf': ['tf2_msgs/msg/TFMessage', 'ros2msg', 'cdr'],
  '/irpos/fix_json': ['irpos.Fix', 'jsonschema', 'json'],
  '/irpos/status_json': ['irpos.Status', 'jsonschema', 'json'],
  '/irpos/site_map': ['foxglove.SceneUpdate', 'jsonschema', 'json'],
};

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// A file as @mcap/core's IReadable.
async function fileReadable(path) {
  const handle = await open(path, 'r');
  return {
    handle,
    size: async () => BigInt((await handle.stat()).size),
    read: async (offset, length) => {
      const buf = new Uint8Array(Number(length));
      await handle.read(buf, 0, buf.length, Number(offset));
      return buf;
    },
  };
}

// Every record a streaming read gives (the Chunk records and their contents), without the
// summary.
function streamRecords(bytes) {
  const reader = new McapStreamReader({ validateCrcs: true, includeChunks: true });
  reader.append(bytes);
  const records = [];
  for (let r; (r = reader.nextRecord()); ) records.push(r);
  return { records, leftover: reader.bytesRemaining() };
}

// JPEG size from its SOF marker.
function jpegSize(jpeg) {
  for (let i = 2; i + 9 < jpeg.length; ) {
    if (jpeg[i] !== 0xff) return null;
    const marker = jpeg[i + 1];
    const len = (jpeg[i + 2] << 8) | jpeg[i + 3];
    if (marker >= 0xc0 && marker <= 0xc2) {
      return { height: (jpeg[i + 5] << 8) | jpeg[i + 6], width: (jpeg[i + 7] << 8) | jpeg[i + 8] };
    }
    i += 2 + len;
  }
  return null;
}

// sensor_msgs/CompressedImage in CDR: its format and data (the last two fields).
function compressedImage(data) {
  const view = new DataView(data.buffer, data.byteOffset, data.byteLength);
  let at = 4 + 8;  // encapsulation, stamp
  const str = () => {
    at = 4 + Math.ceil((at - 4) / 4) * 4;
    const n = view.getUint32(at, true);
    const s = new TextDecoder().decode(data.subarray(at + 4, at + 4 + n - 1));
    at += 4 + n;
    return s;
  };
  const frameId = str();
  const format = str();
  at = 4 + Math.ceil((at - 4) / 4) * 4;
  const n = view.getUint32(at, true);
  assert.equal(at + 4 + n, data.length, 'the JPEG is the message\'s last field');
  return { frameId, format, jpeg: data.subarray(at + 4) };
}

// geometry_msgs/PoseWithCovarianceStamped in CDR: stamp and position.
function poseCov(data) {
  const view = new DataView(data.buffer, data.byteOffset, data.byteLength);
  const sec = view.getInt32(4, true);
  const nanosec = view.getUint32(8, true);
  const idLen = view.getUint32(12, true);
  const at = 4 + Math.ceil((8 + 4 + idLen) / 8) * 8;
  const d = (k) => view.getFloat64(at + 8 * k, true);
  return { stampNs: BigInt(sec) * 1000000000n + BigInt(nanosec), position: [d(0), d(1), d(2)] };
}

async function recordRun(dir, name, { seconds, kill }) {
  const file = join(dir, `${name}.mcap`);
  // A queue large enough that a loaded CI machine drops nothing (the counts are exact).
  const config = join(dir, `${name}.yaml`);
  await writeFile(config, 'record:\n  queue_frames: 600\n');
  const service = await startService({
    exe, xmlProfiles, source: 'sim:figure_eight', extraArgs: ['-c', config, '--record-mcap', file],
  });
  await sleep(seconds * 1000);
  let code;
  const killedAtNs = BigInt(Date.now()) * 1000000n;
  if (kill) {
    service.child.kill('SIGKILL');
    await new Promise((r) => service.child.once('exit', r));
  } else {
    code = await stopService(service, 10000);
  }
  return { file, log: service.log(), code, killedAtNs };
}

test('a simulator run recorded to MCAP reads back indexed, with every fix', async (t) => {
  const dir = await mkdtemp(join(tmpdir(), 'irpos-mcap-'));
  t.after(() => rm(dir, { recursive: true, force: true }));
  const { file, log, code } = await recordRun(dir, 'run', { seconds: 5, kill: false });
  assert.equal(code, 0, log);
  // The fixes the service published (every processed frame gives one), from its own log.
  const stopped = /stopped: (\d+) frames in, (\d+) out, (\d+) dropped/.exec(log);
  assert.ok(stopped, `no final line in:\n${log}`);
  const published = Number(stopped[2]);
  assert.ok(published > 60, `only ${published} fixes in 5 s`);
  const recorded = new RegExp(`recorder: (\\d+) frame\\(s\\) recorded to '${file}', (\\d+) dropped`).exec(log);
  assert.ok(recorded, `no recorder summary in:\n${log}`);
  assert.equal(Number(recorded[1]), published, 'the recorder recorded every published fix');
  assert.equal(Number(recorded[2]), 0);

  const readable = await fileReadable(file);
  t.after(() => readable.handle.close());
  const reader = await McapIndexedReader.Initialize({ readable });  // needs the summary

  // Schema and channel records: one channel per row of the table, each with its schema.
  const topics = new Map([...reader.channelsById.values()].map((c) => [c.topic, c]));
  assert.deepEqual([...topics.keys()].sort(), Object.keys(EXPECTED).sort());
  for (const [topic, [schemaName, schemaEncoding, messageEncoding]] of Object.entries(EXPECTED)) {
    const channel = topics.get(topic);
    const schema = reader.schemasById.get(channel.schemaId);
    assert.ok(schema, `${topic}: schema ${channel.schemaId} missing`);
    assert.equal(schema.name, schemaName, topic);
    assert.equal(schema.encoding, schemaEncoding, topic);
    assert.equal(channel.messageEncoding, messageEncoding, topic);
    assert.ok(schema.data.length > 20, `${topic}: empty schema text`);
    if (schemaEncoding === 'jsonschema') JSON.parse(new TextDecoder().decode(schema.data));
  }

  // The index: chunk indexes, each with message indexes, and statistics.
  assert.ok(reader.chunkIndexes.length >= 2, `${reader.chunkIndexes.length} chunk(s)`);
  for (const ci of reader.chunkIndexes) assert.ok(ci.messageIndexOffsets.size > 0);
  assert.ok(reader.statistics);
  assert.equal(reader.statistics.chunkCount, reader.chunkIndexes.length);

  const byTopic = {};
  let lastLog = -1n;
  let total = 0;
  for await (const m of reader.readMessages()) {
    const topic = reader.channelsById.get(m.channelId).topic;
    (byTopic[topic] ??= []).push(m);
    assert.ok(m.logTime >= lastLog, `log time ${m.logTime} after ${lastLog}`);
    lastLog = m.logTime;
    ++total;
  }
  assert.equal(BigInt(total), reader.statistics.messageCount);
  const counts = Object.fromEntries(Object.entries(byTopic).map(([k, v]) => [k, v.length]));
  t.diagnostic(`${published} fixes published; messages per channel: ${JSON.stringify(counts)}`);

  // Every published fix once on the fix channel and once as an image.
  // (publishTime: the capture stamp as a bigint; the JSON's stamp_ns is past a double's 2^53.)
  const fixes = byTopic['/irpos/fix_json'].map((m) => ({
    ...JSON.parse(new TextDecoder().decode(m.data)), publishTime: m.publishTime,
  }));
  assert.equal(fixes.length, published);
  assert.equal(byTopic['/irpos/camera/image/compressed'].length, published);
  // The pose channels: one message per valid fix, the pose of that fix.
  const valid = fixes.filter((f) => f.valid);
  assert.ok(valid.length > published / 2, `${valid.length} valid of ${published}`);
  assert.equal(byTopic['/irpos/pose_cov'].length, valid.length);
  assert.equal(byTopic['/irpos/body_pose_cov'].length, valid.length);
  assert.equal(byTopic['/tf'].length, valid.length);
  const validByStamp = new Map(valid.map((f) => [f.publishTime, f]));
  for (const m of byTopic['/irpos/pose_cov']) {
    const p = poseCov(m.data);
    const f = validByStamp.get(p.stampNs);
    assert.ok(f, `a pose at ${p.stampNs} without its valid fix`);
    for (let k = 0; k < 3; ++k) assert.ok(Math.abs(p.position[k] - f.position_m[k]) <= 1e-9);
  }
  // Sequences per channel 1, 2, ...
  for (const [topic, msgs] of Object.entries(byTopic)) {
    const seqs = msgs.map((m) => m.sequence).sort((a, b) => a - b);
    seqs.forEach((s, i) => assert.equal(s, i + 1, `${topic} sequence`));
  }
  // The frames: JPEGs of the camera's size.
  const image = compressedImage(byTopic['/irpos/camera/image/compressed'][0].data);
  assert.equal(image.format, 'jpeg');
  assert.deepEqual(jpegSize(image.jpeg), { width: 752, height: 480 });
  // Statuses at 1 Hz over ~5 s, and the site map once.
  assert.ok(byTopic['/irpos/status_json'].length >= 3, `${counts['/irpos/status_json']} statuses`);
  const lastStatus = JSON.parse(new TextDecoder().decode(byTopic['/irpos/status_json'].at(-1).data));
  assert.equal(lastStatus.type, 'status');
  assert.equal(lastStatus.recorder.active, true);
  assert.equal(byTopic['/irpos/site_map'].length, 1);
});

test('a recording killed with SIGKILL reads up to its last complete chunk', async (t) => {
  const dir = await mkdtemp(join(tmpdir(), 'irpos-mcap-kill-'));
  t.after(() => rm(dir, { recursive: true, force: true }));
  const { file, killedAtNs } = await recordRun(dir, 'killed', { seconds: 4.5, kill: true });
  const bytes = await readFile(file);
  // No summary: the indexed reader refuses it, a streaming reader reads it.
  const readable = await fileReadable(file);
  await assert.rejects(McapIndexedReader.Initialize({ readable }));
  await readable.handle.close();
  const { records } = streamRecords(bytes);
  assert.equal(records[0].type, 'Header');
  assert.ok(!records.some((r) => r.type === 'Footer' || r.type === 'DataEnd'));
  const channels = new Map(records.filter((r) => r.type === 'Channel').map((c) => [c.id, c.topic]));
  const messages = records.filter((r) => r.type === 'Message');
  // The count: every message the chunks' own message indexes list, no more, no fewer.
  const indexed = records.filter((r) => r.type === 'MessageIndex')
    .reduce((n, r) => n + r.records.length, 0);
  assert.equal(messages.length, indexed);
  const fixes = messages.filter((m) => channels.get(m.channelId) === '/irpos/fix_json');
  const images = messages.filter((m) => channels.get(m.channelId) === '/irpos/camera/image/compressed');
  t.diagnostic(`${(await stat(file)).size} bytes, ${messages.length} messages, ${fixes.length} fixes ` +
    `in ${records.filter((r) => r.type === 'MessageIndex').length} message indexes`);
  // Chunks close after 1 s of log time (not only at 4 MiB): what the kill lost is the open chunk,
  // about a second, plus what still waited in the queue.
  const chunks = records.filter((r) => r.type === 'Chunk');
  assert.ok(chunks.length >= 2, `${chunks.length} complete chunks`);
  for (const c of chunks) {
    assert.ok(c.messageEndTime - c.messageStartTime < 1000000000n,
      `a chunk spans ${c.messageEndTime - c.messageStartTime} ns`);
  }
  assert.ok(fixes.length >= 60, `${fixes.length} fixes`);
  const lostS = Number(killedAtNs - messages.at(-1).logTime) / 1e9;
  t.diagnostic(`the last complete chunk ends ${lostS.toFixed(2)} s before the kill`);
  assert.ok(lostS < 1.8, `${lostS} s lost`);
  fixes.forEach((m, i) => assert.equal(m.sequence, i + 1, 'fix sequence'));
  assert.ok(Math.abs(images.length - fixes.length) <= 1);  // a frame's messages may straddle a chunk
  let last = -1n;
  for (const m of messages) {
    assert.ok(m.logTime >= last);
    last = m.logTime;
  }
});

test('a full disk stops the MCAP recording with the reason; the service goes on', async (t) => {
  const service = await startService({
    exe, xmlProfiles, source: 'sim:figure_eight', extraArgs: ['--record-mcap', '/dev/full'],
  });
  let status;
  t.after(() => stopService(service));
  for (let i = 0; i < 50; ++i) {
    await sleep(200);
    status = await (await fetch(new URL('api/status', service.url))).json();
    if (status.recorder.failed && status.fps_out > 0) break;
  }
  assert.equal(status.recorder.failed, true, JSON.stringify(status));
  assert.equal(status.recorder.frames_written, 0);
  assert.ok(status.recorder.frames_unrecorded > 0);
  const before = status.fix_counts;
  await sleep(1500);
  const after = (await (await fetch(new URL('api/status', service.url))).json()).fix_counts;
  const sum = (c) => Object.values(c).reduce((a, b) => a + b, 0);
  assert.ok(sum(after) > sum(before) + 30, 'the service goes on publishing');
  assert.equal(await stopService(service), 0);
  assert.match(service.log(),
    /recording to '\/dev\/full' stopped: cannot write '\/dev\/full': No space left on device; the service goes on/);
});
