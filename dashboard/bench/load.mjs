#!/usr/bin/env node
// Dashboard load bench: irpos-service on the simulator, its pipeline frame rate without viewers,
// with 16 MJPEG viewers + 4 WebSocket clients + 1 MJPEG client reading one part a second (and
// --foxglove N Foxglove clients on /foxglove, each subscribed to every channel), and without
// viewers again, all in one run. Prints JSON (docs/benchmarks.md "Dashboard under load").
//   node --experimental-websocket dashboard/bench/load.mjs --service build/bin/irpos-service \
//     --xml-profiles service/dds/profiles/loopback.xml > load.json
// Over HTTPS/WSS: --tls-cert F --tls-key K (scripts/irpos-keystore create-tls-cert), with
// NODE_EXTRA_CA_CERTS=F so that Node trusts the certificate. --check: exit 1 unless every
// client was served without an error and the service exited 0 (the ctest dashboard_load_tls).
// Node built-ins only (Node 22 has WebSocket without the flag).
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { parseArgs } from 'node:util';
import { setTimeout as sleep } from 'node:timers/promises';
import { rssBytes, startService, stopService } from '../../tests/system/dashboard/service.mjs';
import { MjpegReader } from './mjpeg.mjs';

const { values: opt } = parseArgs({
  options: {
    service: { type: 'string' },
    'xml-profiles': { type: 'string' },
    source: { type: 'string', default: 'sim:figure_eight' },
    'load-s': { type: 'string', default: '60' },       // with viewers, seconds
    'baseline-s': { type: 'string', default: '20' },   // without, before and after, seconds
    mjpeg: { type: 'string', default: '16' },          // MJPEG viewers reading as fast as sent
    ws: { type: 'string', default: '4' },              // WebSocket clients
    slow: { type: 'string', default: '1' },            // MJPEG clients reading 1 part/s
    foxglove: { type: 'string', default: '0' },        // Foxglove clients, every channel
    fps: { type: 'string', default: '15' },            // ?fps= the viewers ask for
    'service-arg': { type: 'string', multiple: true, default: [] },  // passed on as they are
    'tls-cert': { type: 'string' },  // dashboard.tls_cert (HTTPS, WSS)
    'tls-key': { type: 'string' },   // dashboard.tls_key
    check: { type: 'boolean', default: false },
  },
});
if (!opt.service) {
  console.error('load.mjs: --service PATH (irpos-service) is required');
  process.exit(2);
}
if (typeof WebSocket === 'undefined') {
  console.error('load.mjs: no WebSocket in this Node; run it with node --experimental-websocket');
  process.exit(2);
}
const num = (name) => {
  const v = Number(opt[name]);
  if (!Number.isFinite(v) || v < 0) {
    console.error(`load.mjs: --${name} ${opt[name]} is not a non-negative number`);
    process.exit(2);
  }
  return v;
};
const log = (...a) => console.error('load:', ...a);

const median = (xs) => {
  if (!xs.length) return null;
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};
const round = (v, d = 2) => (v == null ? null : Number(v.toFixed(d)));
// Least-squares slope of ys over xs (per unit of x).
const slope = (xs, ys) => {
  const n = xs.length;
  if (n < 2) return null;
  const mx = xs.reduce((a, b) => a + b) / n;
  const my = ys.reduce((a, b) => a + b) / n;
  let sxy = 0;
  let sxx = 0;
  for (let i = 0; i < n; i++) {
    sxy += (xs[i] - mx) * (ys[i] - my);
    sxx += (xs[i] - mx) ** 2;
  }
  return sxy / sxx;
};

// CPU time the process has used (user + system), seconds (/proc/PID/stat, clock ticks of 100 Hz).
function cpuSeconds(pid) {
  const stat = readFileSync(`/proc/${pid}/stat`, 'utf8');
  const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
  return (Number(fields[11]) + Number(fields[12])) / 100;  // utime, stime (fields 14, 15)
}

// Samples /api/status and the service's RSS once a second into `samples` until stopped.
function sampler(service, phaseRef) {
  const samples = [];
  let running = true;
  const done = (async () => {
    while (running) {
      const t = performance.now() / 1000;
      try {
        const status = await (await fetch(new URL('api/status', service.url))).json();
        samples.push({ t, phase: phaseRef.phase, fps_out: status.fps_out, fps_in: status.fps_in,
          dropped: status.dropped, clients: status.clients, rss: rssBytes(service.child.pid),
          cpu_s: cpuSeconds(service.child.pid) });
      } catch (e) {
        samples.push({ t, phase: phaseRef.phase, error: String(e) });
      }
      await sleep(Math.max(0, 1000 - (performance.now() - t * 1000)));
    }
  })();
  return { samples, stop: async () => { running = false; await done; } };
}

