// wasm side of the analyze benchmark (scripts/bench_analyze.py drives it):
// node scripts/bench-analyze.mjs FILE [REPEATS] prints one JSON line. The wasm is pkg/ as the page
// loads it (web target, simd128, wasm-opt -O3). Each run is analyze(bytes) on the whole file as
// one Uint8Array (read, epochs, North/East/Up, spectra, fits, Bode, simulations, velocity noise),
// end to end; the file is read from disk once, before the runs. One warm-up run is not timed.
import { readFileSync } from 'node:fs';
import { performance } from 'node:perf_hooks';
import init, { analyze } from '../pkg/gpsnoise.js';

const [file, repeatsArg] = process.argv.slice(2);
const repeats = Number(repeatsArg ?? 5);
const wasm = await init({ module_or_path: readFileSync(new URL('../pkg/gpsnoise_bg.wasm', import.meta.url)) });
const bytes = new Uint8Array(readFileSync(file));
const memBefore = wasm.memory.buffer.byteLength;
let res = analyze(bytes);
const times = [];
for (let i = 0; i < repeats; i++) {
  const t = performance.now();
  res = analyze(bytes);
  times.push((performance.now() - t) / 1000);
}
times.sort((a, b) => a - b);
// What the Python side checks against: the selected model and the first-order fit per axis.
const fits = {};
for (const [axis, f] of Object.entries(res.fits ?? {})) {
  fits[axis] = { selected: f.selected, gm1: f.gm1 ?? null, gm2: f.gm2 ?? null, n_bins: f.bins?.y?.length ?? null };
}
const velocity = {};
for (const [axis, v] of Object.entries(res.velocity_noise ?? {})) velocity[axis] = v;
console.log(JSON.stringify({
  median_s: times[Math.floor(times.length / 2)], min_s: times[0], repeats,
  fixed_epochs: res.summary?.fixed_epochs ?? null, dt_s: res.dt_s ?? null,
  bytes: bytes.length, wasm_memory_bytes: wasm.memory.buffer.byteLength, wasm_memory_start_bytes: memBefore,
  fits, velocity_noise: velocity, errors: res.errors ?? {},
}));
