// Top (x–y) and side (x–z) views of the flight area: the LED sets (each set's three LEDs, its
// triangle and its id; one tripod without a site map), the configured flight volume, the recent
// track, the latest fix and, from the simulator, the true track. Both views share the x range;
// the top view keeps 1 m the same length on both axes.
import { COLOURS, xyLine, xyPlot, xyPoints } from './plots.js';
import { WindowSeries } from './window_series.js';

const TRACK_S = 20;       // how much track is drawn, seconds
const MIN_SPAN_M = 2;     // smallest area shown, metres
const PAD_M = 0.3;        // margin around what is shown, metres

// Smallest box around `points` ([x, y] pairs), padded, at least MIN_SPAN_M on each side.
function boxAround(points) {
  const box = { x: [Infinity, -Infinity], y: [Infinity, -Infinity] };
  for (const [x, y] of points) {
    if (x == null || y == null) continue;
    box.x = [Math.min(box.x[0], x), Math.max(box.x[1], x)];
    box.y = [Math.min(box.y[0], y), Math.max(box.y[1], y)];
  }
  for (const axis of ['x', 'y']) {
    let [lo, hi] = box[axis];
    if (!Number.isFinite(lo)) [lo, hi] = [-1, 1];
    const grow = Math.max(0, MIN_SPAN_M - (hi - lo)) / 2 + PAD_M;
    box[axis] = [lo - grow, hi + grow];
  }
  return box;
}

const span = (r) => r[1] - r[0];
const inside = (inner, outer) => inner[0] >= outer[0] && inner[1] <= outer[1];

// Keeps the shown box steady: it grows at once to fit, and shrinks only when what is shown
// fills less than a third of it, so the views do not jitter with every fix.
function steady(current, needed) {
  if (current && inside(needed.x, current.x) && inside(needed.y, current.y) &&
      span(needed.x) * span(needed.y) > span(current.x) * span(current.y) / 3) {
    return current;
  }
  const widen = (r) => [r[0] - span(r) * 0.1, r[1] + span(r) * 0.1];
  return { x: widen(needed.x), y: widen(needed.y) };
}

// `box` widened on one axis so that a metre has the same length in pixels on both axes.
function equalAspect(box, plot) {
  const w = plot.bbox.width || 1;
  const h = plot.bbox.height || 1;
  const metresPerPx = Math.max(span(box.x) / w, span(box.y) / h);
  const centred = (r, px) => {
    const mid = (r[0] + r[1]) / 2;
    return [mid - (metresPerPx * px) / 2, mid + (metresPerPx * px) / 2];
  };
  return { x: centred(box.x, w), y: centred(box.y, h) };
}

const SERIES = () => [
  xyLine('flight volume', COLOURS.volume, [6, 4]),
  xyPoints('LED sets', COLOURS.led, 10),
  xyLine('truth', COLOURS.truth, [4, 3]),
  xyLine('track', COLOURS.track),
  xyPoints('truth now', COLOURS.truth, 7),
  xyPoints('latest fix', COLOURS.current, 11),
  // Last, so the series before keep their indices (the browser test reads the track's, 4).
  xyLine('LED set outlines', COLOURS.led),
];

export class AreaViews {
  constructor(topContainer, sideContainer) {
    this.sets = [];            // [{id, leds_m: [[x, y, z]] world frame, metres}]
    this.volume = null;        // {min_m, max_m} world frame, metres
    this.showVolume = false;   // fit the whole volume instead of the track
    this.track = new WindowSeries(3, TRACK_S);  // valid fixes: x, y, z
    this.truth = new WindowSeries(3, TRACK_S);  // simulator truth: x, y, z
    this.topBox = null;
    this.sideBox = null;
    this.topRange = this.sideRange = { x: [-1, 1], y: [-1, 1] };
    this.top = xyPlot(topContainer, SERIES(), () => this.topRange, 320, () => this.labels(0, 1));
    this.side = xyPlot(sideContainer, SERIES(), () => this.sideRange, 320, () => this.labels(0, 2));
  }

  // `site`: hello.site ({sets: [{id, leds_m}]}); a service without it sent only `tripod`.
  setGeometry(tripod, volume, site) {
    this.sets = site?.sets?.length ? site.sets : [{ id: 0, leds_m: tripod?.leds_m ?? [] }];
    this.volume = volume ?? null;
    this.topBox = this.sideBox = null;
  }

  addFix(t, position, truth) {
    if (position) this.track.push(t, position);
    if (truth) this.truth.push(t, truth);
    this.latest = position;
    this.latestTruth = truth;
  }

  clearTrack() {
    this.track.clear();
    this.truth.clear();
  }

  get leds() {
    return this.sets.flatMap((s) => s.leds_m);
  }

  // Each set's triangle, closed, the sets apart (null between them: a gap in the line).
  outlines(a, b) {
    const xs = [];
    const ys = [];
    for (const { leds_m: leds } of this.sets) {
      if (xs.length) {
        xs.push(null);
        ys.push(null);
      }
      for (const p of [...leds, leds[0]]) {
        if (!p) continue;
        xs.push(p[a]);
        ys.push(p[b]);
      }
    }
    return [xs, ys];
  }

  // The set ids, written above each set's highest LED in the view.
  labels(a, b) {
    if (this.sets.length < 2) return [];  // one tripod: nothing to tell apart
    return this.sets.filter((s) => s.leds_m.length).map(({ id, leds_m: leds }) => {
      const mid = leds.reduce((m, p) => m + p[a], 0) / leds.length;
      const top = Math.max(...leds.map((p) => p[b]));
      return { x: mid, y: top, text: String(id) };
    });
  }

  // Plane data (axes a, b: 0 = x, 1 = y, 2 = z) for one view, in SERIES order.
  planeData(a, b) {
    const v = this.volume;
    const box = v
      ? [[v.min_m[a], v.max_m[a], v.max_m[a], v.min_m[a], v.min_m[a]],
         [v.min_m[b], v.min_m[b], v.max_m[b], v.max_m[b], v.min_m[b]]]
      : [[], []];
    const one = (p) => (p ? [[p[a]], [p[b]]] : [[], []]);
    return [
      null,
      box,
      [this.leds.map((p) => p[a]), this.leds.map((p) => p[b])],
      [this.truth.data[a + 1], this.truth.data[b + 1]],
      [this.track.data[a + 1], this.track.data[b + 1]],
      one(this.latestTruth),
      one(this.latest),
      this.outlines(a, b),
    ];
  }

  // What a view must show: LEDs, track, truth, latest fix; the volume too when asked.
  neededPoints(a, b) {
    const leds = this.leds;
    const points = leds.map((p) => [p[a], p[b]]);
    for (const s of [this.track, this.truth]) {
      const xs = s.data[a + 1];
      const ys = s.data[b + 1];
      for (let i = 0; i < xs.length; i++) points.push([xs[i], ys[i]]);
    }
    if (this.volume && (this.showVolume || b === 2)) {
      points.push([this.volume.min_m[a], this.volume.min_m[b]]);
      points.push([this.volume.max_m[a], this.volume.max_m[b]]);
    }
    return points;
  }

  draw() {
    this.topBox = steady(this.topBox, boxAround(this.neededPoints(0, 1)));
    this.topRange = equalAspect(this.topBox, this.top);
    const side = boxAround(this.neededPoints(0, 2));
    this.sideBox = steady(this.sideBox, { x: this.topRange.x, y: side.y });
    this.sideRange = { x: this.topRange.x, y: this.sideBox.y };
    this.top.setData(this.planeData(0, 1));
    this.side.setData(this.planeData(0, 2));
  }
}
