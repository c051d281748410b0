#!/usr/bin/env python3
"""Reading benchmark: a 1-hour 20 Hz GGA+RMC log (made by `gpsnoise simulate`), read, assembled
into epochs and converted to North/East/Up with statistics, natively (benches/read.rs) and in
wasm under Node (benches/read.mjs), against pynmea2 (parse plus reading the fields used) on the
same file, in the same run.

    python3 benches/read.py [--quick] [--json]   (after scripts/build.sh; uses .venv's pynmea2)

Prints a Markdown table for BENCHMARKS.md and writes bench-out/read.json; with --json, one JSON
line for benches/run.py instead of the table. --quick reads a 6-minute log, once on each side.
"""
import json
import os
import resource
import statistics
import subprocess
import time

import pynmea2

import common

HOURS, RATE_HZ = 1, 20


def pynmea2_read(path):
    """Parse every line with pynmea2 and read the fields a summary needs."""
    fixed = 0
    with open(path, "r", encoding="ascii", errors="replace") as f:
        for line in f:
            msg = pynmea2.parse(line.strip(), check=True)
            if msg.sentence_type == "GGA":
                _ = (msg.timestamp, msg.latitude, msg.longitude, msg.gps_qual, msg.altitude, msg.geo_sep)
                fixed += 1
            elif msg.sentence_type == "RMC":
                _ = (msg.timestamp, msg.status, msg.latitude, msg.longitude, msg.spd_over_grnd, msg.true_course, msg.datestamp)
    return fixed


def main():
    a = common.arguments(__doc__)
    hours = 0.1 if a.quick else HOURS
    py_runs, runs = (1, 1) if a.quick else (3, 15)
    epochs = round(hours * 3600 * RATE_HZ)
    path = os.path.join(common.OUT, f"sim_{hours:g}h_{RATE_HZ}hz.nmea")
    common.simulate(path, hours, RATE_HZ)
    size = os.path.getsize(path)

    # Peak memory of the streaming CLI on the file (the first child this process waits for).
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    subprocess.run([common.CLI, "summary", path, "--json"], check=True, stdout=subprocess.DEVNULL)
    cli_peak_kib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    assert cli_peak_kib >= before

    native = common.native("read", path, runs)
    wasm = common.wasm("read", path, runs)
    py_times = []
    for _ in range(py_runs):
        t = time.perf_counter()
        n = pynmea2_read(path)
        py_times.append(time.perf_counter() - t)
    py = statistics.median(py_times)
    assert n == native["fixed_epochs"] == wasm["fixed_epochs"] == epochs, (n, native, wasm)

    res = {
        "file_bytes": size,
        "native_median_s": native["median_s"],
        "wasm_median_s": wasm["median_s"],
        "pynmea2_median_s": py,
        "wasm_vs_pynmea2": py / wasm["median_s"],
        "native_vs_pynmea2": py / native["median_s"],
        "cli_peak_rss_bytes": cli_peak_kib * 1024,
        "wasm_memory_bytes": wasm["wasm_memory_bytes"],
        "machine": common.machine(f"pynmea2 {pynmea2.version}"),
    }
    with open(os.path.join(common.OUT, "read.json"), "w") as f:
        json.dump(res, f, indent=1)
    mb = size / 1e6
    if a.json:
        row = common.row(f"read a {mb:.1f} MB log ({hours:g} h at {RATE_HZ} Hz)", f"pynmea2 {pynmea2.version}",
                         py, wasm["median_s"], native["median_s"])
        common.emit("read", [row], res["machine"],
                    cli_peak_rss_bytes=res["cli_peak_rss_bytes"], wasm_memory_bytes=res["wasm_memory_bytes"])
        return 0
    print(f"File: {mb:.1f} MB, {epochs:,} epochs ({hours:g} h at {RATE_HZ} Hz, GGA+RMC). {res['machine']}.\n")
    print("| what | median time | throughput | vs pynmea2 |")
    print("|---|---|---|---|")
    print(f"| pynmea2 parse + fields ({py_runs} runs) | {py:.3f} s | {mb / py:.1f} MB/s | 1× |")
    print(f"| gpsnoise wasm in Node ({runs} runs) | {wasm['median_s'] * 1e3:.1f} ms | {mb / wasm['median_s']:.0f} MB/s | {res['wasm_vs_pynmea2']:.0f}× |")
    print(f"| gpsnoise native ({runs} runs) | {native['median_s'] * 1e3:.1f} ms | {mb / native['median_s']:.0f} MB/s | {res['native_vs_pynmea2']:.0f}× |")
    print()
    print(f"Peak memory: CLI `gpsnoise summary` max RSS {res['cli_peak_rss_bytes'] / 1e6:.1f} MB "
          f"({res['cli_peak_rss_bytes'] / size:.2f}× the file); wasm linear memory after {runs} reads "
          f"{res['wasm_memory_bytes'] / 1e6:.1f} MB ({res['wasm_memory_bytes'] / size:.2f}× the file).")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
