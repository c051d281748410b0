// Uses every function of the package with its types (tsc --noEmit --strict must accept it;
// tests/npm/package.test.mjs). Nothing here runs.
import init, {
  initSync, version, summarize, LogReader, simulateLog, onGrid, axisOnGrid, psd, allan, acf, plan, planLog, planMonteCarlo,
  planFigure, analyze, fit, simulateModel, simulateBeside, table2, kalman, paperSim, filterLog,
  type Summary, type Series, type Psd, type Analysis, type AxisAnalysis, type FitReport, type PsdPlan, type BetaPlan,
  type MonteCarlo, type PlanFigure, type LogPlan, type KalmanEstimates, type PaperSim, type FilterLog, type Warning, type AxisModel,
} from 'gpsnoise';

declare const wasm: Uint8Array;
declare const bytes: Uint8Array;

export async function browser(): Promise<void> { await init(); }

export function all(): number[] {
  initSync({ module: wasm });
  const v: string = version();
  const s: Summary = summarize(bytes);
  const s2: Summary = summarize(bytes, { reference: { lat_deg: 37.4, lon_deg: -122.1, height_m: 10 }, ignore_checksums: true });
  const reader = new LogReader();
  reader.feed(bytes);
  const read: { summary: Summary; series: Series } = reader.finish();
  new LogReader({ ignore_checksums: false }).free();
  const sample: Uint8Array = simulateLog();
  simulateLog({ hours: 1, rate_hz: 10, gga_rate_hz: 1, seed: 2, north: { sigma_m: 4, beta_per_s: 0.002 } });

  const g = axisOnGrid(read.series.t_s, read.series.up_m, read.summary.interval_s, 'up');
  const x: Float64Array = g.values;
  const grid: Float64Array = onGrid(read.series.t_s, read.series.north_m, 1);
  const p: Psd = psd(x, g.dt_s);
  psd(x, g.dt_s, { nperseg: 4096, window: 'hann', overlap: 0.5, detrend: 'linear' });
  const a = allan(x, g.dt_s, { taus: 'octave' });
  const c = acf(x, g.dt_s, { max_lag_s: 600 });

  const pp = plan({ model: 'gm1', beta_per_s: 0.002, eps_b: 0.1, eps_r: 0.2 });
  const record: number = pp.record_s;
  const psdPlan = plan({ model: 'gm2', zeta: 0.7, omega_n_rad_s: 0.05, eps_b: 0.1, eps_r: 0.2, at: 'peak' }) as PsdPlan;
  const betaPlan = plan({ model: 'gm1', beta_per_s: 0.002, beta_accuracy: 0.1 }) as BetaPlan;
  const mc: MonteCarlo = planMonteCarlo({ beta_per_s: 0.002, runs: 20, seed: 1 });
  planMonteCarlo();
  const fig: PlanFigure = planFigure({ eps_r: 0.2 });
  const lp: LogPlan = planLog(x, g.dt_s, { eps_r: 0.2, at: 'largest' });
  planLog(x, g.dt_s);

  const an: Analysis = analyze(sample);
  analyze(sample, { seed: 1, psd: { n_segments: 8 }, fit: { model: 'auto', white: null } });
  const up: AxisAnalysis | undefined = an.fits.up;
  const warnings: Warning[] = up?.warnings ?? [];
  const codes: string[] = warnings.map((w) => w.code);
  const f: FitReport = fit(x, g.dt_s, { fit: { model: 'gm1' } });
  const beta: number | undefined = f.fit.gm1?.beta_per_s;
  const model: AxisModel = { sigma_m: 4, beta_per_s: 0.002, white_m: 0.5 };
  const simulated: Float64Array = simulateModel(model, 1, 1000, 1n);
  const beside = up ? simulateBeside(up, x, g.dt_s, BigInt(up.simulation?.seed ?? 1)) : null;
  const t2 = table2();

  const k: KalmanEstimates = kalman('hybrid', { dt_s: 0.05, q: 1e-6, d: 1e-4, v: 9e-4, psi: 0.999925 }, x, x);
  const sim: PaperSim = paperSim({ steps: 100, methods: ['hybrid', 'naive'] });
  paperSim();
  const fl: FilterLog = filterLog(bytes, { q: 1e-4, fit: { model: 'gm1' }, models: { north: { sigma_m: 4, beta_per_s: 0.002 } } });
  filterLog(bytes);

  return [v.length, s.lines, s2.epochs, grid.length, p.psd[0], a.adev[0], c.acf[0], record, psdPlan.W_rad_s,
    betaPlan.record_time_constants, mc.rel_sd, fig.a.sr_zero_s2[0], lp.n_segments_log, codes.length, beta ?? 0, simulated[0],
    beside?.values[0] ?? 0, t2.north.sigma_m, k.p[0], sim.runs.length, fl.axes.north?.rms.filtered_m ?? 0];
}
