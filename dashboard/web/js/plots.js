// uPlot set-ups: time series over the last seconds, and x–y views (uPlot mode 2) with the same
// axes styling. Plots follow their container's width (ResizeObserver); heights are fixed.
/* global uPlot */

export const COLOURS = {
  x: '#58a6ff',
  y: '#e3b341',
  z: '#3fb950',
  range: '#f0883e',
  truth: '#e3b341',
  sigma: '#a371f7',
  error: '#f85149',
  latency: '#58a6ff',
  processing: '#3fb950',
  fpsIn: '#8b949e',
  fpsOut: '#58a6ff',
  led: '#ff5ca8',
  volume: '#8b949e',
  track: '#58a6ff',
  current: '#ffffff',
};

const AXIS = {
  stroke: '#9da7b3',
  grid: { stroke: 'rgba(157, 167, 179, 0.12)', width: 1 },
  ticks: { stroke: 'rgba(157, 167, 179, 0.25)', width: 1 },
};

function followWidth(plot, container, height) {
  const resize = () => plot.setSize({ width: Math.max(200, container.clientWidth), height });
  new ResizeObserver(resize).observe(container);
  resize();
}

const clock = (u, splits) =>
  splits.map((t) => new Date(t * 1000).toLocaleTimeString([], { hour12: false }));

// A line per entry of `lines` ({label, stroke, dash?, digits?}) against time in seconds.
// `fromZero`: the y axis starts at 0 (rates, latencies).
export function timePlot(container, lines, { height = 160, fromZero = false } = {}) {
  const series = [
    { label: 'time', value: (u, t) => (t == null ? '—' : clock(u, [t])[0]) },
    ...lines.map((l) => ({
      label: l.label,
      stroke: l.stroke,
      width: 1.5,
      dash: l.dash,
      points: { show: false },
      value: (u, v) => (v == null ? '—' : v.toFixed(l.digits ?? 2)),
    })),
  ];
  const opts = {
    width: Math.max(200, container.clientWidth),
    height,
    series,
    scales: {
      x: { time: true },
      y: fromZero ? { range: (u, min, max) => [0, max > 0 ? max * 1.15 : 1] } : {},
    },
    axes: [{ ...AXIS, space: 70, values: clock }, { ...AXIS, size: 52 }],
    legend: { live: true },
    cursor: { drag: { x: false, y: false } },
  };
  const plot = new uPlot(opts, series.map(() => []), container);
  followWidth(plot, container, height);
  return plot;
}

// Every index of a mode-2 series: uPlot's point drawing in mode 2 needs them listed.
const allPoints = (u, seriesIndex) => u.data[seriesIndex][0].map((_, i) => i);

// Series kinds for xyPlot.
export const xyLine = (label, stroke, dash) => ({
  label, stroke, dash, width: 1.5, paths: uPlot.paths.linear(), points: { show: false },
});
export const xyPoints = (label, fill, size) => ({
  label, stroke: fill, fill, paths: () => null,
  points: { show: true, size, fill, stroke: '#0d1117', width: 1, filter: allPoints },
});

// Texts drawn on a plot after its series: `labels()` returns [{x, y, text}] in data units.
function drawLabels(labels) {
  return (u) => {
    const { ctx } = u;
    ctx.save();
    ctx.font = `${Math.round(11 * devicePixelRatio)}px sans-serif`;
    ctx.fillStyle = COLOURS.led;
    ctx.textAlign = 'center';
    ctx.textBaseline = 'bottom';
    for (const { x, y, text } of labels()) {
      const cx = u.valToPos(x, 'x', true);
      const cy = u.valToPos(y, 'y', true);
      if (Number.isFinite(cx) && Number.isFinite(cy)) ctx.fillText(text, cx, cy - 6 * devicePixelRatio);
    }
    ctx.restore();
  };
}

// A plane view in metres. `range()` returns {x: [min, max], y: [min, max]} for the next draw;
// `labels()` (optional) the texts to write on it ([{x, y, text}], data units).
export function xyPlot(container, seriesList, range, height = 300, labels = () => []) {
  const opts = {
    mode: 2,
    width: Math.max(200, container.clientWidth),
    height,
    series: [{}, ...seriesList],
    scales: {
      x: { time: false, range: () => range().x },
      y: { range: () => range().y },
    },
    axes: [{ ...AXIS }, { ...AXIS, size: 44 }],
    legend: { show: false },
    cursor: { show: false, drag: { x: false, y: false } },
    hooks: { draw: [drawLabels(labels)] },
  };
  const plot = new uPlot(opts, [null, ...seriesList.map(() => [[], []])], container);
  followWidth(plot, container, height);
  return plot;
}
