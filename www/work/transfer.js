// What the worker posts: the core's values as plain data. serde-wasm-bindgen gives Maps for maps,
// BigInts for 64-bit integers and wasm-bindgen classes with getters; postMessage wants plain
// objects, and the long numeric columns go as Float64Arrays whose buffers are transferred.

import { f64 } from '../charts/series.js';

/** The [key, value] pairs of a Map, a plain object, or a wasm-bindgen object (getters on its prototype). */
function entriesOf(v) {
  if (v instanceof Map) return [...v.entries()];
  const own = Object.entries(v);
  if (own.length || Object.getPrototypeOf(v) === Object.prototype) return own;
  return Object.getOwnPropertyNames(Object.getPrototypeOf(v))
    .filter((k) => k !== 'constructor' && k !== 'free' && typeof v[k] !== 'function')
    .map((k) => [k, v[k]]);
}

/** Deep plain JSON-like data (the Summary): Maps → objects, BigInt → Number, typed arrays → arrays; a JSON string is parsed. */
export function plain(v) {
  if (typeof v === 'string') {
    try { return JSON.parse(v); } catch { return v; }
  }
  return plainValue(v);
}

function plainValue(v) {
  if (v == null) return null;
  if (typeof v === 'bigint') return Number(v);
  if (typeof v !== 'object') return v;
  if (ArrayBuffer.isView(v)) return Array.from(v);
  if (Array.isArray(v)) return v.map(plainValue);
  return Object.fromEntries(entriesOf(v).map(([k, x]) => [k, plainValue(x)]));
}

/**
 * Plain data for postMessage: Maps and wasm-bindgen objects → objects, BigInt → Number, numeric
 * arrays (typed, or plain ones of 8 or more numbers) → own Float64Arrays whose buffers go into
 * `transfer`.
 */
export function pack(v, transfer) {
  if (v == null) return null;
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
    if (v.length >= 8 && v.every((x) => x == null || typeof x === 'number')) return pack(f64(v), transfer);
    return v.map((x) => pack(x, transfer));
  }
  return Object.fromEntries(entriesOf(v).map(([k, x]) => [k, pack(x, transfer)]));
}

/** The columns `keys` of a LogReader's series as own Float64Arrays (null where absent), to transfer. */
export function packSeries(raw, keys) {
  const src = raw instanceof Map ? Object.fromEntries(raw) : raw;
  const series = {};
  const transfer = [];
  for (const key of keys) series[key] = src?.[key] == null ? null : pack(f64(src[key]), transfer);
  return { series, transfer };
}
