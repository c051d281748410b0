#!/usr/bin/env python3
"""Kalman benchmark: the hybrid filter of issue 5 (4 states, 2 measurements: state augmentation
plus measurement differencing, the update with correlated noise of Simon 7.1) on the paper's
section 4 simulation, in wasm under Node (benches/kalman.mjs) and natively (benches/kalman.rs),
against FilterPy's predict() + update_correlated() on the same data, in the same run.

    bash scripts/build.sh && .venv/bin/python benches/kalman.py [STEPS] [--quick] [--json]

STEPS (default 2 000 000) is the record for wasm and native; FilterPy runs on its first
100 000 steps (at its speed the whole record would take minutes), and its last estimate there
is checked against the core's to make sure the same filter is timed (tests/kalman.rs checks
every step). Every side keeps the same two columns per step, p and its variance (FilterPy's
x[0] and P[0, 0]; kalman(..., ['p', 'var_p']) in wasm, kalman::run_columns natively). Prints a Markdown table for BENCHMARKS.md and writes bench-out/kalman.json; with
--json, one JSON line for benches/run.py instead of the table. --quick: 100 000 steps (FilterPy
10 000), one run per side.
"""
import json
import os
import statistics
import time

import filterpy
import numpy as np
from filterpy.kalman import KalmanFilter

import common

DT, Q, D, V, PSI = 0.05, 1e-6, 1e-4, 9e-4, 0.999925
FILTERPY_STEPS = 100_000
OTHER_FILTERS = ["bryson_henrikson", "augmented", "naive"]


def model():
    t = DT
    phi = np.array([[1, t, t * t / 2], [0, 1, t], [0, 0, 1]], dtype=float)
    q = Q * np.array([[t**5 / 20, t**4 / 8, t**3 / 6], [t**4 / 8, t**3 / 3, t**2 / 2], [t**3 / 6, t**2 / 2, t]])
    phi_a = np.zeros((4, 4)); phi_a[:3, :3] = phi; phi_a[3, 3] = PSI
    q_a = np.zeros((4, 4)); q_a[:3, :3] = q; q_a[3, 3] = V
    c_a = np.array([[1.0, 0, 0, 1], [0, 1, 0, 0]])
    a = PSI * np.array([[1.0, 0], [0, 0]]) @ c_a @ np.linalg.inv(phi_a)
    return phi_a, q_a, c_a, c_a - a, a @ q_a @ a.T + np.diag([0.0, D]), q_a @ a.T


def filterpy_hybrid(zp, zv):
    phi_a, q_a, c_a, h, r, s = model()
    kf = KalmanFilter(dim_x=4, dim_z=2)
    kf.x = np.zeros(4)
    kf.P = np.diag([1.0, 0.01, 1e-4, V / (1 - PSI * PSI)])
    kf.F, kf.Q, kf.M = phi_a, q_a, s
    n = len(zp)
    p, var_p = np.empty(n), np.empty(n)
    t = time.perf_counter()
    kf.update(np.array([zp[0], zv[0]]), R=np.diag([0.0, D]), H=c_a)
    p[0], var_p[0] = kf.x[0], kf.P[0, 0]
    for k in range(1, n):
        kf.predict()
        kf.update_correlated(np.array([zp[k] - PSI * zp[k - 1], zv[k]]), R=r, H=h)
        p[k], var_p[k] = kf.x[0], kf.P[0, 0]
    return time.perf_counter() - t, p, var_p


