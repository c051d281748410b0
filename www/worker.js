// GPS Noise Lab worker (module worker). Loads the WebAssembly core once and does all the work off
// the main thread: reads a File in ~1 MiB slices into LogReader.feed, posts progress, and returns the
// Summary and the per-epoch Series (Float64Arrays, transferred, not copied). It keeps the last log
// (work/log.js: its series, each axis placed on its regular time grid once, NaN in gaps, and where
// its bytes come from) so that the views' computations on it run here without the page sending it
// back. The jobs of the views are in work/ (identify.js, kalman.js).
//
// Messages in:  { type: 'run', id, source: { kind: 'file', file, truth?: { file, options } } | { kind: 'sample', params }, options }
//                 (truth: a ground truth the errors are against, read once by work/truth.js)
//               { type: 'truthFormats', id, channel, files: [File, …] } (the core's format of each: 'nmea' | 'rtklib_pos' | 'csv')
//               { type: 'psd'|'allan'|'acf', id, channel, log_id, axes: ['north_m', …], options }
//                 (or, for several logs pooled, files: [File, …] and read: the reading options instead of log_id)
//               { type: 'plan', id, channel, options (object or array of objects) }
//               { type: 'planFigure'|'planMonteCarlo', id, channel, options }
//               { type: 'paperSim'|'paperSimCsv', id, channel, options } (Teaching view and its CSV export; work/kalman.js)
//               { type: 'filterLog'|'filterLogCsv', id, channel, log_id, options } (Filter view and its CSV, on the last log's bytes;
//                 work/kalman.js)
//               { type: 'identify', id, channel, log_id, options } (Identification view: analyze() on the
//                 last log's bytes, with the real and simulated series; work/identify.js)
//               { type: 'compare', id, channel, files: [File, …], options } (Compare view: the core's compare()
//                 of several logs, with each log's PSD and Allan deviation per position axis; work/compare.js)
//               { type: 'rateGroups', id, channel, files: [File, …], options } (the chosen logs grouped by sampling
//                 interval: [{ logs: [index, …], interval_s }]; work/ensemble.js)
//               { type: 'ensemble', id, channel, files: [File, …], options } (Identification of several logs of one
//                 rate group pooled: the core's analyzeEnsemble with the run's reading options and the view's)
// Messages out: { type: 'ready', version, table2 } (table2: the core's table2()) | { type: 'fatal', message }
//               { type: 'progress', id, phase: 'generating'|'truth'|'reading'|'finishing', loaded, total }
//               { type: 'result', id, summary, series, epochs, track?, meta } (run; meta.log_id = the run's id;
//                 against a truth, track: the core's TruthTrack and meta.truth its describe())
//               { type: 'result', id, value } (the others; big arrays as transferred Float64Arrays)
//               { type: 'error', id, message, stale? } (stale: the log it was about is no longer the last)
// A job superseded by a newer one of its channel before it starts is dropped without a reply (the
// page has already let go of it).

import { teachingCsv, teachingSim, filterLogDisplay } from './work/kalman.js';
import { identifyDisplay } from './work/identify.js';
import { compareDisplay } from './work/compare.js';
import { ensembleGroups, ensembleDisplay, ensembleSpectra } from './work/ensemble.js';
import { LastLog, SERIES_KEYS, AXIS_KEYS } from './work/log.js';
import { plain, pack, packSeries } from './work/transfer.js';
import { TruthCache, againstTruth, formats } from './work/truth.js';

const CHUNK = 1 << 20; // 1 MiB
// The largest log the page reads (issue 14, BENCHMARKS.md "Memory"). The densest logs (GGA+RMC,
// about 150 bytes an epoch) cost the tab about 580 bytes an epoch at the peak, 3.7 bytes per byte
// of log (the wasm memory's high-water mark of the epochs, series and grids, which never shrinks;
// the grids here; the page's columns and charts): 500 MB of log is about 1.9 GB besides the page
// itself, inside Chromium's 4 GB a renderer and wasm32's 4 GiB with room to spare. Larger logs are
// refused before reading; the CLI streams any size.
const MAX_LOG_BYTES = 500e6;
// The per-epoch columns the Log view draws (its quality charts); the whole table comes from the
// core again when the view exports it (seriesCsv, seriesJson).
const DRAWN_EPOCH_COLUMNS = ['satellites_used', 'hdop', 'vdop', 'pdop', 'cn0_mean_dbhz'];
const PROGRESS_EVERY_MS = 50;
const MIN_SAMPLES = 16;

let wasm = null;
let latestJob = 0;
let sampleCache = null; // { key, bytes }
let last = null; // the last log (LastLog), null while one is being read
const truths = new TruthCache(); // the last ground truth read
const latestByChannel = new Map();

