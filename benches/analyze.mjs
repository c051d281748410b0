// wasm side of the analyze benchmark (benches/analyze.py drives it):
// node benches/analyze.mjs FILE [REPEATS] prints one JSON line. Each run is
// analyze(bytes, {ml: false}) on the whole file as one Uint8Array (read, epochs, North/East/Up,
// spectra, fits, Bode, simulations, velocity noise; no maximum likelihood, which the Python
// pipeline does not do), end to end; the file is read from disk once, before the runs. One
// warm-up run is not timed.
import { readFileSync } from 'node:fs';
import { analyze } from '../pkg/gpsnoise.js';
import { loadWasm, timeRuns } from './common.mjs';

const [file, repeatsArg] = process.argv.slice(2);
const repeats = Number(repeatsArg ?? 5);
const wasm = await loadWasm();
const bytes = new Uint8Array(readFileSync(file));
const memBefore = wasm.memory.buffer.byteLength;
const OPTIONS = { ml: false };
analyze(bytes, OPTIONS); // warm-up
const { median_s, min_s, last: res } = timeRuns(repeats, () => analyze(bytes, OPTIONS));
// What the Python side checks against: the selected model, the first-order fit and the log bins per axis.
const fits = {};
for (const [axis, f] of Object.entries(res.fits ?? {})) {
  fits[axis] = { selected: f.selected, gm1: f.gm1 ?? null, gm2: f.gm2 ?? null, bins: f.bins ? { y: Array.from(f.bins.y) } : null };
}
const velocity = {};
for (const [axis, v] of Object.entries(res.velocity_noise ?? {})) velocity[axis] = v;
console.log(JSON.stringify({
  median_s, min_s, repeats,
  fixed_epochs: res.summary?.fixed_epochs ?? null, dt_s: res.dt_s ?? null,
  bytes: bytes.length, wasm_memory_bytes: wasm.memory.buffer.byteLength, wasm_memory_start_bytes: memBefore,
  fits, velocity_noise: velocity, errors: res.errors ?? {},
}));