def main():
    a = common.arguments(__doc__, [("steps", 2_000_000, "steps of the wasm and native runs")])
    steps, fp_steps, py_runs, runs = (100_000, 10_000, 1, 1) if a.quick else (a.steps, FILTERPY_STEPS, 3, 7)
    data = os.path.join(common.OUT, "kalman_z_%d.f64" % steps)
    common.cargo_bench("kalman", "data", data, steps)
    z = np.fromfile(data, dtype="<f8")
    zp, zv = z[:steps], z[steps:]

    native = common.native("kalman", data, runs)
    wasm = common.wasm("kalman", data, runs)
    py_times = []
    for _ in range(py_runs):
        dt, p, var_p = filterpy_hybrid(zp[:fp_steps], zv[:fp_steps])
        py_times.append(dt)
    py = statistics.median(py_times)
    py_rate = fp_steps / py

    # The same filter: FilterPy's last estimate against the core's on the FilterPy steps.
    sub = os.path.join(common.OUT, "kalman_z_sub.f64")
    np.concatenate([zp[:fp_steps], zv[:fp_steps]]).astype("<f8").tofile(sub)
    core = common.native("kalman", sub, 1)
    dp = abs(core["hybrid_last_p"] - p[-1]) / np.sqrt(var_p[-1])
    assert dp < 1e-6 and abs(core["hybrid_last_var_p"] / var_p[-1] - 1) < 1e-9, ("FilterPy and the core differ", core, p[-1], var_p[-1])
    assert abs(wasm["hybrid_last_p"] - native["hybrid_last_p"]) <= 1e-6 * np.sqrt(native["hybrid_last_var_p"]), (wasm, native)

    res = {
        "steps": steps,
        "filterpy_steps": fp_steps,
        "native_hybrid_steps_per_s": native["hybrid_steps_per_s"],
        "wasm_hybrid_steps_per_s": wasm["hybrid_steps_per_s"],
        "filterpy_hybrid_steps_per_s": py_rate,
        "wasm_vs_filterpy": wasm["hybrid_steps_per_s"] / py_rate,
        "native_vs_filterpy": native["hybrid_steps_per_s"] / py_rate,
        "filterpy_vs_core_max_sd": dp,
        "native": native,
        "wasm": wasm,
        "machine": common.machine(f"numpy {np.__version__}", f"filterpy {filterpy.__version__}"),
    }
    with open(os.path.join(common.OUT, "kalman.json"), "w") as f:
        json.dump(res, f, indent=1)
    if a.json:
        common.emit("kalman", [common.row(f"hybrid Kalman filter, {steps:,} steps (FilterPy: the first {fp_steps:,})",
                                          f"FilterPy {filterpy.__version__}", py, wasm["hybrid_median_s"], native["hybrid_median_s"],
                                          peer_share=fp_steps / steps)], res["machine"],
                    filterpy_vs_core_max_sd=dp,
                    other_filters_steps_per_s={m: [wasm[m + "_steps_per_s"], native[m + "_steps_per_s"]]
                                               for m in OTHER_FILTERS})
        return 0
    print(f"Hybrid filter (4 states, 2 measurements), the paper's section 4 simulation, seed 1; {res['machine']}.\n")
    print("| what | steps | median time | steps/s | vs FilterPy |")
    print("|---|---|---|---|---|")
    print(f"| FilterPy predict + update_correlated ({py_runs} runs) | {fp_steps:,} | {py:.2f} s | {py_rate:,.0f} | 1× |")
    print(f"| gpsnoise wasm in Node, kalman('hybrid') ({runs} runs) | {steps:,} | {wasm['hybrid_median_s'] * 1e3:.0f} ms | {wasm['hybrid_steps_per_s']:,.0f} | {res['wasm_vs_filterpy']:,.0f}× |")
    print(f"| gpsnoise native, kalman::run ({runs} runs) | {steps:,} | {native['hybrid_median_s'] * 1e3:.0f} ms | {native['hybrid_steps_per_s']:,.0f} | {res['native_vs_filterpy']:,.0f}× |")
    print()
    print("Other filters, steps/s (wasm / native): " + ", ".join(
        f"{m} {wasm[m + '_steps_per_s']:,.0f} / {native[m + '_steps_per_s']:,.0f}" for m in OTHER_FILTERS))
    print(f"FilterPy's estimate of p after {fp_steps:,} steps equals the core's to {dp:.1e} sd.")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
