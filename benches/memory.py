#!/usr/bin/env python3
"""Memory benchmark (issue 14): the CLI's peak against the columns it keeps, and the page's peak.

    python3 benches/memory.py [--dir /tmp/mem] [--runs 3] [--keep]   (after scripts/build.sh)

CLI: simulates a ~1 GB log (36 h at 50 Hz, GGA+RMC) into DIR, runs `gpsnoise summary --json` on
it under /usr/bin/time -v and compares its maximum resident set size with the bytes of the
columns a read log keeps: per fixed epoch the 15 numbers the summary is computed from (time,
latitude, longitude, height, north/east/up velocity, speed, HDOP, VDOP, PDOP, C/N0, three GST σ)
at 8 B, i.e. epochs × 15 × 8 B; and with the series alone (epochs × 8 columns × 8 B).
Page: simulates the 24 h 10 Hz log (133 MB) and runs benches/memory.mjs RUNS times (the peak of
the Chromium process tree's summed RSS and PSS, the time to the Log view drawn), printing the
median and the range. The big files are deleted afterwards unless --keep. The machine is shared:
times vary with its load.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLI = os.path.join(ROOT, "target", "release", "gpsnoise")


def simulate(path, hours, rate):
    with open(path, "wb") as f:
        subprocess.run([CLI, "simulate", "--hours", str(hours), "--rate", str(rate)], stdout=f, check=True)


def cli(d):
    log = os.path.join(d, "big.nmea")
    simulate(log, 36, 50)
    r = subprocess.run(["/usr/bin/time", "-v", CLI, "summary", "--json", log], capture_output=True, text=True, check=True)
    peak = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", r.stderr).group(1)) * 1024
    epochs = json.loads(r.stdout)["fixed_epochs"]
    kept, series = epochs * 15 * 8, epochs * 8 * 8
    out = {"log_bytes": os.path.getsize(log), "fixed_epochs": epochs, "peak_rss_mb": round(peak / 1e6),
           "kept_columns_mb": round(kept / 1e6), "peak_over_kept": round(peak / kept, 2),
           "series_mb": round(series / 1e6), "peak_over_series": round(peak / series, 2)}
    return log, out


def page(d, runs):
    log = os.path.join(d, "d24.nmea")
    simulate(log, 24, 10)
    rows = []
    r = subprocess.run(["node", os.path.join(ROOT, "benches", "memory.mjs"), log, str(runs)], capture_output=True, text=True, check=True)
    rows = [json.loads(l) for l in r.stdout.splitlines() if l.startswith("{")]
    summary = {"log_bytes": os.path.getsize(log), "runs": len(rows)}
    for k in ("log_view_s", "result_in_page_s", "worker_s", "peak_rss_mb", "peak_pss_mb", "idle_pss_mb"):
        v = [row[k] for row in rows]
        summary[k] = {"median": statistics.median(v), "min": min(v), "max": max(v)}
    summary["states"] = sorted({row["state"] for row in rows})
    return log, summary


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dir", default="/tmp/mem")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--keep", action="store_true")
    ap.add_argument("--only", choices=["cli", "page"])
    a = ap.parse_args()
    os.makedirs(a.dir, exist_ok=True)
    for name, fn in (("cli", lambda: cli(a.dir)), ("page", lambda: page(a.dir, a.runs))):
        if a.only and a.only != name:
            continue
        log, out = fn()
        print(json.dumps({name: out}))
        sys.stdout.flush()
        if not a.keep:
            os.remove(log)


if __name__ == "__main__":
    main()
