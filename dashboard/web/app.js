// irpos dashboard: wires the /ws messages (hello, fix, status) to the panels and plots, and the
// MJPEG stream to the video. Plots and the fix panel are redrawn at most once per animation
// frame, whatever the fix rate.
// window.irposDashboard exposes the state for the browser test and for debugging.
import { keepConnected, socketUrl } from './js/connection.js';
import { showConnection, showFix, showHello, showStatus } from './js/panels.js';
import { COLOURS, timePlot } from './js/plots.js';
import { attachVideo } from './js/video.js';
import { AreaViews } from './js/views.js';
import { WindowSeries } from './js/window_series.js';

const WINDOW_S = 30;     // time series span, seconds
const VIDEO_FPS = 15;    // frame rate asked of the MJPEG stream

const byId = (id) => document.getElementById(id);

// Seconds on the wall clock for a fix: its stamp when that is system time, else arrival time.
function fixTime(fix) {
  const now = Date.now() / 1000;
  const t = fix.stamp_ns / 1e9;
  return Number.isFinite(t) && Math.abs(t - now) < 3600 ? t : now;
}

const norm = (v) => (v ? Math.hypot(...v) : null);

const series = {
  position: new WindowSeries(6, WINDOW_S),  // x, y, z, truth x, y, z
  range: new WindowSeries(2, WINDOW_S),     // range, true range
  error: new WindowSeries(2, WINDOW_S),     // |sigma|, |error|, mm
  latency: new WindowSeries(2, WINDOW_S),   // latency, processing, ms
  rate: new WindowSeries(2, WINDOW_S),      // fps in, fps out
};

const plots = {
  position: timePlot(byId('plot-position'), [
    { label: 'x', stroke: COLOURS.x }, { label: 'y', stroke: COLOURS.y },
    { label: 'z', stroke: COLOURS.z },
    { label: 'true x', stroke: COLOURS.x, dash: [4, 3] },
    { label: 'true y', stroke: COLOURS.y, dash: [4, 3] },
    { label: 'true z', stroke: COLOURS.z, dash: [4, 3] },
  ]),
  range: timePlot(byId('plot-range'), [
    { label: 'range', stroke: COLOURS.range },
    { label: 'true range', stroke: COLOURS.truth, dash: [4, 3] },
  ]),
  error: timePlot(byId('plot-error'), [
    { label: 'σ (norm)', stroke: COLOURS.sigma, digits: 0 },
    { label: 'error', stroke: COLOURS.error, digits: 0 },
  ], { fromZero: true }),
  latency: timePlot(byId('plot-latency'), [
    { label: 'capture → sent', stroke: COLOURS.latency, digits: 1 },
    { label: 'processing', stroke: COLOURS.processing, digits: 2 },
  ], { fromZero: true }),
  rate: timePlot(byId('plot-rate'), [
    { label: 'in', stroke: COLOURS.fpsIn, digits: 1 },
    { label: 'processed', stroke: COLOURS.fpsOut, digits: 1 },
  ], { fromZero: true }),
};
const views = new AreaViews(byId('top-view'), byId('side-view'));

const state = {
  counts: { hello: 0, fix: 0, status: 0, opened: 0 },
  connection: 'connecting',
  hello: null,
  fix: null,
  status: null,
  plots: { ...plots, topView: views.top, sideView: views.side },
};
window.irposDashboard = state;

let dirty = false;
let fixShown = null;
function redraw() {
  dirty = false;
  if (state.fix && state.fix !== fixShown) showFix((fixShown = state.fix));
  for (const [name, plot] of Object.entries(plots)) plot.setData(series[name].data);
  views.draw();
}
const scheduleRedraw = () => {
  if (!dirty) {
    dirty = true;
    requestAnimationFrame(redraw);
  }
};

function onHello(hello) {
  state.hello = hello;
  showHello(hello);
  views.setGeometry(hello.tripod, hello.volume, hello.site);
  byId('error-caption').textContent = hello.simulator
    ? 'Error against truth and estimated σ (mm)' : 'Estimated σ (mm)';
  plots.error.setSeries(2, { show: Boolean(hello.simulator) });
  for (const i of [4, 5, 6]) plots.position.setSeries(i, { show: Boolean(hello.simulator) });
  plots.range.setSeries(2, { show: Boolean(hello.simulator) });
  // A new hello after the first means the service restarted: restart the stream too.
  if (state.counts.hello > 0) video.reload();
  state.counts.hello += 1;
  scheduleRedraw();
}

function onFix(fix) {
  state.fix = fix;
  state.counts.fix += 1;
  const t = fixTime(fix);
  const p = fix.valid ? fix.position_m : null;
  const truth = fix.truth_m ?? null;
  const err = p && truth ? norm(p.map((v, i) => v - truth[i])) * 1000 : null;
  series.position.push(t, [...(p ?? [null, null, null]), ...(truth ?? [null, null, null])]);
  series.range.push(t, [fix.valid ? fix.range_m : null, norm(truth)]);
  series.error.push(t, [fix.valid ? norm(fix.sigma_m) * 1000 : null, err]);
  series.latency.push(t, [fix.latency_ms, fix.processing_ms]);
  views.addFix(t, p, truth);
  scheduleRedraw();
}

function onStatus(status) {
  state.status = status;
  state.counts.status += 1;
  showStatus(status);
  series.rate.push(Date.now() / 1000, [status.fps_in, status.fps_out]);
  scheduleRedraw();
}

const handlers = { hello: onHello, fix: onFix, status: onStatus };

function onConnection(connection, waitMs) {
  if (connection === 'open') state.counts.opened += 1;
  if (connection === 'waiting' && state.connection === 'open') {
    const now = Date.now() / 1000;
    for (const s of Object.values(series)) s.gap(now);
    views.clearTrack();
  }
  state.connection = connection;
  showConnection(connection, waitMs);
}

const video = attachVideo(byId('video'), byId('video-overlay'), `stream.mjpg?fps=${VIDEO_FPS}`);
byId('fit-toggle').addEventListener('click', (event) => {
  views.showVolume = !views.showVolume;
  const button = event.currentTarget;
  button.setAttribute('aria-pressed', String(views.showVolume));
  button.textContent = views.showVolume ? 'Follow the track' : 'Show whole volume';
  scheduleRedraw();
});
keepConnected(socketUrl('ws'), {
  onMessage: (message) => handlers[message.type]?.(message),
  onState: onConnection,
});
