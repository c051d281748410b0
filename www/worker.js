// GPS Noise Lab worker (module worker). Loads the WebAssembly core once and does all the work off
// the main thread: reads a File in ~1 MiB slices into LogReader.feed, posts progress, and returns the
// Summary and the per-epoch Series (Float64Arrays, transferred, not copied). It keeps the last log's
// series (placed on the regular time grid once, NaN in gaps) so that spectra of it are computed here
// without the page sending them back.
//
// Messages in:  { type: 'run', id, source: { kind: 'file', file } | { kind: 'sample', params }, options }
//               { type: 'psd'|'allan'|'acf', id, channel, log_id, axes: ['north_m', …], options }
//               { type: 'plan', id, channel, options (object or array of objects) }
//               { type: 'planFigure'|'planMonteCarlo', id, channel, options }
//               { type: 'paperSim', id, channel, options } (Teaching view; kalman-work.js)
//               { type: 'filterLog', id, channel, log_id, options } (Filter view, on the last log's bytes)
//               { type: 'identify', id, channel, log_id, options } (Identification view: analyze() on the
//                 last log's bytes, with the real and simulated series; identify-work.js)
// Messages out: { type: 'ready', version } | { type: 'fatal', message }
//               { type: 'progress', id, phase: 'generating'|'reading'|'finishing', loaded, total }
//               { type: 'result', id, summary, series, meta } (run; meta.log_id = the run's id)
//               { type: 'result', id, value } (the others; big arrays as transferred Float64Arrays)
//               { type: 'error', id, message }
// A job superseded by a newer one of its channel before it starts is dropped without a reply (the
// page has already let go of it).

import { teachingSim, filterLogDisplay } from './work/kalman.js';
import { identifyDisplay } from './work/identify.js';

const CHUNK = 1 << 20; // 1 MiB
const PROGRESS_EVERY_MS = 50;

let wasm = null;
let latestJob = 0;
let sampleCache = null; // { key, bytes }
let current = null; // the last log: { logId, dt_s, t, cols: { key: Float64Array }, grids: Map }
const latestByChannel = new Map();

class Cancelled extends Error {}

const post = (msg, transfer) => self.postMessage(msg, transfer || []);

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
    post({ type: 'ready', version: safeVersion(mod) });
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
  psd: (msg) => perAxis(msg, 'psd'),
  allan: (msg) => perAxis(msg, 'allan'),
  acf: (msg) => perAxis(msg, 'acf'),
  plan: (msg) => reply(msg, Array.isArray(msg.options)
    ? msg.options.map((o) => { try { return callCore('plan', clean(o)); } catch (e) { return { error: errorText(e) }; } })
    : callCore('plan', clean(msg.options))),
  planFigure: (msg) => reply(msg, callCore('planFigure', clean(msg.options))),
  planMonteCarlo: (msg) => reply(msg, callCore('planMonteCarlo', clean(msg.options))),
  // Kalman filters (Teaching and Filter views): see the section at the end.
  paperSim: (msg) => reply(msg, teachingSim(callCore, clean(msg.options))),
  filterLog: (msg) => filterLogJob(msg),
  // Identification view: see its section at the end.
  identify: (msg) => identifyJob(msg),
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
    if (latestByChannel.get(channel) !== msg.id) return;
  }
  try {
    await handler(msg);
  } catch (e) {
    if (e instanceof Cancelled) return;
    post({ type: 'error', id: msg.id, message: describeFailure(e) });
  }
});