class Cancelled extends Error {}

const post = (msg, transfer) => self.postMessage(msg, transfer || []);

/** Is `msg` still the newest job of its channel? */
const newest = (msg) => latestByChannel.get(msg.channel || msg.type) === msg.id;

const errorText = (e) => {
  if (e == null) return 'unknown error';
  if (typeof e === 'string') return e;
  const m = e.message || String(e);
  return e.name && e.name !== 'Error' && !m.startsWith(e.name) ? `${e.name}: ${m}` : m;
};

const ready = (async () => {
  try {
    const mod = await import('./pkg/gpsnoise.js');
    await mod.default({ module_or_path: new URL('./pkg/gpsnoise_bg.wasm', import.meta.url) });
    wasm = mod;
    post({ type: 'ready', version: safeVersion(mod), table2: mod.table2() });
  } catch (e) {
    const message = `The WebAssembly core could not be loaded (${errorText(e)}).`;
    post({ type: 'fatal', message });
    throw e;
  }
})();
ready.catch(() => {}); // reported above; keep it from becoming an unhandled rejection

function safeVersion(mod) {
  try { return String(mod.version()); } catch { return 'unknown'; }
}

const HANDLERS = {
  run: (msg) => run(msg),
  psd: (msg) => spectra(msg, 'psd'),
  allan: (msg) => spectra(msg, 'allan'),
  acf: (msg) => spectra(msg, 'acf'),
  plan: (msg) => reply(msg, Array.isArray(msg.options)
    ? msg.options.map((o) => { try { return callCore('plan', clean(o)); } catch (e) { return { error: errorText(e) }; } })
    : callCore('plan', clean(msg.options))),
  planLog: (msg) => perAxis(msg, 'planLog'),
  planFigure: (msg) => reply(msg, callCore('planFigure', clean(msg.options))),
  planMonteCarlo: (msg) => reply(msg, callCore('planMonteCarlo', clean(msg.options))),
  paperSim: (msg) => reply(msg, teachingSim(callCore, clean(msg.options))),
  paperSimCsv: (msg) => reply(msg, teachingCsv(callCore, clean(msg.options))),
  // Jobs on the last log's bytes (Filter, Identification).
  filterLog: (msg) => onLogBytes(msg, 'filter', (bytes, options, core) => filterLogDisplay(core, bytes, options)),
  filterLogCsv: (msg) => onLogBytes(msg, 'filter', (bytes, options, core) => core('filterLogCsv', bytes, options)),
  compare: (msg) => onFiles(msg, (files, options, current) => compareDisplay(callCore, readLog, files, options, current)),
  rateGroups: (msg) => onFiles(msg, (files, options, current) => ensembleGroups(callCore, (b, o) => readLog(b, o).summary, files, options, current)),
  ensemble: (msg) => onFiles(msg, (files, options, current) => ensembleDisplay(callCore, files, options, current)),
  seriesCsv: (msg) => onLogBytes(msg, 'export', (bytes, options, core) => core('seriesCsv', bytes, options)),
  seriesJson: (msg) => onLogBytes(msg, 'export', (bytes, options, core) => core('seriesJson', bytes, options)),
  // Never sent by the page: tests/e2e/memory.test.mjs posts it to check that a failure of the
  // core (a panic, a failed allocation: both trap) leaves the page usable.
  testFault: (msg) => reply(msg, callCore('testFault', msg.kind)),
  identify: (msg) => onLogBytes(msg, 'identification', (bytes, options, core) => identifyDisplay(core, bytes, options, (axis) => last.grid(`${axis}_m`))),
  truthFormats: async (msg) => reply(msg, await formats(wasm, msg.files || [])),
};

self.addEventListener('message', async (ev) => {
  const msg = ev.data || {};
  const handler = HANDLERS[msg.type];
  if (!handler) return;
  const channel = msg.channel || msg.type;
  latestByChannel.set(channel, msg.id);
  if (msg.type === 'run') latestJob = msg.id;
  try {
    await ready;
  } catch {
    post({ type: 'error', id: msg.id, message: 'The WebAssembly core is not available.' });
    return;
  }
  if (msg.type !== 'run') {
    // Let queued messages in first: a newer job of this channel makes this one moot.
    await yieldToEvents();
    if (!newest(msg)) return;
  }
  try {
    await handler(msg);
  } catch (e) {
    if (e instanceof Cancelled) return;
    // After a trap or an exhausted memory this worker's core is unusable: the page replaces it.
    const broken = e instanceof WebAssembly.RuntimeError || e instanceof RangeError;
    post({ type: 'error', id: msg.id, message: describeFailure(e), ...(broken ? { restart: true } : {}) });
  }
});

