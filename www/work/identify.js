// Worker side of the Identification view (imported by worker.js; no DOM here).
//
// identifyDisplay(core, bytes, options, gridOf): runs the core's analyze(bytes, options) and returns
// what the page shows: the analysis without its Summary (the page has that already), and, per
// position axis with a selected model, the real error on its regular grid (gridOf(axis): the
// worker's grid of that axis, with its own dt_s) beside the model simulated over the same epochs,
// with the data's gaps. The seed is the one the analysis' own `simulation` used (its seed, +1 per
// axis), so the series drawn is the series whose autocorrelation and standard deviation the
// analysis reports. Both are min/max-decimated to at most 2·BUCKETS points: the page never receives
// the whole day of epochs.

import { decimateColumns } from '../charts/series.js';

const BUCKETS = 3000;
const POSITION = ['north', 'east', 'up'];


/** The real and simulated series of one axis on its grid `g`, decimated for drawing. */
function simulatedSeries(core, fit, g) {
  const seed = fit.simulation?.seed ?? 0;
  // The core's selection and simulation (analyze's own), with the data's gaps.
  const sim = core('simulateBeside', fit, g.values, g.dt_s, BigInt(seed));
  if (!sim) return { error: 'no model was selected, so there is nothing to simulate' };
  const n = g.values.length;
  const x = Float64Array.from({ length: n }, (_, i) => i * g.dt_s);
  const d = decimateColumns(x, { real: g.values, simulated: sim.values }, BUCKETS);
  return {
    model: sim.model, seed, n, dt_s: g.dt_s, decimated: d.decimated, shown: d.shown,
    x: d.x, real: d.cols.real, simulated: d.cols.simulated,
  };
}

export function identifyDisplay(core, bytes, options, gridOf) {
  const a = core('analyze', bytes, options);
  const out = {
    dt_s: a.dt_s ?? null,
    fits: a.fits || {},
    velocity_noise: a.velocity_noise || {},
    errors: a.errors || {},
    series: {},
  };
  for (const axis of POSITION) {
    const fit = out.fits[axis];
    if (!fit) continue;
    const g = gridOf(axis);
    if (!g.values || !(g.dt_s > 0)) { out.series[axis] = { error: g.error || 'this axis has no series on a regular grid' }; continue; }
    try {
      out.series[axis] = simulatedSeries(core, fit, g);
    } catch (e) {
      out.series[axis] = { error: e?.message || String(e) };
    }
  }
  return out;
}
