// wasm side of the Welch PSD benchmark (scripts/bench_psd.py drives it):
// node scripts/bench-psd.mjs FILE [REPEATS] [OUT_PREFIX] reads FILE (raw little-endian f64,
// dt = 0.05 s) and times psd() with Hann, nperseg 65536, overlap 0.5, mean removal (the same work
// as scipy.signal.welch in the script; no log bins) after one warm-up call; prints one JSON line. The wasm is
// pkg/ as the page loads it (web target, simd128, wasm-opt -O3). The file read is not timed; the
// call includes copying the Float64Array into wasm memory and building the result object.
// With OUT_PREFIX it writes the last result as OUT_PREFIX.omega.f64 and OUT_PREFIX.psd.f64.
import { readFileSync, writeFileSync } from 'node:fs';
import { performance } from 'node:perf_hooks';
import init, { psd } from '../pkg/gpsnoise.js';

const DT_S = 0.05;
const OPTIONS = { nperseg: 65536, overlap: 0.5, window: 'hann', detrend: 'mean', bins_per_decade: 0 };

const [file, repeatsArg, outPrefix] = process.argv.slice(2);
const repeats = Number(repeatsArg ?? 7);
const wasm = await init({ module_or_path: readFileSync(new URL('../pkg/gpsnoise_bg.wasm', import.meta.url)) });
const buf = readFileSync(file);
const x = new Float64Array(buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength));
let last = psd(x, DT_S, OPTIONS); // warm-up
const times = [];
for (let i = 0; i < repeats; i++) {
  const t = performance.now();
  last = psd(x, DT_S, OPTIONS);
  times.push((performance.now() - t) / 1000);
}
const asF64 = (a) => (a instanceof Float64Array ? a : Float64Array.from(a));
if (outPrefix) {
  const bytes = (a) => new Uint8Array(a.buffer, a.byteOffset, a.byteLength);
  writeFileSync(`${outPrefix}.omega.f64`, bytes(asF64(last.omega_rad_s)));
  writeFileSync(`${outPrefix}.psd.f64`, bytes(asF64(last.psd)));
}
times.sort((a, b) => a - b);
console.log(JSON.stringify({
  median_s: times[Math.floor(times.length / 2)], min_s: times[0], repeats, n: x.length,
  n_segments: last.n_segments, bins: last.psd.length, wasm_memory_bytes: wasm.memory.buffer.byteLength,
}));
