// A program of an empty project that installed the packed pkg/ (tests/npm/package.test.mjs copies
// it there): it imports `gpsnoise` as any user would, loads the wasm in Node with initSync, runs
// summarize, psd, analyze and kalman on the inputs of argv[2] (JSON) and prints what they gave,
// with, under `typed`, a result of every function by the name of its declared type (its columns,
// Float64Arrays, as {"$float64array": length}; the test turns them back into Float64Arrays).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import {
  initSync, version, summarize, LogReader, simulateLog, axisOnGrid, psd, allan, acf, plan, planLog, planMonteCarlo, planFigure,
  analyze, fit, table2, kalman, paperSim, filterLog,
} from 'gpsnoise';

initSync({ module: readFileSync(fileURLToPath(import.meta.resolve('gpsnoise/gpsnoise_bg.wasm'))) });

const input = JSON.parse(readFileSync(process.argv[2], 'utf8'));
const spectrum = psd(Float64Array.from(input.white), input.dt_s);
const analysis = analyze(simulateLog(input.sim), { seed: 1 });
const k = input.kalman;
const filtered = Object.fromEntries(['naive', 'hybrid'].map((m) => {
  const f = kalman(m, k.params, Float64Array.from(k.z_pos), Float64Array.from(k.z_vel));
  return [m, { p: [...f.p], var_p: [...f.var_p], is_float64: f.p instanceof Float64Array }];
}));
const bytes = new Uint8Array(readFileSync(input.log));
const summary = summarize(bytes);
const reader = new LogReader();
reader.feed(bytes);
const read = reader.finish();
const white = Float64Array.from(input.white);
const typed = {
  Summary: summary, Series: read.series, AxisGrid: axisOnGrid(read.series.t_s, read.series.north_m, read.summary.interval_s, 'north'),
  Psd: spectrum, Allan: allan(white, input.dt_s), Acf: acf(white, input.dt_s, { max_lag_s: 50 }),
  Analysis: analysis, FitReport: fit(white, input.dt_s), Table2: table2(),
  PsdPlan: plan({ model: 'gm2', zeta: 0.7, omega_n_rad_s: 0.05, eps_b: 0.1, eps_r: 0.2 }),
  BetaPlan: plan({ model: 'gm1', beta_per_s: 0.002, beta_accuracy: 0.1 }),
  MonteCarlo: planMonteCarlo({ beta_per_s: 0.01, record_s: 2000, runs: 5, seed: 1 }), PlanFigure: planFigure(),
  LogPlan: planLog(white, input.dt_s, { beta_per_s: 0.01 }),
  KalmanEstimates: kalman('hybrid', k.params, Float64Array.from(k.z_pos), Float64Array.from(k.z_vel)),
  PaperSim: paperSim({ steps: 50 }), FilterLog: filterLog(bytes),
};
// JSON has no NaN (a standard error not determined, a gap): any number will do for a type check.
const plain = (key, v) => (v instanceof Float64Array ? { $float64array: v.length }
  : typeof v === 'number' && !Number.isFinite(v) ? 0 : v);
process.stdout.write(JSON.stringify({
  version: version(),
  summary,
  psd: { psd: [...spectrum.psd], dt_s: spectrum.dt_s, is_float64: spectrum.psd instanceof Float64Array },
  analysis: { fixed_epochs: analysis.summary.fixed_epochs, axes: Object.keys(analysis.fits).sort(),
    selected: Object.values(analysis.fits).map((f) => f.selected) },
  kalman: filtered,
  typed,
}, plain));
