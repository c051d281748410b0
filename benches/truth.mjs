// wasm side of the truth benchmark (benches/truth.py drives it):
// node benches/truth.mjs LOG REPEATS TRUTH… prints one JSON line. Per truth file (held in
// memory): the median time of reading it (TruthReader, 1 MiB chunks as the page's worker feeds a
// File), of the summary of LOG's bytes against it (truth.summarize: reading LOG, its summary, the
// alignment and the statistics of the errors), and of LOG's summary without it (summarize);
// the alignment is the difference of the last two (it also holds the statistics of the errors
// against the truth, so it bounds the alignment alone from above).
import { readFileSync } from 'node:fs';
import { TruthReader, summarize } from '../pkg/gpsnoise.js';
import { loadWasm, timeRuns } from './common.mjs';

const [logPath, repeatsArg, ...truths] = process.argv.slice(2);
const repeats = Number(repeatsArg);
const wasm = await loadWasm();
const log = new Uint8Array(readFileSync(logPath));
const plain = timeRuns(repeats, () => summarize(log));
const rows = truths.map((file) => {
  const bytes = new Uint8Array(readFileSync(file));
  let truth = null;
  const read = timeRuns(repeats, () => {
    truth?.free();
    const r = new TruthReader(file);
    for (let off = 0; off < bytes.length; off += 1 << 20) r.feed(bytes.subarray(off, off + (1 << 20)));
    truth = r.finish();
    r.free();
    return truth.describe();
  });
  const against = timeRuns(repeats, () => truth.summarize(log));
  truth.free();
  return {
    file, bytes: bytes.length, truth_epochs: read.last.epochs, matched: against.last.truth.matched,
    read_s: read.median_s, read_min_s: read.min_s, summary_s: against.median_s, summary_min_s: against.min_s,
    align_s: against.median_s - plain.median_s,
  };
});
console.log(JSON.stringify({
  repeats, log_summary_s: plain.median_s, log_fixed_epochs: plain.last.fixed_epochs, truths: rows,
  wasm_memory_bytes: wasm.memory.buffer.byteLength,
}));
