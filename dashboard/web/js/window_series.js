// Samples over a sliding time window, as the column arrays uPlot takes: [times, col1, col2, ...].

export class WindowSeries {
  // `columns`: values per sample; `windowS`: how far back samples are kept, seconds.
  constructor(columns, windowS) {
    this.windowS = windowS;
    this.data = Array.from({ length: columns + 1 }, () => []);
  }

  // Appends one sample at time `t` (seconds); null or undefined values become gaps.
  push(t, values) {
    const times = this.data[0];
    if (times.length > 0 && t < times[times.length - 1]) this.clear();  // clock went back
    times.push(t);
    for (let i = 1; i < this.data.length; i++) this.data[i].push(values[i - 1] ?? null);
    this.trim(t);
  }

  // A row of gaps, so that lines do not join across a disconnection.
  gap(t) {
    this.push(t, []);
  }

  clear() {
    for (const column of this.data) column.length = 0;
  }

  trim(now) {
    const times = this.data[0];
    const cut = now - this.windowS;
    let n = 0;
    while (n < times.length && times[n] < cut) n++;
    if (n > 0) for (const column of this.data) column.splice(0, n);
  }

  get length() {
    return this.data[0].length;
  }
}
