#!/usr/bin/env python3
"""Batch benchmark: a directory of daily logs summarised at once. `gpsnoise summary FILE…
--jsonl` (native, all cores, std::thread::scope) against the same CLI one file at a time
(`gpsnoise summary FILE --json` per file, one after the other: the peer) and the wasm reader in
Node over the same files in turn (benches/batch.mjs: the page reads its files one at a time in
its one worker), in the same run.

    python3 benches/batch.py [--quick] [--json]   (after scripts/build.sh)

Prints a Markdown table for BENCHMARKS.md and writes bench-out/batch.json; with --json, one JSON
line for benches/run.py instead of the table. --quick summarises 4 logs of 6 minutes, once.
Every side must have read the same fixed epochs of every file.
"""
import json
import os
import statistics
import subprocess
import time

import common

FILES, HOURS, RATE_HZ = 16, 1, 5


def make_logs(n, hours):
    paths = []
    for seed in range(1, n + 1):
        p = os.path.join(common.OUT, f"batch_{hours:g}h_{RATE_HZ}hz_{seed}.nmea")
        if not os.path.exists(p):
            with open(p, "wb") as f:
                subprocess.run([common.CLI, "simulate", "--hours", str(hours), "--rate", str(RATE_HZ), "--seed", str(seed)],
                               check=True, stdout=f)
        paths.append(p)
    return paths


def timed(runs, f):
    ts, last = [], None
    for _ in range(runs):
        t = time.perf_counter()
        last = f()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts), last


def main():
    a = common.arguments(__doc__)
    n, hours = (4, 0.1) if a.quick else (FILES, HOURS)
    runs = 1 if a.quick else 5
    paths = make_logs(n, hours)
    size = sum(os.path.getsize(p) for p in paths)

    def one_at_a_time():
        return [json.loads(common.sh(common.CLI, "summary", p, "--json"))["fixed_epochs"] for p in paths]

    def batch():
        lines = common.sh(common.CLI, "summary", *paths, "--jsonl").decode().splitlines()
        docs = [json.loads(line) for line in lines]
        assert [d["file"] for d in docs] == paths, "--jsonl changed the order"
        return [d["summary"]["fixed_epochs"] for d in docs]

    peer_s, peer_fixed = timed(runs, one_at_a_time)
    native_s, native_fixed = timed(runs, batch)
    wasm = common.wasm("batch", str(runs), *paths)
    assert peer_fixed == native_fixed == wasm["fixed_epochs"], (peer_fixed, native_fixed, wasm["fixed_epochs"])
    res = {
        "files": n, "bytes": size, "cores": os.cpu_count(),
        "one_at_a_time_median_s": peer_s, "jsonl_median_s": native_s, "wasm_median_s": wasm["median_s"],
        "jsonl_vs_one_at_a_time": peer_s / native_s,
        "machine": common.machine(),
    }
    with open(os.path.join(common.OUT, "batch.json"), "w") as f:
        json.dump(res, f, indent=1)
    mb = size / 1e6
    if a.json:
        row = common.row(f"batch: summary of {n} logs, {mb:.0f} MB ({hours:g} h at {RATE_HZ} Hz each)",
                         "the CLI one file at a time", peer_s, wasm["median_s"], native_s)
        common.emit("batch", [row], res["machine"], **{k: v for k, v in res.items() if k != "machine"})
        return 0
    print(f"{n} files, {mb:.1f} MB in all ({hours:g} h at {RATE_HZ} Hz each, GGA+RMC). {res['machine']}.\n")
    print("| what | median time | throughput | vs one at a time |")
    print("|---|---|---|---|")
    print(f"| `gpsnoise summary FILE --json`, one file at a time ({runs} runs) | {peer_s:.3f} s | {mb / peer_s:.0f} MB/s | 1× |")
    print(f"| wasm LogReader in Node, one file at a time ({runs} runs) | {wasm['median_s']:.3f} s | {mb / wasm['median_s']:.0f} MB/s | {peer_s / wasm['median_s']:.2f}× |")
    print(f"| `gpsnoise summary FILE… --jsonl`, {os.cpu_count()} cores ({runs} runs) | {native_s:.3f} s | {mb / native_s:.0f} MB/s | {res['jsonl_vs_one_at_a_time']:.2f}× |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
