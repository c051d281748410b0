// wasm side of the reading benchmark (benches/read.py drives it):
// node benches/read.mjs FILE [REPEATS] prints one JSON line. The file is fed in 1 MiB chunks as
// the page's worker does, and finish() builds the summary and the Float64Array series.
import { readFileSync } from 'node:fs';
import { LogReader } from '../pkg/gpsnoise.js';
import { loadWasm, timeRuns } from './common.mjs';

const [file, repeatsArg] = process.argv.slice(2);
const repeats = Number(repeatsArg ?? 15);
const wasm = await loadWasm();
const bytes = new Uint8Array(readFileSync(file));
const memBefore = wasm.memory.buffer.byteLength;
const { median_s, min_s, last } = timeRuns(repeats, () => {
  const r = new LogReader();
  for (let off = 0; off < bytes.length; off += 1 << 20) r.feed(bytes.subarray(off, off + (1 << 20)));
  const res = r.finish();
  r.free();
  return res;
});
console.log(JSON.stringify({
  median_s, min_s, repeats, fixed_epochs: last.summary.fixed_epochs,
  bytes: bytes.length, wasm_memory_bytes: wasm.memory.buffer.byteLength, wasm_memory_start_bytes: memBefore,
}));