function describeFailure(e) {
  if (e instanceof WebAssembly.RuntimeError) {
    return `Internal error in the WebAssembly core (${errorText(e)}): a bug or too little memory for this log. The core has been restarted; if it happens again with this log, report it, or use the command line (gpsnoise).`;
  }
  if (e instanceof RangeError) {
    return `Out of memory (${errorText(e)}). The core has been restarted; for a log this large use the command line (gpsnoise summary FILE streams any size).`;
  }
  if (e && e.name === 'NotReadableError') {
    return `The file could not be read (${errorText(e)}). It may have been moved or changed while reading.`;
  }
  return errorText(e);
}

function checkCurrent(id) {
  if (id !== latestJob) throw new Cancelled();
}

// Let queued messages (a newer job) in between chunks of in-memory data.
const yieldToEvents = () => new Promise((resolve) => setTimeout(resolve, 0));

function sampleBytes(id, params) {
  const p = { hours: 24, rate_hz: 1, seed: 1, ...(params || {}) };
  const key = JSON.stringify(p);
  if (sampleCache?.key === key) return sampleCache.bytes;
  post({ type: 'progress', id, phase: 'generating', loaded: 0, total: 0 });
  const bytes = wasm.simulateLog(p);
  sampleCache = { key, bytes };
  return bytes;
}

async function run({ id, source, options }) {
  const started = performance.now();
  let total, read, name;
  if (source?.kind === 'file') {
    const file = source.file;
    total = file.size;
    name = file.name;
    refuseTooLarge(file);
    read = async (offset) => new Uint8Array(await file.slice(offset, Math.min(total, offset + CHUNK)).arrayBuffer());
  } else if (source?.kind === 'sample') {
    const bytes = sampleBytes(id, source.params);
    checkCurrent(id);
    total = bytes.length;
    name = 'sample';
    read = async (offset) => { await yieldToEvents(); return bytes.subarray(offset, Math.min(total, offset + CHUNK)); };
  } else {
    throw new Error('Nothing to read.');
  }

  last = null; // the series are about to change
  let truth = null;
  if (source.truth) {
    const t = source.truth;
    refuseTooLarge(t.file);
    post({ type: 'progress', id, phase: 'truth', loaded: 0, total: t.file.size });
    truth = await truths.get(wasm, t.file, clean(t.options), (loaded) => post({ type: 'progress', id, phase: 'truth', loaded, total: t.file.size }), () => checkCurrent(id));
  } else {
    truths.drop();
  }
  const reader = new wasm.LogReader(options || undefined);
  try {
    reader.epochColumns(DRAWN_EPOCH_COLUMNS);
    reader.expectBytes(total);
    if (truth) reader.setTruth(truth);
    let offset = 0;
    let lastPost = 0;
    post({ type: 'progress', id, phase: 'reading', loaded: 0, total });
    while (offset < total) {
      const chunk = await read(offset);
      checkCurrent(id);
      if (chunk.length === 0) throw new Error('The file ended sooner than its size said; it may have changed while reading.');
      reader.feed(chunk);
      offset += chunk.length;
      const now = performance.now();
      if (now - lastPost >= PROGRESS_EVERY_MS || offset >= total) {
        lastPost = now;
        post({ type: 'progress', id, phase: 'reading', loaded: offset, total });
      }
    }
    post({ type: 'progress', id, phase: 'finishing', loaded: total, total });
    const out = reader.finish();
    const summary = plain(out.summary);
    last = new LastLog(callCore, id, summary, out.series, { kind: source.kind, file: source.file, params: source.params, options, truth });
    const grids = last.gridFacts();
    // The columns go to the page (transferred, not copied); the worker keeps the grids.
    last.dropColumns();
    const { series, transfer } = packSeries(out.series, SERIES_KEYS);
    const epochs = pack(out.epochs, transfer);
    const track = out.track ? pack(out.track, transfer) : null;
    post({
      type: 'result', id, summary, series, epochs, track,
      meta: {
        name, bytes: total, kind: source.kind, ms: performance.now() - started, version: safeVersion(wasm), log_id: id, grids,
        truth: truth ? { name: source.truth.file.name, bytes: source.truth.file.size, ...plain(truth.describe()) } : null,
      },
    }, transfer);
  } finally {
    // finish() leaves the reader alive (it takes &mut self): always release its wasm memory.
    try { reader.free(); } catch { /* already freed */ }
  }
}

