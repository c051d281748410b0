// What the wasm sides of the benchmarks (benches/<name>.mjs, each driven by benches/<name>.py)
// share: pkg/ loaded as the page loads it (web target, simd128, wasm-opt -O3) and the timing of
// repeated calls.
import { readFileSync } from 'node:fs';
import { performance } from 'node:perf_hooks';
import init from '../pkg/gpsnoise.js';

/** Instantiates pkg/gpsnoise_bg.wasm; returns its exports (`memory` among them). */
export const loadWasm = () =>
  init({ module_or_path: readFileSync(new URL('../pkg/gpsnoise_bg.wasm', import.meta.url)) });

/** Calls `run` `repeats` times: { median_s, min_s, last } (`last` is the last call's result). */
export function timeRuns(repeats, run) {
  const times = [];
  let last;
  for (let i = 0; i < repeats; i++) {
    const t = performance.now();
    last = run();
    times.push((performance.now() - t) / 1000);
  }
  times.sort((a, b) => a - b);
  return { median_s: times[Math.floor(times.length / 2)], min_s: times[0], last };
}
