// wasm side of the Kalman benchmark (benches/kalman.py drives it):
// node benches/kalman.mjs FILE [REPEATS] prints one JSON line. FILE holds little-endian f64: all
// z_pos, then all z_vel (written by `cargo bench --bench kalman -- data FILE STEPS`). Each repeat
// is one call of kalman(method, params, z_pos, z_vel, ['p', 'var_p']), including copying the two
// Float64Arrays in and the two out: the columns FilterPy's side keeps per step (x[0], P[0, 0]).
import { readFileSync } from 'node:fs';
import { kalman } from '../pkg/gpsnoise.js';
import { loadWasm, timeRuns } from './common.mjs';

const [file, repeatsArg] = process.argv.slice(2);
const repeats = Number(repeatsArg ?? 7);
await loadWasm();
const buf = readFileSync(file);
const all = new Float64Array(buf.buffer, buf.byteOffset, buf.byteLength / 8);
const steps = all.length / 2;
const zPos = all.subarray(0, steps);
const zVel = all.subarray(steps);
const params = { dt_s: 0.05, q: 1e-6, d: 1e-4, v: 9e-4, psi: 0.999925 };
const COLUMNS = ['p', 'var_p'];
const out = {};
for (const method of ['hybrid', 'bryson-henrikson', 'augmented', 'naive']) {
  const { median_s, last } = timeRuns(repeats, () => kalman(method, params, zPos, zVel, COLUMNS));
  const key = method.replace('-', '_');
  out[`${key}_median_s`] = median_s;
  out[`${key}_steps_per_s`] = steps / median_s;
  if (method === 'hybrid') {
    out.hybrid_last_p = last.p[steps - 1];
    out.hybrid_last_var_p = last.var_p[steps - 1];
  }
}
console.log(JSON.stringify({ steps, repeats, ...out }));
