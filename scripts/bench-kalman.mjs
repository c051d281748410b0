// wasm side of the Kalman benchmark (scripts/bench_kalman.py drives it):
// node scripts/bench-kalman.mjs FILE [REPEATS] prints one JSON line. The wasm is pkg/ as the
// page loads it (web target, simd128, wasm-opt -O3). FILE holds little-endian f64: all z_pos,
// then all z_vel (written by `cargo bench --bench kalman -- data FILE STEPS`). Each repeat is
// one call of kalman('hybrid', params, z_pos, z_vel), including copying the two Float64Arrays
// in and the six out.
import { readFileSync } from 'node:fs';
import { performance } from 'node:perf_hooks';
import init, { kalman } from '../pkg/gpsnoise.js';

const [file, repeatsArg] = process.argv.slice(2);
const repeats = Number(repeatsArg ?? 7);
await init({ module_or_path: readFileSync(new URL('../pkg/gpsnoise_bg.wasm', import.meta.url)) });
const buf = readFileSync(file);
const all = new Float64Array(buf.buffer, buf.byteOffset, buf.byteLength / 8);
const steps = all.length / 2;
const zPos = all.subarray(0, steps);
const zVel = all.subarray(steps);
const params = { dt_s: 0.05, q: 1e-6, d: 1e-4, v: 9e-4, psi: 0.999925 };
const out = {};
for (const method of ['hybrid', 'bryson-henrikson', 'augmented', 'naive']) {
  const times = [];
  let res;
  for (let i = 0; i < repeats; i++) {
    const t = performance.now();
    res = kalman(method, params, zPos, zVel);
    times.push((performance.now() - t) / 1000);
  }
  times.sort((a, b) => a - b);
  const key = method.replace('-', '_');
  out[`${key}_median_s`] = times[Math.floor(times.length / 2)];
  out[`${key}_steps_per_s`] = steps / out[`${key}_median_s`];
  if (method === 'hybrid') {
    out.hybrid_last_p = res.p[steps - 1];
    out.hybrid_last_var_p = res.var_p[steps - 1];
  }
}
console.log(JSON.stringify({ steps, repeats, ...out }));
