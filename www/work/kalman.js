// Worker-side part of the Teaching and Filter views (imported by worker.js; no DOM here).
//
// teachingSim(core, options): runs the core's paperSim(options) (the paper's section 4 simulation
// with every requested filter) and returns what the page shows: every scalar of the core at full
// precision (the share of steps whose NEES is inside the χ²(3) band, the largest difference from
// the hybrid in units of its σ and the bands of the mean NEES and NIS are the core's too), and the
// series min/max-decimated to at most 2·buckets points (the page never receives the 100 000-step
// arrays themselves).
//
// filterLogDisplay(core, bytes, options): runs the core's filterLog(bytes, options) and returns
// the same result with each axis' columns decimated for the charts and its scalars untouched.

import { f64, decimateColumns } from '../charts/series.js';

const TEACHING_MAX_STEPS = 100000;
const BUCKETS = 2500;

const num = (v) => (v == null || !Number.isFinite(Number(v)) ? null : Number(v));
const sqrtOf = (a) => a.map((v) => (v >= 0 ? Math.sqrt(v) : NaN));

function checkSteps(options) {
  const steps = Number(options?.steps);
  if (steps > TEACHING_MAX_STEPS) throw new Error(`The page runs at most ${TEACHING_MAX_STEPS.toLocaleString('en')} steps (the command line paper-sim runs more).`);
}

/** The run as CSV, one row per step: the core's paperSimCsv (what `gpsnoise paper-sim --csv` writes). */
export function teachingCsv(core, options) {
  checkSteps(options);
  return core('paperSimCsv', options);
}

export function teachingSim(core, options) {
  checkSteps(options);
  const s = core('paperSim', options);
  const t = f64(s.t_s);
  const truth = { p: f64(s.truth.p), v: f64(s.truth.v), a: f64(s.truth.a), e: f64(s.truth.e) };
  const band = Array.from(s.nees_band95, Number);
  const cols = {
    truth_p: truth.p, truth_v: truth.v, truth_a: truth.a, truth_e: truth.e,
    z_pos: f64(s.z_pos), z_vel: f64(s.z_vel),
  };
  const runs = [];
  for (const r of s.runs) {
    const m = r.method;
    const est = { p: f64(r.p), v: f64(r.v), a: f64(r.a) };
    const sd = { p: sqrtOf(f64(r.var_p)), v: sqrtOf(f64(r.var_v)), a: sqrtOf(f64(r.var_a)) };
    const nees = f64(r.nees);
    for (const q of ['p', 'v', 'a']) {
      cols[`${m}.${q}`] = est[q];
      cols[`${m}.sd_${q}`] = sd[q];
      cols[`${m}.err_${q}`] = est[q].map((v, k) => v - truth[q][k]);
    }
    cols[`${m}.nees`] = nees;
    const rows = Number(r.gain_rows) || 0;
    if (rows > 0) {
      const g = f64(r.gains);
      for (let i = 0; i < Math.min(rows, 3); i++) {
        for (let j = 0; j < 2; j++) cols[`${m}.k${i}${j}`] = t.map((_, k) => g[k * rows * 2 + i * 2 + j]);
      }
    }
    runs.push({
      method: m, gain_rows: rows,
      rms_p_m: num(r.rms_p_m), rms_v_mps: num(r.rms_v_mps), rms_a_mps2: num(r.rms_a_mps2),
      mean_nees: num(r.mean_nees), mean_nis: num(r.mean_nis), max_cond_innov: num(r.max_cond_innov),
      nees_inside: num(r.nees_inside), mean_nees_inside: r.mean_nees_inside ?? null, mean_nis_inside: r.mean_nis_inside ?? null,
      max_dev_sigma: r.max_dev_sigma ? { p: r.max_dev_sigma[0], v: r.max_dev_sigma[1], a: r.max_dev_sigma[2] } : null,
      final_sd: { p: sd.p[sd.p.length - 1], v: sd.v[sd.v.length - 1], a: sd.a[sd.a.length - 1] },
    });
  }
  const series = decimateColumns(t, cols, BUCKETS);
  return {
    options: s.options, steps: t.length, dt_s: Number(s.options.dt_s),
    nees_dof: Number(s.nees_dof), nees_band95: band, nis_dof: Number(s.nis_dof), nis_band95: Array.from(s.nis_band95, Number),
    mean_nees_band95: s.mean_nees_band95 ? Array.from(s.mean_nees_band95, Number) : null, mean_nees_band_runs: Number(s.mean_nees_band_runs),
    mean_nis_band95: Array.from(s.mean_nis_band95, Number),
    runs, series,
  };
}

const AXIS_NAMES = ['north', 'east', 'up'];

/**
 * filterLog's result with every per-epoch column of each axis decimated on that axis' t_s; the
 * scalars (model, rms, counts, warnings) untouched; the log's summary left out (the page has it).
 */
export function filterLogDisplay(core, bytes, options) {
  const r = core('filterLog', bytes, options);
  const get = (o, k) => (o instanceof Map ? o.get(k) : o?.[k]);
  const axes = {};
  for (const name of AXIS_NAMES) {
    const a = get(r.axes, name);
    if (!a) continue;
    const entries = a instanceof Map ? [...a.entries()] : Object.entries(a);
    const t = f64(get(a, 't_s') || []);
    const named = {};
    const scalars = {};
    for (const [k, v] of entries) {
      if (k === 't_s') continue;
      const column = ArrayBuffer.isView(v) || (Array.isArray(v) && v.length === t.length && v.length > 0 && (typeof v[0] === 'number' || v[0] == null));
      if (column) { if (v.length === t.length) named[k] = f64(v); } else scalars[k] = v;
    }
    axes[name] = { ...scalars, n: t.length, series: t.length ? decimateColumns(t, named, BUCKETS) : null };
  }
  const errors = r.errors instanceof Map ? Object.fromEntries(r.errors) : (r.errors || {});
  return { dt_s: r.dt_s ?? null, errors, options: r.options ?? null, axes };
}
