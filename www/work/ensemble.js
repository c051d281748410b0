// Worker side of the ensemble (issue 13; imported by worker.js; no DOM here): several logs of one
// receiver pooled.
//
// ensembleGroups(core, readSummary, files, options): every chosen File read (readSummary: its
// Summary through LogReader) and grouped by sampling interval by the core's rateGroups:
// [{ logs: [index, …], interval_s }], in the order of their first logs.
// ensembleDisplay(core, files, options): the core's analyzeEnsemble of the files (one rate group)
// with the Identification view's options, in the shape of identifyDisplay's value (work/identify.js)
// plus the `ensemble` block; no simulation beside the data (that is drawn for one log).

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
    series: {},
  };
}
