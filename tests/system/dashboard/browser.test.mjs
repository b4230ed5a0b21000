// The dashboard page in Debian's Chromium (driven by playwright-core, no browser download)
// against a real irpos-service on the simulator: the page loads without console errors, the
// video shows changing frames, every plot receives points, the panels fill in; then the
// service is restarted on the same port and the page must recover by itself (WebSocket and
// video). Screenshots land in IRPOS_ARTIFACTS. Run by ctest (dashboard_browser, label system).
// Then over HTTPS (a certificate of scripts/irpos-keystore create-tls-cert): openssl s_client and
// curl verify the handshake against it, a foreign Host and a cross-origin upgrade get 403, plain
// http:// is redirected, and the page in Chromium runs over https:// and wss://.
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { test } from 'node:test';
import { chromium } from 'playwright-core';
import { startService, stopService } from './service.mjs';

const env = (name) => {
  const v = process.env[name];
  assert.ok(v, `environment variable ${name} is not set (ctest sets it)`);
  return v;
};
const CHROMIUM = process.env.IRPOS_CHROMIUM ?? '/usr/bin/chromium';
const CHROMIUM_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic',
  '--no-first-run', '--disable-background-networking', '--disable-component-update',
  '--disable-sync'];

// Plot data lengths: time series points, and the x–y views' track points.
const plotLengths = () => Object.fromEntries(Object.entries(window.irposDashboard.plots).map(
  ([name, plot]) => [name, plot.mode === 2 ? plot.data[4][0].length : plot.data[0].length]));

// A coarse fingerprint of the video image (mean grey of 16×16 px blocks), read from a canvas.
const videoFingerprint = () => {
  const img = document.getElementById('video');
  const canvas = document.createElement('canvas');
  canvas.width = img.naturalWidth;
  canvas.height = img.naturalHeight;
  const ctx = canvas.getContext('2d', { willReadFrequently: true });
  ctx.drawImage(img, 0, 0);
  const { data, width, height } = ctx.getImageData(0, 0, canvas.width, canvas.height);
  const blocks = [];
  for (let by = 0; by < height; by += 16) {
    for (let bx = 0; bx < width; bx += 16) {
      let sum = 0;
      let n = 0;
      for (let y = by; y < Math.min(by + 16, height); y++) {
        for (let x = bx; x < Math.min(bx + 16, width); x++, n++) sum += data[(y * width + x) * 4];
      }
      blocks.push(Math.round(sum / n));
    }
  }
  return blocks;
};

async function expectChangingVideo(page, camera) {
  await page.waitForFunction(() => {
    const img = document.getElementById('video');
    return img.complete && img.naturalWidth > 0;
  }, null, { timeout: 15000 });
  const size = await page.evaluate(() => {
    const img = document.getElementById('video');
    return [img.naturalWidth, img.naturalHeight];
  });
  assert.deepEqual(size, [camera.width, camera.height], 'video frame size = camera size');
  const first = await page.evaluate(videoFingerprint);
  let changed = 0;
  for (let attempt = 0; attempt < 20 && changed === 0; attempt++) {
    await page.waitForTimeout(250);
    const next = await page.evaluate(videoFingerprint);
    changed = next.filter((v, i) => v !== first[i]).length;
  }
  assert.ok(changed > 0, 'the video image changed within 5 s');
  return `${changed} of ${first.length}`;
}

async function expectGrowingPlots(page) {
  const before = await page.evaluate(plotLengths);
  await page.waitForFunction((b) => {
    const now = Object.entries(window.irposDashboard.plots).map(
      ([name, plot]) => [name, plot.mode === 2 ? plot.data[4][0].length : plot.data[0].length]);
    return now.every(([name, n]) => n > b[name]);
  }, before, { timeout: 15000 }).catch(async () => {
    assert.fail(`plots did not all grow: before ${JSON.stringify(before)}, ` +
      `after ${JSON.stringify(await page.evaluate(plotLengths))}`);
  });
  return page.evaluate(plotLengths);
}

test('vendored uPlot is the version package.json pins', () => {
  const vendor = env('IRPOS_WEB_VENDOR');
  const pinned = JSON.parse(readFileSync(path.join(vendor, 'package.json'), 'utf8'))
    .dependencies.uplot;
  const header = readFileSync(path.join(vendor, 'uplot', 'uPlot.iife.min.js'), 'utf8')
    .slice(0, 200);
  assert.match(header, new RegExp(`\\(v${pinned.replaceAll('.', '\\.')}\\)`),
    `uPlot.iife.min.js is not uPlot ${pinned}: run dashboard/web/vendor/update-uplot.sh`);
  assert.ok(existsSync(path.join(vendor, 'uplot', 'LICENSE')), 'uPlot LICENSE vendored');
});

