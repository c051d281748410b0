#!/usr/bin/env python3
"""Independent reference for the ensemble's pooled PSD (issue 13): several logs of one interval.

Makes three logs with the CLI's seeded simulator (`gpsnoise simulate`, of different lengths; one
with a stretch of epochs cut out, a gap), reads each log's north error per epoch back with
`gpsnoise series` (the reader, checked by summary_ref.py and series_ref.py, is not under test
here), and computes from those values what `gpsnoise psd A B C --axis north --json` must give:

 E1. Each log is split at its gaps (a step in t_s larger than the interval) into runs; each run
     of at least nperseg samples goes through scipy.signal.welch alone (Hann, 50 % overlap,
     detrend 'constant', density, one-sided per Hz: spectra_ref.py's conventions C1-C3), so no
     segment straddles a gap or two logs.
 E2. The pooled P(f) is the average of the runs' P(f) weighted by their segment counts
     (n_r = (len_r - noverlap) // (nperseg - noverlap)), over every run of every log; the pooled
     segment count is the sum of the n_r. Each log's count alone is the sum over its own runs.
 E3. --check runs the CLI and compares psd_one_sided_per_hz to 1e-9 (relative, plus 1e-9 of the
     largest bin), n_segments exactly, and each log's `ensemble.per_log[i].n_segments.north`
     exactly; it exits 1 on a difference. It writes nothing to the repository.

Written from the statement of the rule (docs: src/ensemble.rs, src/psd.rs), not the Rust code.

Usage: python3 tests/reference/ensemble_ref.py --check [--bin target/release/gpsnoise]
"""

import argparse
import csv
import io
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy.signal import welch

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NPERSEG = 512
LOGS = [  # (seed, hours, epochs cut out [start, stop) or None)
    (11, 1.0, None),
    (12, 1.5, (2000, 2300)),
    (13, 0.5, None),
]


def run(binary, *args):
    return subprocess.run([binary, *args], check=True, capture_output=True).stdout


def make_log(binary, seed, hours, cut, path):
    text = run(binary, "simulate", "--hours", str(hours), "--seed", str(seed)).decode()
    lines = text.splitlines(keepends=True)
    if cut:
        # Each epoch is one GGA and one RMC line at 1 Hz: drop the lines of epochs cut[0]..cut[1].
        per_epoch = [i for i, l in enumerate(lines) if l[3:6] == "GGA"]
        a, b = per_epoch[cut[0]], per_epoch[cut[1]]
        lines = lines[:a] + lines[b:]
    with open(path, "w") as f:
        f.write("".join(lines))


def north_runs(binary, path):
    rows = list(csv.DictReader(io.StringIO(run(binary, "series", path).decode())))
    t = np.array([float(r["t_s"]) for r in rows])
    x = np.array([float(r["north_m"]) if r["north_m"] else np.nan for r in rows])
    ok = np.isfinite(x)
    t, x = t[ok], x[ok]
    cuts = np.where(np.diff(t) > 1.5)[0] + 1
    return np.split(x, cuts)


def pooled(runs_per_log):
    noverlap = NPERSEG // 2
    total, count, per_log = None, 0, []
    for runs in runs_per_log:
        n_log = 0
        for r in runs:
            if len(r) < NPERSEG:
                continue
            n = (len(r) - noverlap) // (NPERSEG - noverlap)
            _, p = welch(r, fs=1.0, window="hann", nperseg=NPERSEG, noverlap=noverlap, detrend="constant", scaling="density")
            total = p * n if total is None else total + p * n
            count += n
            n_log += n
        per_log.append(n_log)
    return total / count, count, per_log


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--check", action="store_true", required=True)
    ap.add_argument("--bin", default=os.path.join(ROOT, "target", "release", "gpsnoise"))
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        paths = []
        for seed, hours, cut in LOGS:
            p = os.path.join(d, f"log{seed}.nmea")
            make_log(a.bin, seed, hours, cut, p)
            paths.append(p)
        want, n_want, per_log_want = pooled([north_runs(a.bin, p) for p in paths])
        got = json.loads(run(a.bin, "psd", *paths, "--axis", "north", "--nperseg", str(NPERSEG), "--json"))
    p = np.array(got["psd_one_sided_per_hz"])
    bad = []
    if p.shape != want.shape or not np.all(np.abs(p - want) <= 1e-9 * np.maximum(np.abs(p), np.abs(want)) + 1e-9 * np.abs(want).max()):
        err = np.max(np.abs(p - want) / np.abs(want).max()) if p.shape == want.shape else "shape"
        bad.append(f"psd_one_sided_per_hz differs (largest difference {err} of the largest bin)")
    if got["n_segments"] != n_want:
        bad.append(f"n_segments {got['n_segments']} != {n_want}")
    per_log = [l["n_segments"]["north"] for l in got["ensemble"]["per_log"]]
    if per_log != per_log_want:
        bad.append(f"per-log segments {per_log} != {per_log_want}")
    if bad:
        print("ensemble_ref: FAILED: " + "; ".join(bad))
        return 1
    print(f"ensemble_ref: pooled PSD of {len(LOGS)} logs ({n_want} segments: {per_log_want}) matches scipy's welch per run, weighted by segment count")
    return 0


if __name__ == "__main__":
    sys.exit(main())
