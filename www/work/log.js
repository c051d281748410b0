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
    this.cols = Object.fromEntries(SERIES_KEYS.map((key) => [key, f64(src[key]) ?? null]));
    const dt = Number(summary?.interval_s);
    this.interval_s = dt > 0 ? dt : null;
    const t = this.cols.t_s || [];
    this.reordered = t.some((v, i) => i > 0 && v < t[i - 1]); // time went backwards somewhere
    this.grids = new Map();
  }

  /**
   * Axis `key` (a series column) on its grid, by the core's axisOnGrid (the grid the CLI uses: the
   * axis' own interval, so 1 Hz heights in a 10 Hz log get a 1 s grid): { values (NaN where no
   * epoch; null: none), dt_s, off_grid, finite, error? (the core's reason when it refuses, e.g. a
   * time line stretched by a date jump) }.
   */
  grid(key) {
    if (!this.grids.has(key)) {
      const x = this.cols[key], t = this.cols.t_s;
      let g = { values: null, dt_s: this.interval_s, off_grid: 0, finite: 0 };
      if (x && t && this.interval_s && countFinite(x) > 0) {
        try {
          const on = this.core('axisOnGrid', t, x, this.interval_s, AXIS_NAMES[key]);
          const values = f64(on.values);
          g = { values, dt_s: on.dt_s, off_grid: on.off_grid, finite: countFinite(values) };
        } catch (e) {
          g = { ...g, error: e?.message || String(e) };
        }
      }
      this.grids.set(key, g);
    }
    return this.grids.get(key);
  }

  /**
   * Lets go of the columns once every axis is on its grid (gridFacts): the worker hands them to
   * the page (transferred), so that one copy of each is kept.
   */
  dropColumns() {
    this.cols = {};
  }

  /** Every axis' grid in brief, for the views' labels: { key: { dt_s, n, off_grid } | { error } } (axes with data only). */
  gridFacts() {
    const out = {};
    for (const key of AXIS_KEYS) {
      const g = this.grid(key);
      if (g.error) out[key] = { error: g.error };
      else if (g.values) out[key] = { dt_s: g.dt_s, n: g.values.length, off_grid: g.off_grid };
    }
    return out;
  }
}