test('dashboard in Chromium against irpos-service on sim:', { timeout: 150000 }, async (t) => {
  assert.ok(existsSync(CHROMIUM),
    `${CHROMIUM} not found: Debian's chromium is needed (scripts/install-deps.sh installs it)`);
  const artifacts = env('IRPOS_ARTIFACTS');
  mkdirSync(artifacts, { recursive: true });
  const serviceOptions = { exe: env('IRPOS_SERVICE'), xmlProfiles: process.env.IRPOS_XML_PROFILES };

  let service = await startService(serviceOptions);
  const browser = await chromium.launch({ executablePath: CHROMIUM, args: CHROMIUM_ARGS });
  t.after(async () => {
    await browser.close();
    if (service) await stopService(service);
  });
  const page = await browser.newPage({ viewport: { width: 1440, height: 1400 } });
  const problems = [];  // console errors and uncaught exceptions, with the phase they came in
  let phase = 'first start';
  page.on('console', (m) => {
    if (m.type() === 'error' || m.type() === 'warning') problems.push({ phase, text: m.text() });
  });
  page.on('pageerror', (e) => problems.push({ phase, text: `uncaught: ${e.message}`, fatal: true }));

  await t.test('page loads, video and plots are live', async () => {
    await page.goto(service.url);
    await page.waitForFunction(() => {
      const d = window.irposDashboard;
      return d && d.counts.hello >= 1 && d.counts.fix >= 10 && d.counts.status >= 1;
    }, null, { timeout: 20000 });
    const hello = await page.evaluate(() => window.irposDashboard.hello);
    assert.equal(hello.simulator, true);
    assert.match(hello.source, /^sim:/);
    assert.equal(hello.tripod.leds_m.length, 3);
    const changed = await expectChangingVideo(page, hello.camera);
    const lengths = await expectGrowingPlots(page);
    console.log(`video: ${changed} 16×16 blocks changed; plot points: ${JSON.stringify(lengths)}`);

    const panels = await page.evaluate(() => ({
      camera: document.getElementById('status-facts').textContent,
      counts: document.getElementById('fix-counts').textContent,
      truthColumn: !document.querySelector('th.sim-only').hidden,
      error: window.irposDashboard.plots.error.data[2].filter((v) => v != null).length,
      conn: document.getElementById('conn').textContent,
    }));
    assert.match(panels.camera, /streaming/);
    assert.match(panels.counts, /ok\d+/);
    assert.ok(panels.truthColumn, 'simulator: the truth column is shown');
    assert.ok(panels.error > 0, 'simulator: the error plot has points');
    assert.equal(panels.conn, 'live');
    // The fix panel names the LED set of the pose: 0, the one tripod without a site map.
    const ledSetRow = () => [...document.querySelectorAll('#fix-rows tr')]
      .find((tr) => tr.querySelector('th').textContent === 'LED set')?.querySelector('td')
      .textContent;
    await page.waitForFunction(`(${ledSetRow})() === '0'`, null, { timeout: 10000 })
      .catch(async () => assert.fail(`fix panel LED set: ${await page.evaluate(ledSetRow)}`));
    const shot = path.join(artifacts, 'dashboard.png');
    await page.screenshot({ path: shot, fullPage: true });
    console.log(`screenshot: ${shot}`);
    assert.deepEqual(problems, [], 'no console errors or warnings while the service runs');
  });

  await t.test('the page and a Foxglove client side by side', async () => {
    // A second tab of the same origin speaks the Foxglove protocol on /foxglove (what Foxglove's
    // web app does) while the dashboard page keeps running: the image channel's JPEG decodes in
    // Chromium to the camera's size, and the page's video and fixes go on meanwhile.
    const fixesBefore = await page.evaluate(() => window.irposDashboard.counts.fix);
    const fox = await browser.newPage();
    await fox.goto(new URL('api/status', service.url).href);
    const seen = await fox.evaluate(async () => {
      const ws = new WebSocket(`ws://${location.host}/foxglove`, ['foxglove.websocket.v1']);
      ws.binaryType = 'arraybuffer';
      return await new Promise((resolve, reject) => {
        const out = { protocol: '', topics: [], images: 0 };
        setTimeout(() => reject(new Error(`timeout: ${JSON.stringify(out)}`)), 15000);
        let imageSub = -1;
        ws.onmessage = async (e) => {
          if (typeof e.data === 'string') {
            const m = JSON.parse(e.data);
            if (m.op !== 'advertise') return;
            out.protocol = ws.protocol;
            out.topics = m.channels.map((c) => c.topic);
            const image = m.channels.find((c) => c.topic === '/irpos/camera/image/compressed');
            imageSub = 7;
            ws.send(JSON.stringify({ op: 'subscribe',
              subscriptions: [{ id: imageSub, channelId: image.id }] }));
            return;
          }
          const bytes = new Uint8Array(e.data);
          if (bytes[0] !== 1 || new DataView(e.data).getUint32(1, true) !== imageSub) return;
          // CDR (little-endian) of sensor_msgs/CompressedImage after the 4-byte encapsulation:
          // stamp (8), frame_id and format (u32 length + text, 4-aligned), data (u32 + bytes).
          const cdr = new DataView(e.data, 13 + 4);
          let at = 8;
          for (let k = 0; k < 2; ++k) at = (at + 4 + cdr.getUint32(at, true) + 3) & ~3;
          const length = cdr.getUint32(at, true);
          const jpeg = bytes.subarray(13 + 4 + at + 4, 13 + 4 + at + 4 + length);
          const bitmap = await createImageBitmap(new Blob([jpeg], { type: 'image/jpeg' }));
          out.width = bitmap.width;
          out.height = bitmap.height;
          out.images += 1;
          if (out.images >= 3) { ws.close(); resolve(out); }
        };
        ws.onerror = () => reject(new Error('foxglove socket error'));
      });
    });
    await fox.close();
    assert.equal(seen.protocol, 'foxglove.websocket.v1');
    assert.ok(seen.topics.includes('/irpos/pose_cov'), JSON.stringify(seen.topics));
    assert.equal(seen.width, 752);
    assert.equal(seen.height, 480);
    const fixesAfter = await page.evaluate(() => window.irposDashboard.counts.fix);
    assert.ok(fixesAfter > fixesBefore, 'the page got fixes while the Foxglove client ran');
    await expectChangingVideo(page, await page.evaluate(() => window.irposDashboard.hello.camera));
    assert.deepEqual(problems, [], 'no console errors or warnings on the page');
  });

  await t.test('page recovers when the service restarts', async () => {
    const { port } = service;
    const fixesBefore = await page.evaluate(() => window.irposDashboard.counts.fix);
    phase = 'restart';
    assert.equal(await stopService(service), 0, 'irpos-service exits 0 on SIGTERM');
    service = null;
    await page.waitForFunction(() => window.irposDashboard.connection !== 'open', null,
      { timeout: 10000 });
    service = await startService({ ...serviceOptions, port });
    await page.waitForFunction((n) => {
      const d = window.irposDashboard;
      return d.connection === 'open' && d.counts.hello >= 2 && d.counts.fix > n + 10;
    }, fixesBefore, { timeout: 30000 });
    const hello = await page.evaluate(() => window.irposDashboard.hello);
    await expectChangingVideo(page, hello.camera);
    await page.waitForFunction(() => document.getElementById('video-overlay').hidden, null,
      { timeout: 5000 });
    await expectGrowingPlots(page);
    const shot = path.join(artifacts, 'dashboard-after-restart.png');
    await page.screenshot({ path: shot, fullPage: true });
    console.log(`screenshot: ${shot}`);
    // While the service is down the browser reports the refused connections; nothing else.
    const unexpected = problems.filter((p) => p.fatal || (p.phase === 'restart' &&
      !/ERR_CONNECTION_REFUSED|ERR_CONNECTION_RESET|ERR_EMPTY_RESPONSE|ERR_INCOMPLETE_CHUNKED_ENCODING|WebSocket connection to .* failed/
        .test(p.text)));
    assert.deepEqual(unexpected, [], 'no errors but the refused connections during the restart');
  });
});

