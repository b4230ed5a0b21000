// irpos-service on the simulator, read by npm @foxglove/ws-protocol's FoxgloveClient (the
// protocol library Foxglove's own app uses) over Node's WebSocket: the channels are advertised,
// the image is a JPEG of the camera's size (decoded by jpeg-js), the camera pose decodes (with
// the advertised ros2msg schema, by @foxglove/rosmsg + @foxglove/rosmsg2-serialization, as
// Foxglove decodes CDR) to the fix the dashboard's /ws publishes within 1e-9, and after
// unsubscribing nothing more comes. With a token, as /ws: refused without it, served with
// ?token=. Env: IRPOS_SERVICE, IRPOS_XML_PROFILES (ctest sets them).
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { setTimeout as sleep } from 'node:timers/promises';
import { parse as parseMsg } from '@foxglove/rosmsg';
import { MessageReader } from '@foxglove/rosmsg2-serialization';
import wsProtocol from '@foxglove/ws-protocol';
import jpeg from 'jpeg-js';
import { startService, stopService } from './service.mjs';

// A CommonJS package: its named exports come through the default import.
const { FoxgloveClient } = wsProtocol;

const TOKEN = 'foxglove-test-token';

function env(name) {
  const v = process.env[name];
  if (!v) throw new Error(`${name} is not set (ctest sets it)`);
  return v;
}

// Resolves with `value()` once it is not undefined, polling; rejects after `ms`.
async function until(what, value, ms = 15000) {
  const end = Date.now() + ms;
  for (;;) {
    const v = value();
    if (v !== undefined) return v;
    if (Date.now() > end) throw new Error(`timed out waiting for ${what}`);
    await sleep(20);
  }
}

function stampNs(stamp) {
  return BigInt(stamp.sec) * 1_000_000_000n + BigInt(stamp.nanosec);
}

