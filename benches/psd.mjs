// wasm side of the Welch PSD benchmark (benches/psd.py drives it):
// node benches/psd.mjs FILE [REPEATS] [OUT_PREFIX] reads FILE (raw little-endian f64,
// dt = 0.05 s) and times psd() with Hann, nperseg 65536, overlap 0.5, mean removal (the same work
// as scipy.signal.welch in the driver; no log bins) after one warm-up call; prints one JSON line.
// The file read is not timed; the call includes copying the Float64Array into wasm memory and
// building the result object. With OUT_PREFIX it writes the last result as OUT_PREFIX.omega.f64
// and OUT_PREFIX.psd.f64.
import { readFileSync, writeFileSync } from 'node:fs';
import { psd } from '../pkg/gpsnoise.js';
import { loadWasm, timeRuns } from './common.mjs';

const DT_S = 0.05;
const OPTIONS = { nperseg: 65536, overlap: 0.5, window: 'hann', detrend: 'mean', bins_per_decade: 0 };

const [file, repeatsArg, outPrefix] = process.argv.slice(2);
const repeats = Number(repeatsArg ?? 7);
const wasm = await loadWasm();
const buf = readFileSync(file);
const x = new Float64Array(buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength));
psd(x, DT_S, OPTIONS); // warm-up
const { median_s, min_s, last } = timeRuns(repeats, () => psd(x, DT_S, OPTIONS));
const asF64 = (a) => (a instanceof Float64Array ? a : Float64Array.from(a));
if (outPrefix) {
  const bytes = (a) => new Uint8Array(a.buffer, a.byteOffset, a.byteLength);
  writeFileSync(`${outPrefix}.omega.f64`, bytes(asF64(last.omega_rad_s)));
  writeFileSync(`${outPrefix}.psd.f64`, bytes(asF64(last.psd)));
}
console.log(JSON.stringify({
  median_s, min_s, repeats, n: x.length,
  n_segments: last.n_segments, bins: last.psd.length, wasm_memory_bytes: wasm.memory.buffer.byteLength,
}));
