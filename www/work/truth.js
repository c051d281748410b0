// The worker's ground truth (issue 12): a truth File read by the core's TruthReader in 1 MiB
// slices (like a log), kept while the same file is asked for with the same options, and set on
// every LogReader of the log it goes with. The jobs that read the log's bytes again (Filter,
// Identification) call the Truth's own analyze/filterLog (the CLI's `--truth FILE`). The format
// of a dropped file is told by the core too (`formats`: a TruthReader on its first bytes).

const CHUNK = 1 << 20;
/** Bytes enough for the core's format detection (its first non-empty line). */
const SNIFF_BYTES = 64 << 10;
/** The functions of the core that a Truth has (a log's errors against it). */
const AGAINST = new Set(['analyze', 'filterLog', 'filterLogCsv', 'seriesCsv', 'seriesJson']);

const fileKey = (file, options) => `${file.name}|${file.size}|${file.lastModified}|${JSON.stringify(options || {})}`;

export class TruthCache {
  constructor() { this.key = null; this.truth = null; }

  /**
   * The Truth of `file` read with `options` ({ ignore_checksums?, keep_offsets? }), read once;
   * `progress(loaded, total)` while reading, `check()` between slices (throws to stop).
   */
  async get(wasm, file, options, progress, check) {
    const key = fileKey(file, options);
    if (this.key === key) return this.truth;
    this.drop();
    const reader = new wasm.TruthReader(file.name, options || undefined);
    try {
      for (let offset = 0; offset < file.size;) {
        const chunk = new Uint8Array(await file.slice(offset, Math.min(file.size, offset + CHUNK)).arrayBuffer());
        check();
        if (chunk.length === 0) throw new Error(`The truth ${file.name} ended sooner than its size said; it may have changed while reading.`);
        reader.feed(chunk);
        offset += chunk.length;
        progress(offset, file.size);
      }
      this.truth = reader.finish();
      this.key = key;
      return this.truth;
    } finally {
      try { reader.free(); } catch { /* already freed */ }
    }
  }

  /** Let go of the kept Truth (its wasm memory). */
  drop() {
    try { this.truth?.free(); } catch { /* already freed */ }
    this.truth = null;
    this.key = null;
  }
}

/** `core(name, …args)` with the functions a Truth has called on `truth` (the errors against it). */
export const againstTruth = (core, truth) => (name, ...args) => (truth && AGAINST.has(name) ? truth[name](...args) : core(name, ...args));

/** The format the core tells each file's first bytes to be: 'nmea' | 'rtklib_pos' | 'csv'. */
export async function formats(wasm, files) {
  const out = [];
  for (const file of files) {
    const reader = new wasm.TruthReader(file.name, undefined);
    let truth = null;
    try {
      reader.feed(new Uint8Array(await file.slice(0, SNIFF_BYTES).arrayBuffer()));
      truth = reader.finish();
      out.push(truth.describe().format);
    } finally {
      try { truth?.free(); } catch { /* already freed */ }
      try { reader.free(); } catch { /* already freed */ }
    }
  }
  return out;
}