// A viewer reading parts as fast as they come; counts them and their age on arrival.
function fastViewer(url, stats) {
  const reader = new MjpegReader(url);
  const done = (async () => {
    await reader.open();
    for (;;) {
      const part = await reader.next();
      stats.parts += 1;
      stats.bytes += part.bytes;
      stats.ages.push(Date.now() / 1000 - Number(part.headers['x-timestamp']));
    }
  })().catch((e) => { if (!stats.closing) stats.errors.push(String(e)); });
  return { close: () => { stats.closing = true; reader.close(); return done; } };
}

// A viewer that takes one part a second and lets the rest wait in the socket: the age of what
// it gets shows whether a slow client is served fresh frames or a backlog.
function slowViewer(url, stats) {
  const reader = new MjpegReader(url);
  const done = (async () => {
    await reader.open();
    while (!stats.closing) {
      const part = await reader.next();
      stats.parts += 1;
      stats.ages.push(Date.now() / 1000 - Number(part.headers['x-timestamp']));
      await sleep(1000);
    }
  })().catch((e) => { if (!stats.closing) stats.errors.push(String(e)); });
  return { close: () => { stats.closing = true; reader.close(); return done; } };
}

function wsClient(url, stats) {
  const socket = new WebSocket(url);
  socket.addEventListener('message', (event) => {
    const m = JSON.parse(event.data);
    stats[m.type] = (stats[m.type] ?? 0) + 1;
    if (m.type === 'fix') stats.ages.push(Date.now() - m.stamp_ns / 1e6);
  });
  socket.addEventListener('error', () => { if (!stats.closing) stats.errors.push('error'); });
  return { close: () => { stats.closing = true; socket.close(); } };
}

// A Foxglove client (foxglove.websocket.v1, written from the spec as the server is): subscribes
// to every advertised channel and counts the messages of each, with the age of the image frames.
function foxgloveClient(url, stats) {
  const socket = new WebSocket(url, ['foxglove.websocket.v1']);
  socket.binaryType = 'arraybuffer';
  const topics = new Map();  // subscription id -> topic
  socket.addEventListener('message', (event) => {
    if (typeof event.data === 'string') {
      const m = JSON.parse(event.data);
      if (m.op === 'advertise') {
        const subscriptions = m.channels.map((c, i) => ({ id: i, channelId: c.id }));
        m.channels.forEach((c, i) => topics.set(i, c.topic));
        socket.send(JSON.stringify({ op: 'subscribe', subscriptions }));
      } else if (m.op === 'status' && m.level >= 1) {
        stats.errors.push(`status: ${m.message}`);
      }
      return;
    }
    const view = new DataView(event.data);
    if (view.getUint8(0) !== 1) return;
    const topic = topics.get(view.getUint32(1, true));
    stats.messages[topic] = (stats.messages[topic] ?? 0) + 1;
    if (topic === '/irpos/camera/image/compressed') {
      stats.image_ages.push(Date.now() - Number(view.getBigUint64(5, true) / 1000000n));
      stats.image_bytes += event.data.byteLength;
    }
  });
  socket.addEventListener('error', () => { if (!stats.closing) stats.errors.push('error'); });
  return { close: () => { stats.closing = true; socket.close(); } };
}

const summaryOf = (samples, phase) => {
  const s = samples.filter((x) => x.phase === phase && x.fps_out != null);
  // The service's CPU use in the phase: CPU seconds over wall seconds, first to last sample.
  const cpu = s.length > 1 ? (s.at(-1).cpu_s - s[0].cpu_s) / (s.at(-1).t - s[0].t) : null;
  return { samples: s.length, fps_out_median: round(median(s.map((x) => x.fps_out))),
    fps_in_median: round(median(s.map((x) => x.fps_in))), cpu_pct: round(cpu * 100, 1) };
};

