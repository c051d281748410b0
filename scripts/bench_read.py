#!/usr/bin/env python3
"""Reading benchmark: a 1-hour 20 Hz GGA+RMC log (made by `gpsnoise simulate`), read, assembled
into epochs and converted to North/East/Up with statistics, natively and in wasm under Node,
against pynmea2 (parse plus reading the fields used) on the same file, in the same run.

    python3 scripts/bench_read.py            (after scripts/build.sh; uses .venv's pynmea2)

Prints a Markdown table for BENCHMARKS.md and writes bench-out/read.json.
"""
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import time

import pynmea2

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "bench-out")
CLI = os.path.join(ROOT, "target", "release", "gpsnoise")


def sh(*args, **kw):
    return subprocess.run(args, check=True, capture_output=True, cwd=ROOT, **kw).stdout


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
    os.makedirs(OUT, exist_ok=True)
    path = os.path.join(OUT, "sim_1h_20hz.nmea")
    with open(path, "wb") as f:
        subprocess.run([CLI, "simulate", "--hours", "1", "--rate", "20", "--seed", "1"], check=True, stdout=f)
    size = os.path.getsize(path)

    # Peak memory of the streaming CLI on the file (the first child this process waits for).
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    subprocess.run([CLI, "summary", path, "--json"], check=True, stdout=subprocess.DEVNULL)
    cli_peak_kib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    assert cli_peak_kib >= before

    native = json.loads(sh("cargo", "bench", "--quiet", "--bench", "read", "--", path, "15"))
    wasm = json.loads(sh("node", "scripts/bench-read.mjs", path, "15"))
    py_times = []
    for _ in range(3):
        t = time.perf_counter()
        n = pynmea2_read(path)
        py_times.append(time.perf_counter() - t)
    py = statistics.median(py_times)
    assert n == native["fixed_epochs"] == wasm["fixed_epochs"] == 72000, (n, native, wasm)

    res = {
        "file_bytes": size,
        "native_median_s": native["median_s"],
        "wasm_median_s": wasm["median_s"],
        "pynmea2_median_s": py,
        "wasm_vs_pynmea2": py / wasm["median_s"],
        "native_vs_pynmea2": py / native["median_s"],
        "cli_peak_rss_bytes": cli_peak_kib * 1024,
        "wasm_memory_bytes": wasm["wasm_memory_bytes"],
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, {platform.python_implementation()} {platform.python_version()}, pynmea2 {pynmea2.version}, node {sh('node', '--version').decode().strip()}",
    }
    with open(os.path.join(OUT, "read.json"), "w") as f:
        json.dump(res, f, indent=1)
    mb = size / 1e6
    print(f"File: {mb:.1f} MB, 72 000 epochs (1 h at 20 Hz, GGA+RMC). {res['machine']}.\n")
    print("| what | median time | throughput | vs pynmea2 |")
    print("|---|---|---|---|")
    print(f"| pynmea2 parse + fields (3 runs) | {py:.3f} s | {mb / py:.1f} MB/s | 1× |")
    print(f"| gpsnoise wasm in Node (15 runs) | {wasm['median_s'] * 1e3:.1f} ms | {mb / wasm['median_s']:.0f} MB/s | {res['wasm_vs_pynmea2']:.0f}× |")
    print(f"| gpsnoise native (15 runs) | {native['median_s'] * 1e3:.1f} ms | {mb / native['median_s']:.0f} MB/s | {res['native_vs_pynmea2']:.0f}× |")
    print()
    print(f"Peak memory: CLI `gpsnoise summary` max RSS {res['cli_peak_rss_bytes'] / 1e6:.1f} MB "
          f"({res['cli_peak_rss_bytes'] / size:.2f}× the file); wasm linear memory after 15 reads "
          f"{res['wasm_memory_bytes'] / 1e6:.1f} MB ({res['wasm_memory_bytes'] / size:.2f}× the file).")


if __name__ == "__main__":
    sys.exit(main())
