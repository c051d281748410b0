// GPS Noise Lab worker (module worker). Loads the WebAssembly core once and does all the work off
// the main thread: reads a File in ~1 MiB slices into LogReader.feed, posts progress, and returns the
// Summary and the per-epoch Series (Float64Arrays, transferred, not copied).
//
// Messages in:  { type: 'run', id, source: { kind: 'file', file } | { kind: 'sample', params }, options }
// Messages out: { type: 'ready', version } | { type: 'fatal', message }
//               { type: 'progress', id, phase: 'generating'|'reading'|'finishing', loaded, total }
//               { type: 'result', id, summary, series, meta } | { type: 'error', id, message }

const CHUNK = 1 << 20; // 1 MiB
const PROGRESS_EVERY_MS = 50;

let wasm = null;
let latestJob = 0;
let sampleCache = null; // { key, bytes }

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

self.addEventListener('message', async (ev) => {
  const msg = ev.data || {};
  if (msg.type !== 'run') return;
  latestJob = msg.id;
  try {
    await ready;
  } catch {
    post({ type: 'error', id: msg.id, message: 'The WebAssembly core is not available.' });
    return;
  }
  try {
    await run(msg);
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
    const { series, transfer } = packSeries(out.series);
    post({
      type: 'result', id, summary, series,
      meta: { name, bytes: total, kind: source.kind, ms: performance.now() - started, version: safeVersion(wasm) },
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