async function main() {
  const loadS = num('load-s');
  const baselineS = num('baseline-s');
  const viewerUrl = (service) => new URL(`stream.mjpg?fps=${num('fps')}`, service.url).href;
  // More clients than the default connection limit (16): a config file raises it.
  const configDir = mkdtempSync(path.join(tmpdir(), 'irpos-load-'));
  const config = path.join(configDir, 'irpos.yaml');
  const connections = num('mjpeg') + num('ws') + num('slow') + num('foxglove') + 8;
  const tls = opt['tls-cert'] ? `  tls_cert: ${opt['tls-cert']}\n  tls_key: ${opt['tls-key']}\n` : '';
  writeFileSync(config, `dashboard:\n  max_clients: ${connections}\n${tls}`);
  const service = await startService({ exe: opt.service, xmlProfiles: opt['xml-profiles'],
    source: opt.source, extraArgs: ['--config', config, ...opt['service-arg']] });
  rmSync(configDir, { recursive: true });
  log(`service at ${service.url}, pid ${service.child.pid}`);
  const phase = { phase: 'warmup' };
  const sampling = sampler(service, phase);
  await sleep(5000);

  phase.phase = 'before';
  log(`${baselineS} s without viewers`);
  await sleep(baselineS * 1000);

  phase.phase = 'load';
  log(`${loadS} s with ${opt.mjpeg} MJPEG viewers, ${opt.ws} WebSocket clients, ${opt.slow} slow ` +
    `reader, ${opt.foxglove} Foxglove clients`);
  const fast = Array.from({ length: num('mjpeg') }, () => ({ parts: 0, bytes: 0, ages: [], errors: [] }));
  const slow = Array.from({ length: num('slow') }, () => ({ parts: 0, ages: [], errors: [] }));
  const ws = Array.from({ length: num('ws') }, () => ({ ages: [], errors: [] }));
  const fox = Array.from({ length: num('foxglove') },
    () => ({ messages: {}, image_ages: [], image_bytes: 0, errors: [] }));
  const wsUrl = new URL('ws', service.url.replace(/^http/, 'ws')).href;
  const foxUrl = new URL('foxglove', service.url.replace(/^http/, 'ws')).href;
  const clients = [
    ...fast.map((s) => fastViewer(viewerUrl(service), s)),
    ...slow.map((s) => slowViewer(viewerUrl(service), s)),
    ...ws.map((s) => wsClient(wsUrl, s)),
    ...fox.map((s) => foxgloveClient(foxUrl, s)),
  ];
  const loadStart = performance.now() / 1000;
  await sleep(loadS * 1000);
  const loadElapsed = performance.now() / 1000 - loadStart;
  await Promise.all(clients.map((c) => c.close()));

  phase.phase = 'after';
  log(`${baselineS} s without viewers`);
  await sleep(baselineS * 1000);
  await sampling.stop();
  const exitCode = await stopService(service);

  const samples = sampling.samples;
  const before = summaryOf(samples, 'before');
  const after = summaryOf(samples, 'after');
  const load = summaryOf(samples, 'load');
  const baseline = median(samples.filter((x) => (x.phase === 'before' || x.phase === 'after') &&
    x.fps_out != null).map((x) => x.fps_out));
  const rssLoad = samples.filter((x) => x.phase === 'load' && x.rss != null);
  const secondHalf = rssLoad.slice(Math.floor(rssLoad.length / 2));
  const mb = (b) => round(b / 1048576, 1);
  const result = {
    bench: 'dashboard_load',
    source: opt.source,
    viewer_fps: num('fps'),
    clients: { mjpeg: fast.length, ws: ws.length, slow: slow.length, foxglove: fox.length },
    seconds: { baseline_each: baselineS, load: round(loadElapsed, 1) },
    pipeline_fps_out: {
      before, load, after,
      baseline_median: round(baseline),
      drop_pct: baseline ? round((100 * (baseline - load.fps_out_median)) / baseline, 2) : null,
    },
    // What the clients cost the whole service (pipeline, encoder, sessions), CPU % of one core.
    service_cpu_pct: { before: before.cpu_pct, load: load.cpu_pct, after: after.cpu_pct },
    rss_mb: {
      before_load: mb(samples.filter((x) => x.phase === 'before' && x.rss).at(-1)?.rss),
      load_first: mb(rssLoad[0]?.rss),
      load_last: mb(rssLoad.at(-1)?.rss),
      load_max: mb(Math.max(...rssLoad.map((x) => x.rss))),
      load_slope_mb_per_min: round((slope(rssLoad.map((x) => x.t), rssLoad.map((x) => x.rss)) ?? 0)
        * 60 / 1048576, 2),
      // The second half alone: after the allocator has warmed up, flat means no leak.
      load_second_half_slope_mb_per_min: round((slope(secondHalf.map((x) => x.t),
        secondHalf.map((x) => x.rss)) ?? 0) * 60 / 1048576, 2),
      load_every_10s: rssLoad.filter((_, i) => i % 10 === 0).map((x) => mb(x.rss)),
      after_last: mb(samples.filter((x) => x.phase === 'after' && x.rss).at(-1)?.rss),
    },
    mjpeg_viewers: {
      parts_per_s_median: round(median(fast.map((s) => s.parts / loadElapsed))),
      parts_per_s_min: round(Math.min(...fast.map((s) => s.parts / loadElapsed))),
      kbytes_per_part_median: round(median(fast.map((s) => s.bytes / s.parts / 1000)), 1),
      age_ms_median: round(median(fast.flatMap((s) => s.ages)) * 1000, 1),
      age_ms_max: round(Math.max(...fast.flatMap((s) => s.ages)) * 1000, 1),
      errors: fast.flatMap((s) => s.errors),
    },
    slow_reader: slow.map((s) => ({
      parts: s.parts,
      age_ms_median: round(median(s.ages) * 1000, 1),
      age_ms_max: round(Math.max(...s.ages) * 1000, 1),
      age_ms_last: round(s.ages.at(-1) * 1000, 1),
      errors: s.errors,
    })),
    ws_clients: {
      fix_per_s_median: round(median(ws.map((s) => (s.fix ?? 0) / loadElapsed))),
      status_messages_median: median(ws.map((s) => s.status ?? 0)),
      fix_age_ms_median: round(median(ws.flatMap((s) => s.ages)), 1),
      errors: ws.flatMap((s) => s.errors),
    },
    foxglove_clients: {
      // Per topic: the median over clients of its messages per second.
      messages_per_s_median: Object.fromEntries([...new Set(fox.flatMap((s) =>
        Object.keys(s.messages)))].sort().map((t) =>
        [t, round(median(fox.map((s) => (s.messages[t] ?? 0) / loadElapsed)))])),
      image_kbytes_median: round(median(fox.map((s) =>
        s.image_bytes / (s.messages['/irpos/camera/image/compressed'] || 1) / 1000)), 1),
      image_age_ms_median: round(median(fox.flatMap((s) => s.image_ages)), 1),
      image_age_ms_max: fox.length ? Math.max(...fox.flatMap((s) => s.image_ages)) : null,
      errors: fox.flatMap((s) => s.errors),
    },
    clients_seen_by_service_max: samples.filter((x) => x.clients).reduce((m, x) => ({
      mjpeg: Math.max(m.mjpeg, x.clients.mjpeg), ws: Math.max(m.ws, x.clients.ws),
      foxglove: Math.max(m.foxglove, x.clients.foxglove ?? 0) }),
    { mjpeg: 0, ws: 0, foxglove: 0 }),
    status_errors: samples.filter((x) => x.error).map((x) => `${x.phase}: ${x.error}`),
    service_exit_code: exitCode,
  };
  result.scheme = new URL(service.url).protocol.replace(':', '');
  console.log(JSON.stringify(result, null, 2));
  if (opt.check) {
    const problems = [];
    if (opt['tls-cert'] && result.scheme !== 'https') problems.push(`served ${result.scheme}, not https`);
    if (num('mjpeg') > 0 && !(result.mjpeg_viewers.parts_per_s_min > 0)) {
      problems.push('an MJPEG viewer got no part');
    }
    if (num('ws') > 0 && !(result.ws_clients.fix_per_s_median > 0)) {
      problems.push('the WebSocket clients got no fix');
    }
    if (num('foxglove') > 0 &&
        !(result.foxglove_clients.messages_per_s_median['/irpos/pose_cov'] > 0)) {
      problems.push('the Foxglove clients got no pose');
    }
    for (const [what, errors] of [['mjpeg', result.mjpeg_viewers.errors],
      ['slow', result.slow_reader.flatMap((s) => s.errors)], ['ws', result.ws_clients.errors],
      ['foxglove', result.foxglove_clients.errors],
      ['status', result.status_errors]]) {
      if (errors.length) problems.push(`${what} errors: ${errors.join('; ')}`);
    }
    if (exitCode !== 0) problems.push(`irpos-service exited ${exitCode}`);
    if (problems.length) {
      console.error(`load.mjs --check failed:\n  ${problems.join('\n  ')}`);
      process.exit(1);
    }
  }
}

main().catch((e) => {
  console.error(`load.mjs: ${e.stack ?? e}`);
  process.exit(1);
});
