// Worker-side part of the Identification view (imported by worker.js; no DOM here).
//
// identifyDisplay(core, bytes, options, gridOf, dt_s): runs the core's analyze(bytes, options) and
// returns what the page shows: the analysis without its Summary (the page has that already), and,
// per position axis with a selected model, the real error on its regular grid beside the model
// simulated by simulateModel(model, dt, n, seed) over the same n epochs, with the data's gaps. The
// seed is the one the analysis' own `simulation` used (its seed, +1 per axis), so the series drawn is
// the series whose autocorrelation and standard deviation the analysis reports. Both are
// min/max-decimated to at most 2·BUCKETS points: the page never receives the whole day of epochs.

import { decimateMinMax } from '../charts/series.js';

const BUCKETS = 3000;
const POSITION = ['north', 'east', 'up'];

const num = (v) => (v == null ? NaN : Number(v));

/** The selected model in the form simulateModel takes, or null. */
export function selectedModel(fit) {
  if (fit?.selected === 'gm1' && fit.gm1) {
    const g = fit.gm1;
    return { sigma_m: num(g.sigma_m), beta_per_s: num(g.beta_per_s), white_m: num(g.white_m) || 0 };
  }
  if (fit?.selected === 'gm2' && fit.gm2) {
    const g = fit.gm2;
    return { a: num(g.a), b: num(g.b), zeta: num(g.zeta), omega_n_rad_s: num(g.omega_n_rad_s), white_m: num(g.white_m) || 0 };
  }
  return null;
}

/** The real and simulated series of one axis, decimated for drawing. */
function simulatedBeside(core, fit, real, dt) {
  const model = selectedModel(fit);
  if (!model) return { error: 'no model was selected, so there is nothing to simulate' };
  const n = real.length;
  const seed = fit.simulation?.seed ?? 0;
  const sim = core('simulateModel', model, dt, n, BigInt(seed));
  const s = sim instanceof Float64Array ? sim.slice() : Float64Array.from(sim);
  for (let i = 0; i < n; i++) if (!Number.isFinite(real[i])) s[i] = NaN; // the data's gaps
  const x = new Float64Array(n);
  for (let i = 0; i < n; i++) x[i] = i * dt;
  const d = decimateMinMax(x, [real, s], x[0], x[n - 1], BUCKETS);
  const col = (k) => Float64Array.from(d.data[k], (v) => (v == null ? NaN : v));
  return {
    model: fit.selected, seed, n, dt_s: dt, decimated: d.decimated, shown: d.shown,
    x: col(0), real: col(1), simulated: col(2),
  };
}

export function identifyDisplay(core, bytes, options, gridOf, dt) {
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
    if (!g?.x || !(dt > 0)) { out.series[axis] = { error: 'this axis has no series on a regular grid' }; continue; }
    try {
      out.series[axis] = simulatedBeside(core, fit, g.x, dt);
    } catch (e) {
      out.series[axis] = { error: e?.message || String(e) };
    }
  }
  return out;
}
