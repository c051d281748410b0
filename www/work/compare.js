// Worker side of the Compare view (imported by worker.js; no DOM here): several logs side by side.
//
// compareDisplay(core, readLog, files, options): every File read whole (its bytes are needed
// twice), the core's compare(bytes[], names, options) (the object of `gpsnoise compare --json`),
// and for each log the PSD and the Allan deviation of each position axis on that log's own grid
// (LastLog.grid: the core's axisOnGrid, as the Spectra view's), with the core's default options,
// so that the page can overlay them. readLog(bytes, options) → { summary, series } (LogReader).

import { LastLog } from './log.js';

const POSITION_KEYS = ['north_m', 'east_m', 'up_m'];
const MIN_SAMPLES = 16;

/** PSD and Allan deviation of one axis' grid `g`, or why there is none. */
function spectraOf(core, g) {
  if (g.error) return { error: g.error };
  if (!g.values || g.finite < MIN_SAMPLES) return { empty: true };
  const one = (fn) => { try { return core(fn, g.values, g.dt_s, undefined); } catch (e) { return { error: e?.message || String(e) }; } };
  return { dt_s: g.dt_s, psd: one('psd'), allan: one('allan') };
}

export async function compareDisplay(core, readLog, files, options, stillCurrent) {
  const bytes = [];
  for (const f of files) {
    bytes.push(new Uint8Array(await f.arrayBuffer()));
    if (!stillCurrent()) return null;
  }
  const names = files.map((f) => f.name);
  const comparison = core('compare', bytes, names, options);
  const logs = bytes.map((b, i) => {
    const { summary, series } = readLog(b, options);
    const log = new LastLog(core, i, summary, series, null);
    return { file: names[i], axes: Object.fromEntries(POSITION_KEYS.map((k) => [k.replace(/_m$/, ''), spectraOf(core, log.grid(k))])) };
  });
  return { comparison, logs };
}