// curl's answer: the status code of the first response line (0: none) and the whole output.
function curl(args) {
  const r = spawnSync('curl', ['-s', '-i', '--http1.1', '--max-time', '3', ...args],
    { encoding: 'utf8', timeout: 10000 });
  const m = /^HTTP\/1\.1 (\d{3})/.exec(r.stdout ?? '');
  return { code: m ? Number(m[1]) : 0, out: `${r.stdout}${r.stderr}`, status: r.status };
}

const upgradeHeaders = (origin) => ['-H', 'Connection: Upgrade', '-H', 'Upgrade: websocket',
  '-H', 'Sec-WebSocket-Version: 13', '-H', 'Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==',
  '-H', `Origin: ${origin}`];

test('dashboard over HTTPS: openssl, curl and Chromium', { timeout: 120000 }, async (t) => {
  const dir = mkdtempSync(path.join(tmpdir(), 'irpos-tls-'));
  execFileSync(env('IRPOS_KEYSTORE'), ['create-tls-cert', dir]);
  const cert = path.join(dir, 'dashboard.crt');
  const config = path.join(dir, 'irpos.yaml');
  writeFileSync(config, `dashboard:\n  tls_cert: ${cert}\n  tls_key: ${path.join(dir, 'dashboard.key')}\n`);
  const service = await startService({ exe: env('IRPOS_SERVICE'),
    xmlProfiles: process.env.IRPOS_XML_PROFILES, extraArgs: ['--config', config] });
  const browser = await chromium.launch({ executablePath: CHROMIUM, args: CHROMIUM_ARGS });
  t.after(async () => {
    await browser.close();
    await stopService(service);
    rmSync(dir, { recursive: true, force: true });
  });
  assert.match(service.url, /^https:\/\/127\.0\.0\.1:\d+\/$/);
  const self = `127.0.0.1:${service.port}`;

  await t.test('openssl s_client verifies the certificate', () => {
    const r = spawnSync('openssl', ['s_client', '-connect', self, '-CAfile', cert,
      '-verify_return_error', '-verify_ip', '127.0.0.1', '-brief'],
    { input: '', encoding: 'utf8', timeout: 10000 });
    const out = `${r.stdout}${r.stderr}`;
    assert.match(out, /Verification: OK/, out);
    assert.match(out, /Protocol version: TLSv1\.[23]/, out);
  });

  await t.test('curl --cacert: API served, foreign Host and cross-origin upgrade refused', () => {
    const ok = curl(['--cacert', cert, `https://${self}/api/status`]);
    assert.equal(ok.code, 200, ok.out);
    assert.match(ok.out, /"type":"status"/);
    const host = curl(['--cacert', cert, '-H', 'Host: evil.example', `https://${self}/api/status`]);
    assert.equal(host.code, 403, host.out);
    const cross = curl(['--cacert', cert, ...upgradeHeaders('https://evil.example'), `https://${self}/ws`]);
    assert.equal(cross.code, 403, cross.out);
    const same = curl(['--cacert', cert, ...upgradeHeaders(`https://${self}`), `https://${self}/ws`]);
    assert.equal(same.code, 101, same.out);
    const plain = curl([`http://${self}/?x=1`]);
    assert.equal(plain.code, 308, plain.out);
    assert.match(plain.out, new RegExp(`Location: https://${self.replaceAll('.', '\\.')}/\\?x=1`));
    const untrusted = curl([`https://${self}/api/status`]);  // the system CAs do not know it
    assert.equal(untrusted.code, 0, untrusted.out);
    assert.notEqual(untrusted.status, 0);
  });

  await t.test('the page runs over https:// and wss:// in Chromium', async () => {
    // The bench certificate is self-signed: this browser context accepts it (curl and openssl
    // above verified it against the file).
    const context = await browser.newContext({ ignoreHTTPSErrors: true,
      viewport: { width: 1440, height: 1400 } });
    const page = await context.newPage();
    const problems = [];
    page.on('console', (m) => {
      if (m.type() === 'error' || m.type() === 'warning') problems.push(m.text());
    });
    page.on('pageerror', (e) => problems.push(`uncaught: ${e.message}`));
    const sockets = [];
    page.on('websocket', (ws) => sockets.push(ws.url()));
    await page.goto(`http://${self}/`);  // redirected
    assert.equal(new URL(page.url()).protocol, 'https:');
    await page.waitForFunction(() => {
      const d = window.irposDashboard;
      return d && d.counts.hello >= 1 && d.counts.fix >= 10 && d.counts.status >= 1;
    }, null, { timeout: 20000 });
    const hello = await page.evaluate(() => window.irposDashboard.hello);
    await expectChangingVideo(page, hello.camera);
    assert.ok(sockets.length >= 1 && sockets.every((u) => u.startsWith('wss://')),
      `WebSocket URLs: ${sockets}`);
    const shot = path.join(env('IRPOS_ARTIFACTS'), 'dashboard-https.png');
    await page.screenshot({ path: shot, fullPage: true });
    console.log(`screenshot: ${shot}`);
    assert.deepEqual(problems, [], 'no console errors or warnings over HTTPS');
    await context.close();
  });
});

