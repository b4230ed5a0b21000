#!/usr/bin/env node
// Dashboard soak: irpos-service on the simulator with 16 viewers joining and leaving (MJPEG
// streams, WebSocket clients, page loads) and one WebSocket reader on a slow link (8 kB/s), for
// --duration-s (default one hour). Every --sample-s (10 s) it samples the service's RSS, open
// descriptors, threads, fix rate (irpos_frames_processed_total from /metrics), dropped frames
// and the slow reader's fix age, into --csv FILE; prints a JSON summary; with --check exits 1
// when growth after the warm-up is beyond the bounds (docs/benchmarks.md "Dashboard soak").
//   node dashboard/bench/soak.mjs --service build/bin/irpos-service \
//     --xml-profiles service/dds/profiles/loopback.xml --csv soak.csv --check > soak.json
// Node built-ins only (the WebSocket clients are a few lines over node:net).
import { createHash, randomBytes } from 'node:crypto';
import { mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import net from 'node:net';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { setTimeout as sleep } from 'node:timers/promises';
import { parseArgs } from 'node:util';
import { rssBytes, startService, stopService } from '../../tests/system/dashboard/service.mjs';
import { MjpegReader } from './mjpeg.mjs';

const { values: opt } = parseArgs({
  options: {
    service: { type: 'string' },
    'xml-profiles': { type: 'string' },
    source: { type: 'string', default: 'sim:figure_eight' },
    'duration-s': { type: 'string', default: '3600' },
    'sample-s': { type: 'string', default: '10' },
    'warmup-s': { type: 'string', default: '60' },   // samples before this are the baseline's
    viewers: { type: 'string', default: '16' },
    'stay-s': { type: 'string', default: '20' },     // a viewer stays 0.25..1 x this, then leaves
    'slow-bytes-per-s': { type: 'string', default: '8000' },
    csv: { type: 'string' },
    // The DDS domain of the service (default: from the pid); a CAN bridge beside it
    // (tests/system/can_uml/soak.sh) must use the same one.
    'domain-id': { type: 'string' },
    'service-log': { type: 'string' },               // the service's whole log, written at the end
    'start-timeout-s': { type: 'string', default: '15' },  // until the service listens
    check: { type: 'boolean', default: false },
    // Bounds of --check (why: docs/benchmarks.md).
    'max-rss-growth-mb': { type: 'string', default: '16' },
    'max-fd-growth': { type: 'string', default: '8' },
    'max-thread-growth': { type: 'string', default: '2' },
    'min-fix-rate': { type: 'string', default: '54' },
    'max-slow-age-s': { type: 'string', default: '3' },
  },
});
const fail = (m) => { console.error(`soak.mjs: ${m}`); process.exit(2); };
if (!opt.service) fail('--service PATH (irpos-service) is required');
const num = (name) => {
  const v = Number(opt[name]);
  if (!Number.isFinite(v) || v < 0) fail(`--${name} ${opt[name]} is not a non-negative number`);
  return v;
};
const log = (...a) => console.error('soak:', ...a);

// A WebSocket client over node:net: the opening handshake, then unmasked server frames. With
// `bytesPerS` it reads no faster than that (pausing the socket), as over a slow link.
function wsClient(url, onText, bytesPerS = 0) {
  const u = new URL(url);
  const socket = net.connect(Number(u.port), u.hostname);
  const key = randomBytes(16).toString('base64');
  let raw = Buffer.alloc(0);
  let open = false;
  let budget = bytesPerS / 10;
  let timer = null;
  if (bytesPerS > 0) {
    timer = setInterval(() => { budget = bytesPerS / 10; socket.resume(); }, 100);
  }
  socket.on('connect', () => socket.write(`GET ${u.pathname} HTTP/1.1\r\nHost: ${u.host}\r\n` +
    'Upgrade: websocket\r\nConnection: Upgrade\r\n' +
    `Sec-WebSocket-Key: ${key}\r\nSec-WebSocket-Version: 13\r\n\r\n`));
  socket.on('data', (chunk) => {
    raw = Buffer.concat([raw, chunk]);
    if (bytesPerS > 0) {
      budget -= chunk.length;
      if (budget <= 0) socket.pause();
    }
    if (!open) {
      const end = raw.indexOf('\r\n\r\n');
      if (end < 0) return;
      const head = raw.subarray(0, end).toString();
      const accept = createHash('sha1').update(key + '258EAFA5-E914-47DA-95CA-C5AB0DC85B11')
        .digest('base64');
      if (!head.startsWith('HTTP/1.1 101') || !head.includes(accept)) {
        socket.destroy(new Error(`no WebSocket upgrade: ${head.split('\r\n')[0]}`));
        return;
      }
      open = true;
      raw = raw.subarray(end + 4);
    }
    for (;;) {
      if (raw.length < 2) return;
      let len = raw[1] & 0x7f;
      let at = 2;
      if (len === 126) { if (raw.length < 4) return; len = raw.readUInt16BE(2); at = 4; }
      else if (len === 127) { if (raw.length < 10) return; len = Number(raw.readBigUInt64BE(2)); at = 10; }
      if (raw.length < at + len) return;
      const opcode = raw[0] & 0x0f;
      const payload = raw.subarray(at, at + len);
      raw = raw.subarray(at + len);
      if (opcode === 1) onText(payload.toString());
      if (opcode === 9) socket.write(Buffer.from([0x8a, 0x80, 0, 0, 0, 0]));  // pong, masked
    }
  });
  const closed = new Promise((resolve) => socket.on('close', resolve));
  socket.on('error', () => {});
  return { close: () => { clearInterval(timer); socket.destroy(); return closed; }, closed };
}

// One viewer: joins as an MJPEG stream, a WebSocket client or a page load, stays a while,
// leaves, comes back; until stopped. Counts what it got and the errors.
async function viewer(i, service, stats, running) {
  const wsUrl = new URL('ws', service.url.replace(/^http/, 'ws')).href;
  const stay = () => num('stay-s') * 1000 * (0.25 + 0.75 * Math.random());
  while (running.value) {
    const kind = ['mjpeg', 'ws', 'page'][(i + stats.joins) % 3];
    stats.joins += 1;
    try {
      if (kind === 'mjpeg') {
        const reader = new MjpegReader(new URL('stream.mjpg?fps=15', service.url).href);
        await reader.open();
        const until = Date.now() + stay();
        while (running.value && Date.now() < until) { await reader.next(); stats.parts += 1; }
        reader.close();
      } else if (kind === 'ws') {
        const c = wsClient(wsUrl, (text) => { if (text.includes('"type":"fix"')) stats.fixes += 1; });
        let left = false;
        const closedEarly = c.closed.then(() => { if (!left) throw new Error('ws closed'); });
        await Promise.race([sleep(stay()), closedEarly]);
        left = true;
        await c.close();
      } else {
        for (const p of ['', 'app.js', 'api/status', 'metrics']) {
          const res = await fetch(new URL(p, service.url));
          await res.arrayBuffer();
          if (!res.ok) throw new Error(`GET /${p}: ${res.status}`);
          stats.pages += 1;
        }
        await sleep(stay() / 4);
      }
    } catch (e) {
      if (running.value) stats.errors.push(`${kind}: ${e.message ?? e}`);
    }
    await sleep(Math.random() * 2000);
  }
}

// The sampler's GET, tried again (5 times, 0.5 s apart) when the connection fails: fetch reuses
// a kept-alive connection that the server may be closing at that moment (its idle timeout), and
// an emulated kernel (the CAN soak in user-mode-linux) widens that window. Retries are counted.
async function sampleFetch(url, retries) {
  for (let attempt = 0; ; ++attempt) {
    try {
      return await fetch(url);
    } catch (e) {
      if (attempt === 4) throw e;
      retries.count += 1;
      await sleep(500);
    }
  }
}

const descriptors = (pid) => readdirSync(`/proc/${pid}/fd`).length;
const threads = (pid) => Number(/Threads:\s+(\d+)/.exec(readFileSync(`/proc/${pid}/status`, 'utf8'))[1]);
const metricOf = (text, name) => {
  const m = new RegExp(`^${name} (\\S+)$`, 'm').exec(text);
  return m ? Number(m[1]) : null;
};

async function main() {
  const durationS = num('duration-s');
  const sampleS = num('sample-s');
  const configDir = mkdtempSync(path.join(tmpdir(), 'irpos-soak-'));
  const config = path.join(configDir, 'irpos.yaml');
  writeFileSync(config, `dashboard:\n  max_clients: ${num('viewers') + 8}\n`);
  const service = await startService({ exe: opt.service, xmlProfiles: opt['xml-profiles'],
    source: opt.source, domain: opt['domain-id'] === undefined ? undefined : num('domain-id'),
    extraArgs: ['--config', config], startTimeoutMs: num('start-timeout-s') * 1000 });
  rmSync(configDir, { recursive: true });
  const pid = service.child.pid;
  log(`service at ${service.url}, pid ${pid}; ${durationS} s, sampling every ${sampleS} s`);

  const running = { value: true };
  const stats = Array.from({ length: num('viewers') }, () =>
    ({ joins: 0, parts: 0, fixes: 0, pages: 0, errors: [] }));
  const viewers = stats.map((s, i) => viewer(i, service, s, running));
  const slow = { fixes: 0, ages: [] };
  const slowClient = wsClient(new URL('ws', service.url.replace(/^http/, 'ws')).href, (text) => {
    const m = JSON.parse(text);
    if (m.type !== 'fix') return;
    slow.fixes += 1;
    slow.ages.push(Date.now() / 1000 - m.stamp_ns / 1e9);
  }, num('slow-bytes-per-s'));

  const samples = [];
  const samplerRetries = { count: 0 };
  const start = performance.now() / 1000;
  let last = null;
  while (performance.now() / 1000 - start < durationS) {
    await sleep(sampleS * 1000);
    const t = performance.now() / 1000 - start;
    const metrics = await (await sampleFetch(new URL('metrics', service.url), samplerRetries)).text();
    const processed = metricOf(metrics, 'irpos_frames_processed_total');
    const dropped = metricOf(metrics, 'irpos_frames_dropped_total');
    // The CAN bridge's counters as the service sees them (irpos/can_status), when one runs.
    const can = (await (await sampleFetch(new URL('api/status', service.url), samplerRetries)).json()).can;
    const ages = slow.ages.splice(0);
    const s = {
      t_s: Math.round(t),
      rss_mb: Number((rssBytes(pid) / 1048576).toFixed(1)),
      fds: descriptors(pid),
      threads: threads(pid),
      fix_rate: last ? Number(((processed - last.processed) / (t - last.t)).toFixed(1)) : null,
      dropped_delta: last ? dropped - last.dropped : null,
      connections: metricOf(metrics, 'irpos_dashboard_clients{kind="tcp"}'),
      evicted: metricOf(metrics, 'irpos_dashboard_clients_evicted_total'),
      slow_fixes: ages.length,
      slow_age_max_s: ages.length ? Number(Math.max(...ages).toFixed(2)) : null,
      can_sent: can ? can.sent : null,
      can_rate: can && last?.canSent != null ? Number(((can.sent - last.canSent) / (t - last.t)).toFixed(1)) : null,
      can_dropped: can ? can.dropped : null,
      can_state: can ? can.state : null,
    };
    last = { processed, dropped, t, canSent: can ? can.sent : null };
    samples.push(s);
    log(JSON.stringify(s));
  }
  running.value = false;
  // A viewer blocked in a read must not hold the summary: 15 s for them to leave.
  await Promise.race([Promise.all(viewers), sleep(15000)]);
  await slowClient.close();
  const exitCode = await stopService(service);
  // "stopped: N frames in, M out, D dropped": M fixes were published, the figure a consumer on
  // the same domain (the CAN bridge of the CAN soak) must account for.
  const stopped = /stopped: (\d+) frames in, (\d+) out, (\d+) dropped/.exec(service.log());
  if (opt['service-log']) writeFileSync(opt['service-log'], service.log());

  if (opt.csv) {
    const cols = Object.keys(samples[0]);
    writeFileSync(opt.csv, [cols.join(','), ...samples.map((s) => cols.map((c) => s[c] ?? '').join(','))]
      .join('\n') + '\n');
  }
  const warm = samples.filter((s) => s.t_s <= num('warmup-s'));
  const later = samples.filter((s) => s.t_s > num('warmup-s'));
  const max = (xs) => Math.max(...xs);
  const growth = (key) => (warm.length && later.length ? max(later.map((s) => s[key])) - max(warm.map((s) => s[key])) : null);
  const rates = samples.map((s) => s.fix_rate).filter((r) => r != null);
  const slowAges = samples.map((s) => s.slow_age_max_s).filter((a) => a != null);
  const summary = {
    bench: 'dashboard_soak',
    duration_s: durationS,
    samples: samples.length,
    viewers: { count: stats.length, joins: stats.reduce((a, s) => a + s.joins, 0),
      mjpeg_parts: stats.reduce((a, s) => a + s.parts, 0), ws_fixes: stats.reduce((a, s) => a + s.fixes, 0),
      page_requests: stats.reduce((a, s) => a + s.pages, 0), errors: stats.flatMap((s) => s.errors) },
    rss_mb: { warmup_max: warm.length ? max(warm.map((s) => s.rss_mb)) : null,
      last: samples.at(-1)?.rss_mb, growth_after_warmup: growth('rss_mb') },
    fds: { warmup_max: warm.length ? max(warm.map((s) => s.fds)) : null, last: samples.at(-1)?.fds,
      growth_after_warmup: growth('fds') },
    threads: { warmup_max: warm.length ? max(warm.map((s) => s.threads)) : null,
      last: samples.at(-1)?.threads, growth_after_warmup: growth('threads') },
    fix_rate: { min: rates.length ? Math.min(...rates) : null, max: rates.length ? max(rates) : null },
    frames_dropped: samples.reduce((a, s) => a + (s.dropped_delta ?? 0), 0),
    slow_reader: { fixes: slow.fixes + samples.reduce((a, s) => a + s.slow_fixes, 0),
      age_max_s: slowAges.length ? max(slowAges) : null },
    service_exit_code: exitCode,
    fixes_published: stopped ? Number(stopped[2]) : null,
    sampler_retries: samplerRetries.count,
  };
  const problems = [];
  if (opt.check) {
    if (!later.length) problems.push('no samples after the warm-up');
    if (summary.rss_mb.growth_after_warmup > num('max-rss-growth-mb')) problems.push(`RSS grew ${summary.rss_mb.growth_after_warmup} MB`);
    if (summary.fds.growth_after_warmup > num('max-fd-growth')) problems.push(`descriptors grew by ${summary.fds.growth_after_warmup}`);
    if (summary.threads.growth_after_warmup > num('max-thread-growth')) problems.push(`threads grew by ${summary.threads.growth_after_warmup}`);
    if (!(summary.fix_rate.min >= num('min-fix-rate'))) problems.push(`fix rate fell to ${summary.fix_rate.min}/s`);
    if (!(summary.slow_reader.age_max_s <= num('max-slow-age-s'))) problems.push(`the slow reader got a fix ${summary.slow_reader.age_max_s} s old`);
    if (summary.viewers.errors.length) problems.push(`${summary.viewers.errors.length} viewer errors`);
    if (exitCode !== 0) problems.push(`irpos-service exited ${exitCode}`);
    if (summary.fixes_published === null) problems.push('no "stopped: ..." line in the service log');
  }
  summary.problems = problems;
  console.log(JSON.stringify(summary, null, 2));
  process.exit(problems.length ? 1 : 0);
}

main().catch((e) => {
  console.error(`soak.mjs: ${e.stack ?? e}`);
  process.exit(1);
});