test('a Foxglove client lists, subscribes, decodes and unsubscribes', async (t) => {
  const service = await startService({ exe: env('IRPOS_SERVICE'),
    xmlProfiles: process.env.IRPOS_XML_PROFILES, extraArgs: ['--dashboard-token', TOKEN] });
  t.after(() => stopService(service));
  const base = `ws://127.0.0.1:${service.port}`;

  // The token rule of /ws: without it the upgrade is refused.
  const refused = new WebSocket(`${base}/foxglove`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const refusal = await new Promise((resolve) => {
    refused.onopen = () => resolve('open');
    refused.onerror = () => resolve('error');
  });
  assert.equal(refusal, 'error', 'the endpoint opened without the token');

  // The published fixes, as the dashboard's /ws sends them (stamp -> fix).
  const fixes = [];
  const plain = new WebSocket(`${base}/ws?token=${TOKEN}`);
  plain.onmessage = (e) => {
    const m = JSON.parse(e.data);
    if (m.type === 'fix' && m.valid) fixes.push(m);
  };
  t.after(() => plain.close());

  const ws = new WebSocket(`${base}/foxglove?token=${TOKEN}`,
    [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  t.after(() => client.close());
  let serverInfo;
  const channels = [];
  const statuses = [];
  const received = [];  // every MessageData, in order
  client.on('serverInfo', (i) => { serverInfo = i; });
  client.on('advertise', (list) => channels.push(...list));
  client.on('status', (s) => statuses.push(s));
  client.on('message', (m) => received.push({ ...m, at: Date.now() }));

  await until('serverInfo', () => serverInfo);
  assert.match(serverInfo.name, /^irpos /);
  assert.equal(ws.protocol, 'foxglove.websocket.v1');
  await until('advertise', () => (channels.length > 0 ? channels : undefined));
  const byTopic = new Map(channels.map((c) => [c.topic, c]));
  for (const topic of ['/irpos/camera/image/compressed', '/irpos/pose_cov', '/irpos/body_pose_cov',
    '/tf', '/irpos/fix_json', '/irpos/status_json', '/irpos/site_map']) {
    assert.ok(byTopic.has(topic), `${topic} not advertised: ${[...byTopic.keys()]}`);
  }
  const image = byTopic.get('/irpos/camera/image/compressed');
  const pose = byTopic.get('/irpos/pose_cov');
  for (const c of [image, pose]) {
    assert.equal(c.encoding, 'cdr');
    assert.equal(c.schemaEncoding, 'ros2msg');
  }
  assert.equal(image.schemaName, 'sensor_msgs/msg/CompressedImage');
  assert.equal(pose.schemaName, 'geometry_msgs/msg/PoseWithCovarianceStamped');
  // Decoders from the advertised schemas, as Foxglove makes them.
  const readerOf = (c) => new MessageReader(parseMsg(c.schema, { ros2: true }));
  const imageReader = readerOf(image);
  const poseReader = readerOf(pose);

  const imageSub = client.subscribe(image.id);
  const poseSub = client.subscribe(pose.id);

  // The image: a JPEG of the camera's size.
  const imageMsg = await until('an image', () => received.find((m) => m.subscriptionId === imageSub));
  const compressed = imageReader.readMessage(imageMsg.data);
  assert.equal(compressed.format, 'jpeg');
  assert.equal(compressed.header.frame_id, 'irpos_camera');
  assert.equal(stampNs(compressed.header.stamp), imageMsg.timestamp);
  const decoded = jpeg.decode(compressed.data, { useTArray: true });
  assert.equal(decoded.width, 752);
  assert.equal(decoded.height, 480);
  assert.equal(decoded.data.length, 752 * 480 * 4);

  // The poses: each equal (1e-9) to the /ws fix of the same capture stamp. /ws's stamp_ns is a
  // JSON number (a double: ~256 ns apart at today's epoch), so the nearest fix is taken; fixes
  // are 16 ms apart.
  await until('20 poses with their /ws fixes', () => {
    const poses = received.filter((m) => m.subscriptionId === poseSub);
    return poses.length >= 20 && fixes.length >= 20 ? true : undefined;
  });
  await sleep(200);  // the /ws fixes of the last poses
  let matched = 0;
  for (const m of received.filter((x) => x.subscriptionId === poseSub)) {
    const msg = poseReader.readMessage(m.data);
    const stamp = stampNs(msg.header.stamp);
    assert.equal(stamp, m.timestamp, 'data frame timestamp is not the header stamp');
    assert.equal(msg.header.frame_id, 'irpos_tripod');
    const fix = fixes.find((f) => Math.abs(f.stamp_ns - Number(stamp)) < 1000);
    if (!fix) continue;  // /ws skipped it (latest-wins) or it came before /ws connected
    const p = msg.pose.pose.position;
    const q = msg.pose.pose.orientation;
    const [w, x, y, z] = fix.orientation_q;
    const worst = Math.max(...[p.x - fix.position_m[0], p.y - fix.position_m[1],
      p.z - fix.position_m[2], q.w - w, q.x - x, q.y - y, q.z - z].map(Math.abs));
    assert.ok(worst <= 1e-9, `pose ${JSON.stringify(msg.pose.pose)} vs fix ${JSON.stringify(fix)}`);
    assert.equal(msg.pose.covariance.length, 36);
    ++matched;
  }
  assert.ok(matched >= 10, `only ${matched} poses matched a /ws fix`);

  // Unsubscribed: what was on its way may still come, then nothing.
  client.unsubscribe(imageSub);
  client.unsubscribe(poseSub);
  await sleep(500);
  const after = received.length;
  await sleep(1500);
  assert.equal(received.length, after, `${received.length - after} messages after unsubscribing`);
  assert.deepEqual(statuses.filter((s) => s.level >= 1), [], 'the server warned');
});

test('the sdk subprotocol name of newer clients is accepted too', async (t) => {
  const service = await startService({ exe: env('IRPOS_SERVICE'),
    xmlProfiles: process.env.IRPOS_XML_PROFILES });
  t.after(() => stopService(service));
  const ws = new WebSocket(`ws://127.0.0.1:${service.port}/foxglove`,
    ['foxglove.sdk.v1', 'foxglove.websocket.v1']);
  const client = new FoxgloveClient({ ws });
  t.after(() => client.close());
  const advertised = [];
  client.on('advertise', (list) => advertised.push(...list));
  await until('advertise', () => (advertised.length > 0 ? true : undefined));
  // This server is written to v1: offered both, it answers v1.
  assert.equal(ws.protocol, 'foxglove.websocket.v1');
});