/** Refuses, before reading it, a log too large for the page's memory (MAX_LOG_BYTES). */
function refuseTooLarge(file) {
  if (file.size <= MAX_LOG_BYTES) return;
  const mb = (b) => `${Math.round(b / 1e6)} MB`;
  throw new Error(`${file.name} is ${mb(file.size)}, more than the ${mb(MAX_LOG_BYTES)} this page can read within its memory (it needs about 3.7 bytes of memory per byte of log). `
    + 'Use the command line, which streams a log of any size: gpsnoise summary FILE (and psd, analyze, filter).');
}

// ---------------------------------------------------------------- jobs on the last log

/** Reply that the log `msg` was about is no longer the last one (the page drops it). */
const stale = (msg, what) => post({ type: 'error', id: msg.id, message: `The log has changed; its ${what} is no longer current.`, stale: true });

/** psd, allan or acf of the last log, or of several chosen logs pooled (`files`, read with `read`). */
const spectra = (msg, fn) => (msg.files
  ? onFiles(msg, (files, options, current) => ensembleSpectra(callCore, files, clean(msg.read), fn, msg.axes, options, current))
  : perAxis(msg, fn));

/** psd, allan or acf of each of the last log's axes on its own grid: { log_id, dt_s, reordered, results: { axis: … } }. */
async function perAxis(msg, fn) {
  const { id, log_id: logId, axes, options } = msg;
  if (last?.logId !== logId) { stale(msg, 'spectra'); return; }
  if (!last.interval_s) {
    post({ type: 'error', id, message: 'This log has no regular sampling interval (fewer than two epochs), so it has no spectrum.' });
    return;
  }
  const results = {};
  const transfer = [];
  const opts = clean(options);
  for (const key of axes || []) {
    if (!AXIS_KEYS.includes(key)) continue;
    await yieldToEvents(); // a newer request or log may be waiting
    if (!newest(msg)) return;
    if (last?.logId !== logId) { stale(msg, 'spectra'); return; }
    const g = last.grid(key);
    if (g.error) { results[key] = { error: g.error }; continue; }
    if (g.finite < MIN_SAMPLES) { results[key] = { empty: true, samples: g.finite }; continue; }
    try {
      results[key] = { ...pack(callCore(fn, g.values, g.dt_s, opts), transfer), off_grid: g.off_grid };
    } catch (e) {
      results[key] = { error: errorText(e) };
    }
  }
  post({ type: 'result', id, value: { log_id: logId, dt_s: last.interval_s, reordered: last.reordered, results } }, transfer);
}

/**
 * A job on the bytes of the last log (its File read again, or the cached sample): the reply is
 * `display(bytes, options, core)`, options being the run's reading options (reference, checksums) and
 * then the view's, `core` the core's functions (against the log's truth when it has one). `what`
 * names the result in the stale message.
 */
async function onLogBytes(msg, what, display) {
  const logId = msg.log_id;
  if (last?.logId !== logId) { stale(msg, what); return; }
  const src = last.source;
  const bytes = src.kind === 'file' ? new Uint8Array(await src.file.arrayBuffer()) : sampleBytes(msg.id, src.params);
  if (last?.logId !== logId) { stale(msg, what); return; }
  if (!newest(msg)) return;
  reply(msg, display(bytes, { ...clean(src.options), ...clean(msg.options) }, againstTruth(callCore, src.truth)));
}

/** A job on several chosen Files (each refused when too large): the reply is `job(files, options, stillCurrent)`. */
async function onFiles(msg, job) {
  const files = msg.files || [];
  files.forEach(refuseTooLarge);
  const value = await job(files, clean(msg.options), () => newest(msg));
  if (value && newest(msg)) reply(msg, value);
}

function reply(msg, value) {
  const transfer = [];
  post({ type: 'result', id: msg.id, value: pack(value, transfer) }, transfer);
}

/** A whole log in memory read through LogReader: { summary, series } (the reader freed). */
function readLog(bytes, options) {
  const reader = new wasm.LogReader(options || undefined);
  try {
    reader.feed(bytes);
    const out = reader.finish();
    return { summary: plain(out.summary), series: out.series };
  } finally {
    try { reader.free(); } catch { /* already freed */ }
  }
}

function callCore(name, ...args) {
  const f = wasm[name];
  if (typeof f !== 'function') throw new Error(`This build of the core has no ${name}() (rebuild the wasm package).`);
  return f(...args);
}

/** Options without undefined, null or empty-string members (so the core's defaults apply). */
function clean(o) {
  if (o == null || typeof o !== 'object') return undefined;
  const out = {};
  for (const [k, v] of Object.entries(o)) if (v !== undefined && v !== null && v !== '') out[k] = v;
  return out;
}