function describeFailure(e) {
  if (e instanceof WebAssembly.RuntimeError) {
    return `Internal error in the WebAssembly core (${errorText(e)}). Please reload the page; if it happens again with this log, report it.`;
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

  current = null; // the series are about to change
  const reader = new wasm.LogReader(options || undefined);
  try {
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
    keepSeries(id, summary, out.series);
    current.source = { kind: source.kind, file: source.file, params: source.params, options }; // for filterLog
    const { series, transfer } = packSeries(out.series);
    post({
      type: 'result', id, summary, series,
      meta: { name, bytes: total, kind: source.kind, ms: performance.now() - started, version: safeVersion(wasm), log_id: id },
    }, transfer);
  } finally {
    // finish() leaves the reader alive (it takes &mut self): always release its wasm memory.
    try { reader.free(); } catch { /* already freed */ }
  }
}

const SERIES_KEYS = ['t_s', 'north_m', 'east_m', 'up_m', 'vel_north_mps', 'vel_east_mps', 'vel_up_mps'];

/** Own, transferable Float64Arrays for each series column (copies views into wasm memory). */
function packSeries(raw) {
  const src = plainShallow(raw);
  const series = {};
  const transfer = [];
  const seen = new Set();
  for (const key of SERIES_KEYS) {
    let a = src?.[key];
    if (a == null) { series[key] = null; continue; }
    if (!(a instanceof Float64Array)) a = Float64Array.from(a, (v) => (v == null ? NaN : Number(v)));
    const owns = a.byteOffset === 0 && a.byteLength === a.buffer.byteLength && a.buffer instanceof ArrayBuffer && !seen.has(a.buffer);
    if (!owns) a = a.slice();
    seen.add(a.buffer);
    transfer.push(a.buffer);
    series[key] = a;
  }
  return { series, transfer };
}

function plainShallow(v) {
  if (v instanceof Map) return Object.fromEntries(v);
  return v;
}

/** Deep-convert Maps (serde-wasm-bindgen's default for maps) and BigInts into plain JSON-like data. */
function plain(v) {
  if (v == null) return v ?? null;
  if (typeof v === 'bigint') return Number(v);
  if (typeof v === 'string') {
    try { return JSON.parse(v); } catch { return v; }
  }
  if (typeof v !== 'object') return v;
  if (ArrayBuffer.isView(v)) return Array.from(v);
  if (Array.isArray(v)) return v.map(plainValue);
  const out = {};
  const entries = v instanceof Map ? v.entries() : Object.entries(v);
  for (const [k, val] of entries) out[k] = plainValue(val);
  // Objects with getters on the prototype (wasm-bindgen classes) have no own entries.
  if (!(v instanceof Map) && Object.keys(out).length === 0 && Object.getPrototypeOf(v) !== Object.prototype) {
    for (const k of Object.getOwnPropertyNames(Object.getPrototypeOf(v))) {
      if (k === 'constructor' || k === 'free' || typeof v[k] === 'function') continue;
      out[k] = plainValue(v[k]);
    }
  }
  return out;
}

function plainValue(v) {
  return typeof v === 'string' ? v : plain(v);
}

// ---------------------------------------------------------------- spectra and the planner

const AXIS_KEYS = SERIES_KEYS.filter((k) => k !== 't_s');

/** Keep our own copy of the log's series (the posted ones are transferred away). */
function keepSeries(logId, summary, raw) {
  const src = plainShallow(raw) || {};
  const cols = {};
  for (const key of SERIES_KEYS) {
    const a = src[key];
    cols[key] = a == null ? null : Float64Array.from(a, (v) => (v == null ? NaN : Number(v)));
  }
  const dt = Number(summary?.interval_s);
  current = { logId, dt_s: dt > 0 ? dt : null, t: cols.t_s, cols, grids: new Map() };
}

/** The series of `key` on the grid k·dt from the first epoch (NaN where an epoch is missing). */
function gridded(key) {
  if (current.grids.has(key)) return current.grids.get(key);
  const x = current.cols[key];
  let g = { x: null, finite: 0 };
  if (x && current.t && current.dt_s) {
    let finite = 0;
    for (let i = 0; i < x.length; i++) if (Number.isFinite(x[i])) finite++;
    if (finite > 0) {
      const [t, xs] = inTimeOrder(current.t, x);
      const on = toF64(callCore('onGrid', t, xs, current.dt_s));
      finite = 0;
      for (let i = 0; i < on.length; i++) if (Number.isFinite(on[i])) finite++;
      g = { x: on, finite };
    }
  }
  current.grids.set(key, g);
  return g;
}

/**
 * The samples in time order. When the log's time went backwards somewhere, the grid starts at the
 * earliest epoch (onGrid places samples from the first one on): reordered, never moved or dropped.
 */
function inTimeOrder(t, x) {
  let ordered = true;
  for (let i = 1; i < t.length && ordered; i++) if (t[i] < t[i - 1]) ordered = false;
  if (ordered) return [t, x];
  current.reordered = true;
  const idx = [];
  for (let i = 0; i < t.length; i++) if (Number.isFinite(t[i])) idx.push(i);
  idx.sort((a, b) => t[a] - t[b] || a - b);
  return [Float64Array.from(idx, (i) => t[i]), Float64Array.from(idx, (i) => x[i])];
}

const MIN_SAMPLES = 16;

async function perAxis(msg, fn) {
  const { id, log_id: logId, axes, options } = msg;
  if (!current || current.logId !== logId) {
    post({ type: 'error', id, message: 'The log has changed; its spectra are no longer current.', stale: true });
    return;
  }
  if (!current.dt_s) {
    post({ type: 'error', id, message: 'This log has no regular sampling interval (fewer than two epochs), so it has no spectrum.' });
    return;
  }
  const results = {};
  const transfer = [];
  const opts = clean(options);
  for (const key of axes || []) {
    if (!AXIS_KEYS.includes(key)) continue;
    await yieldToEvents(); // a newer request or log may be waiting
    if (latestByChannel.get(msg.channel || msg.type) !== id) return;
    if (current?.logId !== logId) {
      post({ type: 'error', id, message: 'The log has changed; its spectra are no longer current.', stale: true });
      return;
    }
    const g = gridded(key);
    if (g.finite < MIN_SAMPLES) { results[key] = { empty: true, samples: g.finite }; continue; }
    try {
      results[key] = pack(callCore(fn, g.x, current.dt_s, opts), transfer);
    } catch (e) {
      results[key] = { error: errorText(e) };
    }
  }
  post({ type: 'result', id, value: { log_id: logId, dt_s: current.dt_s, reordered: !!current.reordered, results } }, transfer);
}

function reply(msg, value) {
  const transfer = [];
  post({ type: 'result', id: msg.id, value: pack(value, transfer) }, transfer);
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

function toF64(a) {
  if (a instanceof Float64Array) return a;
  return Float64Array.from(a, (v) => (v == null ? NaN : Number(v)));
}

/**
 * Plain data for postMessage: Maps and wasm-bindgen objects → objects, BigInt → Number, numeric
 * arrays (typed, or plain ones of 8 or more numbers) → own Float64Arrays whose buffers go into
 * `transfer`.
 */
function pack(v, transfer) {
  if (v == null) return v ?? null;
  if (typeof v === 'bigint') return Number(v);
  if (typeof v !== 'object') return v;
  if (ArrayBuffer.isView(v)) {
    let a = v instanceof Float64Array ? v : Float64Array.from(v);
    const owns = a.byteOffset === 0 && a.byteLength === a.buffer.byteLength && a.buffer instanceof ArrayBuffer && !transfer.includes(a.buffer);
    if (!owns) a = a.slice();
    transfer.push(a.buffer);
    return a;
  }
  if (Array.isArray(v)) {
    if (v.length >= 8 && v.every((x) => x == null || typeof x === 'number')) {
      const a = Float64Array.from(v, (x) => (x == null ? NaN : x));
      transfer.push(a.buffer);
      return a;
    }
    return v.map((x) => pack(x, transfer));
  }
  const out = {};
  const entries = v instanceof Map ? [...v.entries()] : Object.entries(v);
  for (const [k, val] of entries) out[k] = pack(val, transfer);
  if (!(v instanceof Map) && entries.length === 0 && Object.getPrototypeOf(v) !== Object.prototype) {
    for (const k of Object.getOwnPropertyNames(Object.getPrototypeOf(v))) {
      if (k === 'constructor' || k === 'free' || typeof v[k] === 'function') continue;
      out[k] = pack(v[k], transfer);
    }
  }
  return out;
}

// ---------------------------------------------------------------- Kalman filter of the last log

/** filterLog on the bytes of the last log (the File read again, or the cached sample). */
async function filterLogJob(msg) {
  const { id, log_id: logId } = msg;
  const stale = () => post({ type: 'error', id, message: 'The log has changed; its filter is no longer current.', stale: true });
  if (!current || current.logId !== logId || !current.source) { stale(); return; }
  const src = current.source;
  const bytes = src.kind === 'file'
    ? new Uint8Array(await src.file.arrayBuffer())
    : sampleBytes(id, src.params);
  if (current?.logId !== logId) { stale(); return; }
  if (latestByChannel.get(msg.channel || msg.type) !== id) return;
  const opts = { ...clean(src.options), ...clean(msg.options) };
  reply(msg, filterLogDisplay(callCore, bytes, opts));
}

// ---------------------------------------------------------------- Identification of the last log

/** analyze() on the bytes of the last log (the File read again, or the cached sample). */
async function identifyJob(msg) {
  const { id, log_id: logId } = msg;
  const stale = () => post({ type: 'error', id, message: 'The log has changed; its identification is no longer current.', stale: true });
  if (!current || current.logId !== logId || !current.source) { stale(); return; }
  const src = current.source;
  const bytes = src.kind === 'file'
    ? new Uint8Array(await src.file.arrayBuffer())
    : sampleBytes(id, src.params);
  if (current?.logId !== logId) { stale(); return; }
  if (latestByChannel.get(msg.channel || msg.type) !== id) return;
  // The log's reading options (reference, checksums) as in the run, then the view's.
  const opts = { ...clean(src.options), ...clean(msg.options) };
  reply(msg, identifyDisplay(callCore, bytes, opts, (axis) => gridded(`${axis}_m`), current.dt_s));
}
