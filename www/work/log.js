// The worker's copy of the last log (the series posted to the page are transferred away): its
// columns, where its bytes come from (for the jobs that read it again), and each axis placed on its
// regular time grid once, with that grid's own interval, for every consumer (psd, allan, acf,
// identify's simulation).

import { f64, countFinite } from '../charts/series.js';

export const SERIES_KEYS = ['t_s', 'north_m', 'east_m', 'up_m', 'vel_north_mps', 'vel_east_mps', 'vel_up_mps'];
export const AXIS_KEYS = SERIES_KEYS.filter((k) => k !== 't_s');

/** The core's names of the axes (series::Axis). */
const AXIS_NAMES = {
  north_m: 'north', east_m: 'east', up_m: 'up',
  vel_north_mps: 'vel-north', vel_east_mps: 'vel-east', vel_up_mps: 'vel-up',
};

export class LastLog {
  /**
   * core(name, ...args) calls the wasm core; source: { kind: 'file', file } | { kind: 'sample',
   * params }, with the run's reading options.
   */
  constructor(core, logId, summary, rawSeries, source) {
    this.core = core;
    this.logId = logId;
    this.source = source;
    const src = rawSeries instanceof Map ? Object.fromEntries(rawSeries) : (rawSeries || {});
    this.cols = Object.fromEntries(SERIES_KEYS.map((key) => [key, f64(src[key])?.slice() ?? null]));
    const dt = Number(summary?.interval_s);
    this.interval_s = dt > 0 ? dt : null;
    const t = this.cols.t_s || [];
    this.reordered = t.some((v, i) => i > 0 && v < t[i - 1]); // time went backwards somewhere
    this.grids = new Map();
  }

  /** Axis `key` (a series column) on its grid: { values (NaN where no epoch; null: none), dt_s, off_grid, finite }. */
  grid(key) {
    if (!this.grids.has(key)) {
      const x = this.cols[key], t = this.cols.t_s;
      let g = { values: null, dt_s: this.interval_s, off_grid: 0, finite: 0 };
      if (x && t && this.interval_s && countFinite(x) > 0) {
        const on = axisOnGrid(this.core, t, x, this.interval_s, AXIS_NAMES[key]);
        g = { ...on, finite: countFinite(on.values) };
      }
      this.grids.set(key, g);
    }
    return this.grids.get(key);
  }
}

// ---------------------------------------------------------------------------------------------
// STAND-IN for the core's axisOnGrid(t_s, values, interval_s, axis) → { values, dt_s, off_grid },
// which grids an axis at its own interval (1 Hz heights in a 10 Hz log get a 1 s grid). This one
// has its result's shape but puts every axis on the log's interval (wrong for such an axis) and
// does not count what falls off the grid (off_grid null). When the core exports it, the body
// becomes `return core('axisOnGrid', t_s, values, interval_s, axis);` and inTimeOrder goes (the
// core's grid starts at the earliest sample itself).
function axisOnGrid(core, t_s, values, interval_s, axis) {
  const [t, x] = inTimeOrder(t_s, values);
  return { values: f64(core('onGrid', t, x, interval_s)), dt_s: interval_s, off_grid: null };
}

/** The samples in time order (when the log's time went backwards somewhere): reordered, never moved or dropped. */
function inTimeOrder(t, x) {
  let ordered = true;
  for (let i = 1; i < t.length && ordered; i++) if (t[i] < t[i - 1]) ordered = false;
  if (ordered) return [t, x];
  const idx = [];
  for (let i = 0; i < t.length; i++) if (Number.isFinite(t[i])) idx.push(i);
  idx.sort((a, b) => t[a] - t[b] || a - b);
  return [Float64Array.from(idx, (i) => t[i]), Float64Array.from(idx, (i) => x[i])];
}
// ---------------------------------------------------------------------------------------------
