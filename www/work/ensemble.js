// Worker side of the ensemble (issue 13; imported by worker.js; no DOM here): several logs of one
// receiver pooled.
//
// ensembleGroups(core, readSummary, files, options): every chosen File read (readSummary: its
// Summary through LogReader) and grouped by sampling interval by the core's rateGroups:
// [{ logs: [index, …], interval_s }], in the order of their first logs.
// ensembleDisplay(core, files, options): the core's analyzeEnsemble of the files (one rate group)
// with the Identification view's options, in the shape of identifyDisplay's value (work/identify.js)
// plus the `ensemble` block; no simulation beside the data (that is drawn for one log).
// ensembleSpectra(core, files, read, kind, axes, options): the core's spectraEnsemble (kind 'psd',
// 'allan' or 'acf': every log's segments, runs or lags in one estimate) of the series columns
// `axes` (e.g. 'north_m'), in the shape of the per-axis jobs' value: { dt_s, results: { key: … } }.

const bytesOf = async (files, stillCurrent) => {
  const out = [];
  for (const f of files) {
    out.push(new Uint8Array(await f.arrayBuffer()));
    if (!stillCurrent()) return null;
  }
  return out;
};

export async function ensembleGroups(core, readSummary, files, options, stillCurrent) {
  const bytes = await bytesOf(files, stillCurrent);
  if (!bytes) return null;
  const intervals = bytes.map((b) => readSummary(b, options).interval_s ?? null);
  return core('rateGroups', intervals).map((logs) => ({ logs, interval_s: intervals[logs[0]] }));
}

/** The core's axis name of each series column. */
const AXIS_NAMES = {
  north_m: 'north', east_m: 'east', up_m: 'up', vel_north_mps: 'vel-north', vel_east_mps: 'vel-east', vel_up_mps: 'vel-up',
};

export async function ensembleSpectra(core, files, read, kind, axes, options, stillCurrent) {
  const keys = (axes || []).filter((k) => AXIS_NAMES[k]);
  const bytes = await bytesOf(files, stillCurrent);
  if (!bytes) return null;
  const r = core('spectraEnsemble', bytes, files.map((f) => f.name), read, kind, keys.map((k) => AXIS_NAMES[k]), options);
  const results = Object.fromEntries(keys.map((k) => [k, r[AXIS_NAMES[k]]]));
  return { dt_s: Object.values(results).find((v) => v?.dt_s > 0)?.dt_s ?? null, results };
}

export async function ensembleDisplay(core, files, options, stillCurrent) {
  const bytes = await bytesOf(files, stillCurrent);
  if (!bytes) return null;
  const a = core('analyzeEnsemble', bytes, files.map((f) => f.name), options);
  return {
    dt_s: a.dt_s ?? null,
    fits: a.fits || {},
    velocity_noise: a.velocity_noise || {},
    errors: a.errors || {},
    ensemble: a.ensemble,
    series: Object.fromEntries(Object.keys(a.fits || {}).map((axis) => [axis, { error: 'the simulation beside the data is drawn for one log, and an ensemble is several' }])),
  };
}
