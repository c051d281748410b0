// wasm side of the maximum-likelihood benchmark (benches/ml.rs writes the records, run.py drives
// both): node benches/ml.mjs FILE... [--repeats N] reads each FILE (raw little-endian f64 at
// 1 s, NaN = gap; benches/ml.rs `-- REPEATS HOURS DIR` writes DIR/ml_NAME.f64) and times
// fitMl() on it (all four models, standard errors and Cramér–Rao bounds, as the native side)
// after one warm-up call; prints one JSON line with, per record, the median, n_used, n_gaps,
// evaluations and the selected model (for the check that both sides did the same work).
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { fitMl } from '../pkg/gpsnoise.js';
import { loadWasm, timeRuns } from './common.mjs';

const args = process.argv.slice(2);
const r = args.indexOf('--repeats');
const repeats = r >= 0 ? Number(args[r + 1]) : 3;
const files = args.filter((_, i) => i !== r && i !== r + 1);
await loadWasm();
const out = { repeats };
for (const file of files) {
  const buf = readFileSync(file);
  const x = new Float64Array(buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength));
  fitMl(x, 1.0); // warm-up
  const { median_s, last } = timeRuns(repeats, () => fitMl(x, 1.0));
  out[path.basename(file, '.f64').replace(/^ml_/, '')] = {
    median_s, n_used: last.n_used, n_gaps: last.n_gaps,
    evaluations: last.models.reduce((s, m) => s + m.evaluations, 0), selected: last.selected,
  };
}
console.log(JSON.stringify(out));