// --site: the hello lists every LED set, and the top and side views draw each set's LEDs and
// its closed triangle (the README's two-set example: set 2 is a mast, yaw -90°, at 15, 14.7, 2.6).
test('the top and side views draw every LED set of --site', { timeout: 90000 }, async (t) => {
  const dir = mkdtempSync(path.join(tmpdir(), 'irpos-site-'));
  const site = path.join(dir, 'site.yaml');
  writeFileSync(site, [
    'sets:',
    '  - id: 1',
    '    translation_m: [0.3, 7.5, 0.5]',
    '  - id: 2',
    '    translation_m: [15, 14.7, 2.6]',
    '    yaw_deg: -90',
    '    leds:',
    '      right_m: [0, -0.6, 0]',
    '      front_m: [0.4, 0, 0.3]',
    '      left_m: [0, 0.6, 0]',
    ''].join('\n'));
  const service = await startService({ exe: env('IRPOS_SERVICE'),
    xmlProfiles: process.env.IRPOS_XML_PROFILES, extraArgs: ['--site', site] });
  const browser = await chromium.launch({ executablePath: CHROMIUM, args: CHROMIUM_ARGS });
  t.after(async () => {
    await browser.close();
    await stopService(service);
    rmSync(dir, { recursive: true, force: true });
  });
  const page = await browser.newPage({ viewport: { width: 1440, height: 1400 } });
  const problems = [];
  page.on('console', (m) => {
    if (m.type() === 'error' || m.type() === 'warning') problems.push(m.text());
  });
  page.on('pageerror', (e) => problems.push(`uncaught: ${e.message}`));
  await page.goto(service.url);
  await page.waitForFunction(() => {
    const d = window.irposDashboard;
    return d && d.counts.hello >= 1 && d.counts.fix >= 5;
  }, null, { timeout: 20000 });
  const hello = await page.evaluate(() => window.irposDashboard.hello);
  assert.deepEqual(hello.site.sets.map((s) => s.id), [1, 2]);
  const round = (v) => Math.round(v * 1000) / 1000;
  // Set 2's front LED: 0.4 m along its x (world -y after the yaw), 0.3 m up.
  assert.deepEqual(hello.site.sets[1].leds_m[1].map(round), [15, 14.3, 2.9]);
  // What each view plots: series 2 the six LEDs, series 7 the two closed triangles (4 points
  // each, a gap between them), in the view's two axes.
  const drawn = await page.evaluate(() => {
    const { topView, sideView } = window.irposDashboard.plots;
    return { topLeds: topView.data[2], sideLeds: sideView.data[2], topOutline: topView.data[7],
      sideOutline: sideView.data[7], topX: topView.scales.x, topY: topView.scales.y,
      sideY: sideView.scales.y };
  });
  const expectedLeds = hello.site.sets.flatMap((s) => s.leds_m);
  assert.deepEqual(drawn.topLeds, [expectedLeds.map((p) => p[0]), expectedLeds.map((p) => p[1])]);
  assert.deepEqual(drawn.sideLeds, [expectedLeds.map((p) => p[0]), expectedLeds.map((p) => p[2])]);
  assert.equal(drawn.topOutline[0].length, 9);
  assert.equal(drawn.topOutline[0][4], null);
  assert.deepEqual(drawn.topOutline[1].slice(5).map(round), [14.7, 14.3, 14.7, 14.7].map(round));
  assert.deepEqual(drawn.sideOutline[1].slice(5).map(round), [2.6, 2.9, 2.6, 2.6]);
  // Both sets inside what the views show.
  for (const p of expectedLeds) {
    assert.ok(p[0] >= drawn.topX.min && p[0] <= drawn.topX.max, `x ${p[0]} in the top view`);
    assert.ok(p[1] >= drawn.topY.min && p[1] <= drawn.topY.max, `y ${p[1]} in the top view`);
    assert.ok(p[2] >= drawn.sideY.min && p[2] <= drawn.sideY.max, `z ${p[2]} in the side view`);
  }
  const shot = path.join(env('IRPOS_ARTIFACTS'), 'dashboard-site.png');
  await page.locator('#top-view').screenshot({ path: shot });
  console.log(`screenshot: ${shot}`);
  assert.deepEqual(problems, [], 'no console errors or warnings with a site map');
});
