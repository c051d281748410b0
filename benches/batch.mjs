// wasm side of the batch benchmark (benches/batch.py drives it):
// node benches/batch.mjs REPEATS FILE… prints one JSON line: the files read in turn through
// LogReader in 1 MiB chunks, as the page's one worker reads several dropped files.
import { readFileSync } from 'node:fs';
import { LogReader } from '../pkg/gpsnoise.js';
import { loadWasm, timeRuns } from './common.mjs';

const [repeatsArg, ...files] = process.argv.slice(2);
await loadWasm();
const { median_s, min_s, last } = timeRuns(Number(repeatsArg), () => files.map((file) => {
  const bytes = new Uint8Array(readFileSync(file));
  const r = new LogReader();
  for (let off = 0; off < bytes.length; off += 1 << 20) r.feed(bytes.subarray(off, off + (1 << 20)));
  const res = r.finish();
  r.free();
  return res.summary.fixed_epochs;
}));
console.log(JSON.stringify({ median_s, min_s, repeats: Number(repeatsArg), fixed_epochs: last }));
