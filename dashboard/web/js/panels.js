// The text panels: the latest fix (estimate, truth and error side by side), the service status,
// the fix status counts and the CAN bridge. Only textContent is written: nothing from the
// service is ever parsed as HTML.

const DASH = '—';
export const fmt = (v, digits = 3) => (v == null || !Number.isFinite(v) ? DASH : v.toFixed(digits));

const byId = (id) => document.getElementById(id);

function row(cells, header) {
  const tr = document.createElement('tr');
  const th = document.createElement('th');
  th.scope = 'row';
  th.textContent = header;
  tr.append(th);
  for (const [text, simOnly] of cells) {
    const td = document.createElement('td');
    td.textContent = text;
    if (simOnly) td.className = 'sim-only';
    td.hidden = simOnly && !document.body.classList.contains('simulator');
    tr.append(td);
  }
  return tr;
}

// Replaces the children of the <dl> `id` with term/value pairs; entries: [term, value, bad?].
function facts(id, entries) {
  const dl = byId(id);
  const items = [];
  for (const [term, value, bad] of entries) {
    const dt = document.createElement('dt');
    dt.textContent = term;
    const dd = document.createElement('dd');
    dd.textContent = value;
    if (bad) dd.className = 'bad';
    items.push(dt, dd);
  }
  dl.replaceChildren(...items);
}

export function showSimulator(on) {
  document.body.classList.toggle('simulator', on);
  for (const el of document.querySelectorAll('.sim-only')) el.hidden = !on;
  byId('sim-badge').hidden = !on;
}

export function showHello(hello) {
  const parts = [`source ${hello.source ?? '?'}`, `irpos ${hello.version ?? '?'}`];
  if (hello.camera) parts.push(`camera ${hello.camera.width}×${hello.camera.height}`);
  byId('source-line').textContent = parts.join(' · ');
  showSimulator(Boolean(hello.simulator));
  if (hello.camera) {
    const img = byId('video');
    img.width = hello.camera.width;
    img.height = hello.camera.height;
  }
}

export function showConnection(state, waitMs) {
  const el = byId('conn');
  el.dataset.state = state;
  el.textContent = state === 'open' ? 'live'
    : state === 'connecting' ? 'connecting…'
      : `disconnected, retrying in ${Math.ceil(waitMs / 1000)} s`;
}

export function showFix(fix) {
  const badge = byId('fix-status');
  badge.textContent = fix.status;
  badge.dataset.status = fix.valid ? 'ok' : 'bad';
  byId('fix-seq').textContent = String(fix.seq);
  const p = fix.valid ? fix.position_m : null;
  const t = fix.truth_m ?? null;
  const err = p && t ? p.map((v, i) => v - t[i]) : null;
  const rows = ['x', 'y', 'z'].map((axis, i) =>
    row([[fmt(p?.[i]), false], [fmt(t?.[i]), true], [fmt(err?.[i]), true]], `${axis} (m)`));
  const errNorm = err ? Math.hypot(...err) : null;
  const trueRange = t ? Math.hypot(...t) : null;
  rows.push(row([[fmt(fix.valid ? fix.range_m : null, 2), false], [fmt(trueRange, 2), true],
    [errNorm == null ? DASH : `${(errNorm * 1000).toFixed(0)} mm`, true]], 'range (m)'));
  const sigma = fix.valid && fix.sigma_m ? fix.sigma_m.map((s) => (s * 1000).toFixed(0)).join(' / ') : DASH;
  rows.push(row([[sigma, false], ['', true], ['', true]], 'σ x/y/z (mm)'));
  rows.push(row([[fmt(fix.residual_px, 2), false], ['', true], ['', true]], 'residual (px)'));
  // The site map's set whose LEDs gave the pose (fix.led_set; null: no pose, or several sets
  // explain the frame and none is guessed), and the second set of a joint solve with its LED count.
  const sets = fix.led_set == null ? DASH
    : fix.joint_led_set == null ? String(fix.led_set)
      : `${fix.led_set} + ${fix.joint_led_set} (${fix.leds_in_pose} LEDs)`;
  rows.push(row([[sets, false], ['', true], ['', true]], 'LED set'));
  rows.push(row([[`${fmt(fix.latency_ms, 1)} / ${fmt(fix.processing_ms, 2)}`, false], ['', true],
    ['', true]], 'latency / proc. (ms)'));
  byId('fix-rows').replaceChildren(...rows);
}

function duration(s) {
  if (s == null) return DASH;
  const h = Math.floor(s / 3600);
  const m = Math.floor((s % 3600) / 60);
  return h > 0 ? `${h} h ${m} min` : m > 0 ? `${m} min ${Math.floor(s % 60)} s` : `${s.toFixed(0)} s`;
}

export function showStatus(status) {
  const clients = status.clients ?? {};
  facts('status-facts', [
    ['camera', status.camera_state ?? DASH, status.camera_state !== 'streaming'],
    ['frames in / out', `${fmt(status.fps_in, 1)} / ${fmt(status.fps_out, 1)} /s`],
    ['dropped', String(status.dropped ?? DASH)],
    ['last error', status.last_error || 'none', Boolean(status.last_error)],
    ['uptime', duration(status.uptime_s)],
    ['viewers', `${clients.mjpeg ?? 0} video, ${clients.ws ?? 0} live data`],
  ]);
  // Statuses never seen are left out; "ok" always shows.
  const counts = Object.entries(status.fix_counts ?? {})
    .filter(([name, n]) => n > 0 || name === 'ok')
    .sort(([a], [b]) => (a === 'ok' ? -1 : b === 'ok' ? 1 : a.localeCompare(b)))
    .map(([name, n]) => [name.replaceAll('_', ' '), String(n), name !== 'ok' && n > 0]);
  facts('fix-counts', counts.length ? counts : [['none yet', '']]);
  const can = status.can;
  byId('can-block').hidden = !can;
  if (can) {
    facts('can-facts', [
      ['interface', can.interface || DASH],
      ['state', can.state ?? DASH, can.state !== 'up' && can.state !== 'ok'],
      ['received / skipped', `${can.received ?? 0} / ${can.skipped ?? 0}`],
      ['sent / dropped', `${can.sent ?? 0} / ${can.dropped ?? 0}`, can.dropped > 0],
      ['errors', String(can.errors ?? 0), can.errors > 0],
      ['reconnects', String(can.reconnects ?? 0)],
      ['last error', can.last_error || 'none', Boolean(can.last_error)],
      ['fix writers', can.writer_state === 'conflict'
        ? `CONFLICT: ${can.foreign_writers} other writer(s), ${can.refused} samples refused`
        : can.writer_state || DASH, can.writer_state === 'conflict' || can.refused > 0],
      ['last report', can.age_s == null ? DASH : `${fmt(can.age_s, 1)} s ago`],
    ]);
  }
}
