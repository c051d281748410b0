// wasm side of the reading benchmark (scripts/bench_read.py drives it):
// node scripts/bench-read.mjs FILE [REPEATS] prints one JSON line. The wasm is pkg/ as the page
// loads it (web target, simd128, wasm-opt -O3); the file is fed in 1 MiB chunks as the page's
// worker does, and finish() builds the summary and the Float64Array series.
import { readFileSync } from 'node:fs';
import { performance } from 'node:perf_hooks';
import init, { LogReader } from '../pkg/gpsnoise.js';

const [file, repeatsArg] = process.argv.slice(2);
const repeats = Number(repeatsArg ?? 15);
const wasm = await init({ module_or_path: readFileSync(new URL('../pkg/gpsnoise_bg.wasm', import.meta.url)) });
const bytes = new Uint8Array(readFileSync(file));
const memBefore = wasm.memory.buffer.byteLength;
const times = [];
let fixed = 0;
for (let i = 0; i < repeats; i++) {
  const t = performance.now();
  const r = new LogReader();
  for (let off = 0; off < bytes.length; off += 1 << 20) r.feed(bytes.subarray(off, off + (1 << 20)));
  const res = r.finish();
  r.free();
  times.push((performance.now() - t) / 1000);
  fixed = res.summary.fixed_epochs;
}
times.sort((a, b) => a - b);
console.log(JSON.stringify({
  median_s: times[Math.floor(times.length / 2)], min_s: times[0], repeats, fixed_epochs: fixed,
  bytes: bytes.length, wasm_memory_bytes: wasm.memory.buffer.byteLength, wasm_memory_start_bytes: memBefore,
}));
