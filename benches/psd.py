#!/usr/bin/env python3
"""Welch PSD benchmark (issue 3): 10^7 samples (GM1 + white, 20 Hz, seeded), Hann window,
nperseg 65536, overlap 32768, mean removal per segment, in wasm under Node (benches/psd.mjs) and
natively (benches/psd.rs, the bench profile, i.e. release), against scipy.signal.welch on the
same samples, in the same run. Only the PSD is timed (not the file read); each side does one
warm-up run. The three results are compared (scipy's one-sided per-Hz P converted to the core's
two-sided S(omega) per rad/s), so the benchmark cannot time different work.

    python3 benches/psd.py [REPEATS] [--quick] [--json]   (after scripts/build.sh; .venv's scipy)

Prints a Markdown table for BENCHMARKS.md and writes bench-out/psd.json; with --json, one JSON
line for benches/run.py instead of the table. --quick: 2^20 samples, one timed run per side.
"""
import json
import math
import os
import statistics
import time

import numpy as np
import scipy
import scipy.signal

import common

N, N_QUICK = 10_000_000, 1 << 20
DT_S = 0.05          # 20 Hz; must equal DT_S in benches/psd.rs and benches/psd.mjs
NPERSEG = 65536
NOVERLAP = 32768
SEED = 1
SIGMA_M, BETA_PER_S, WHITE_SIGMA_M = 4.0, 0.002, 0.5
MAX_REL_DIFF = 1e-9


def make_series(n):
    """GM1 by its exact discretisation (x0 ~ N(0, s^2), x(k+1) = Psi x(k) + s sqrt(1-Psi^2) u(k))
    plus white noise."""
    rng = np.random.default_rng(SEED)
    psi = math.exp(-BETA_PER_S * DT_S)
    x0 = SIGMA_M * rng.standard_normal()
    u = rng.standard_normal(n - 1)
    y = scipy.signal.lfilter([SIGMA_M * math.sqrt(1 - psi * psi)], [1.0, -psi], u, zi=[psi * x0])[0]
    x = np.concatenate(([x0], y)) + WHITE_SIGMA_M * rng.standard_normal(n)
    return x.astype("<f8")


def scipy_welch(x):
    return scipy.signal.welch(x, fs=1.0 / DT_S, window="hann", nperseg=NPERSEG, noverlap=NOVERLAP,
                              detrend="constant", return_onesided=True, scaling="density")


def read_f64(path):
    return np.fromfile(path, dtype="<f8")


def rel_diff(a, b):
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape:
        return math.inf
    return float(np.max(np.abs(a - b) / np.abs(b)))


def main():
    a = common.arguments(__doc__, [("repeats", 7, "timed runs per side")])
    n, repeats = (N_QUICK, 1) if a.quick else (N, a.repeats)
    path = os.path.join(common.OUT, f"psd_{n}.f64")
    make_series(n).tofile(path)
    x = read_f64(path)
    assert len(x) == n

    # scipy: one warm-up, then REPEATS timed runs
    f, p = scipy_welch(x)
    py_times = []
    for _ in range(repeats):
        t = time.perf_counter()
        f, p = scipy_welch(x)
        py_times.append(time.perf_counter() - t)
    s = p / 2.0                       # one-sided per Hz -> two-sided per rad/s
    s[0] = p[0]                       # DC not doubled by scipy
    s[-1] = p[-1]                     # nor the Nyquist bin (nperseg even)
    omega = 2.0 * np.pi * f
    n_segments = (n - NOVERLAP) // (NPERSEG - NOVERLAP)

    native = common.native("psd", path, repeats, os.path.join(common.OUT, "psd_native"))
    wasm = common.wasm("psd", path, repeats, os.path.join(common.OUT, "psd_wasm"))
    agree = {}
    for name, res in (("native", native), ("wasm", wasm)):
        assert res["n"] == n and res["n_segments"] == n_segments, (name, res, n_segments)
        out = os.path.join(common.OUT, f"psd_{name}")
        agree[name] = {
            "omega_max_rel_diff": rel_diff(read_f64(out + ".omega.f64")[1:], omega[1:]),
            "psd_max_rel_diff": rel_diff(read_f64(out + ".psd.f64"), s),
        }
        for k, v in agree[name].items():
            assert v <= MAX_REL_DIFF, f"{name} {k} = {v:.3g}: not the same work as scipy"

    py_med, py_min = statistics.median(py_times), min(py_times)
    res = {
        "n": n, "dt_s": DT_S, "nperseg": NPERSEG, "noverlap": NOVERLAP, "window": "hann",
        "detrend": "mean", "n_segments": n_segments, "repeats": repeats,
        "scipy_median_s": py_med, "scipy_min_s": py_min,
        "wasm_median_s": wasm["median_s"], "wasm_min_s": wasm["min_s"],
        "native_median_s": native["median_s"], "native_min_s": native["min_s"],
        "wasm_vs_scipy": py_med / wasm["median_s"], "native_vs_scipy": py_med / native["median_s"],
        "agreement": agree, "wasm_memory_bytes": wasm["wasm_memory_bytes"],
        "machine": common.machine(f"numpy {np.__version__}", f"scipy {scipy.__version__}"),
    }
    with open(os.path.join(common.OUT, "psd.json"), "w") as fh:
        json.dump(res, fh, indent=1)
    if a.json:
        common.emit("psd", [common.row(f"Welch PSD of {n:.2g} samples, {n_segments} segments of {NPERSEG}",
                                       f"scipy.signal.welch (scipy {scipy.__version__})", py_med, wasm["median_s"], native["median_s"])],
                    res["machine"], agreement=agree)
        return 0

    print(f"Welch PSD of {n:.0e} samples (dt {DT_S} s), Hann, nperseg {NPERSEG}, noverlap {NOVERLAP}, "
          f"mean removal: {n_segments} segments, {NPERSEG // 2 + 1} bins. {res['machine']}.\n")
    print("| what | median | best | vs scipy (median) |")
    print("|---|---|---|---|")
    print(f"| scipy.signal.welch ({repeats} runs) | {py_med * 1e3:.0f} ms | {py_min * 1e3:.0f} ms | 1× |")
    print(f"| gpsnoise wasm in Node ({repeats} runs) | {wasm['median_s'] * 1e3:.0f} ms | "
          f"{wasm['min_s'] * 1e3:.0f} ms | {res['wasm_vs_scipy']:.2f}× |")
    print(f"| gpsnoise native ({repeats} runs) | {native['median_s'] * 1e3:.0f} ms | "
          f"{native['min_s'] * 1e3:.0f} ms | {res['native_vs_scipy']:.2f}× |")
    print()
    print("Agreement with scipy (two-sided S(ω), max relative difference over the bins): "
          f"native {agree['native']['psd_max_rel_diff']:.1e}, wasm {agree['wasm']['psd_max_rel_diff']:.1e}.")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
