#!/usr/bin/env python3
"""End-to-end identification benchmark (issue 4 item 8): `analyze` of (a) a 24-hour 1 Hz log and
(b) a 1-hour 20 Hz log (GGA+RMC, made by `gpsnoise simulate --seed 1`), in wasm under Node
(benches/analyze.mjs, analyze(bytes, {ml: false}) on a Uint8Array) and natively (`gpsnoise
analyze FILE --no-ml --json > /dev/null`, a process per run, so start-up and JSON writing are in),
against a Python pipeline doing the same steps, in the same run. Exact maximum likelihood
(issue 15, on by default in analyze) is switched off on both sides: the Python pipeline has no ML,
and timing the core with it would compare different work.

  1. read: pynmea2.parse of every line (checksums checked), the GGA and RMC fields used, epochs
     by time stamp (as benches/read.py);
  2. North/East/Up errors about the mean: pyproj WGS-84 geodetic -> ECEF, reference = the geodetic
     point of the mean ECEF position, numpy ENU rotation; RMC speed/course -> north/east velocity;
     every series on its regular time grid (NaN where an epoch is missing);
  3. per axis (north, east, up and the velocity axes): scipy.signal.welch, periodic Hann, nperseg
     the largest power of two (>= 16) giving >= 8 segments at 50 % overlap (for the position
     axes doubled, as the core does, while the first-order beta of step 4 sits below twice the
     lowest bin and at least 4 segments remain), mean removal; the
     core's two-sided S(w) per rad/s; log bins, 10 per decade from FFT bin K_MIN, with degrees of
     freedom, the log-chi^2 bias and s = sqrt(trigamma(nu/2)) (tests/reference/fit_ref.py);
  4. position axes: scipy.optimize.curve_fit (method 'lm', sigma = s, absolute_sigma) of the sampled
     gm1, gm1+white, gm2 and gm2+white spectra (fit_ref.py's model functions), from the same
     automatic starts as the core (gm1: beta = {0.3, 1, 3} x 2 var/S_lo; gm2: 6 starts from the gm1
     fit), choice by AICc;
  5. velocity axes: the weighted linear fit of y on ln w (the flatness slope in dB/decade, its
     standard error and the level).

The core's analyze does more than this (Bode diagrams, a simulation of each identified model and
the autocorrelations of data and simulation), so the ratios are if anything in Python's favour.
The Python results (bins and first-order fits) are compared with the native and the wasm ones;
the driver stops when the bins differ or a side returns none, so the benchmark cannot time
different work.

    python3 benches/analyze.py [PY_RUNS [RUNS]] [--quick] [--json]   (after scripts/build.sh)

PY_RUNS (default 3) runs of the Python pipeline, RUNS (default 7) of the wasm and native sides.

Prints a Markdown table for BENCHMARKS.md and writes bench-out/analyze.json; with --json, one JSON
line for benches/run.py instead of the table. --quick: one 1-hour 1 Hz log, one run per side.
"""
import os

# One BLAS thread: the fits solve tiny (2x2) systems, and OpenBLAS's thread pool on a busy
# 2-core machine made them 6-15x slower (must be set before numpy is imported).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import json
import math
import statistics
import subprocess
import sys
import time

import numpy as np
import pynmea2
import pyproj
import scipy

import common

sys.path.insert(0, os.path.join(common.ROOT, "tests", "reference"))
import fit_ref  # noqa: E402  (the test oracle's model spectra and log bins)

CASES = [(24, 1), (1, 20)]          # (hours, rate in Hz)
QUICK_CASES = [(1, 1)]
KNOT_MPS = 1852.0 / 3600.0
# curve_fit as a Python user would call it: its defaults for 'lm' (ftol = xtol = 1.49e-8,
# maxfev = 200 (p + 1)), not the reference's tight tolerances.
CF_KW = {"method": "lm"}
# First FFT bin of the log bins: the core's BinOptions default (src/fit.rs; it was 3, now 2).
K_MIN = 2
# The core's side of the same work: no exact maximum likelihood (the Python pipeline has none).
ANALYZE = ["analyze", "--no-ml", "--json"]
TO_ECEF = pyproj.Transformer.from_crs("EPSG:4979", "EPSG:4978", always_xy=True)


# ---------------------------------------------------------------------------------------------
# The Python pipeline


def read_log(path):
    """pynmea2 parse; one epoch per time stamp (GGA position with fix, RMC velocity and date)."""
    epochs = []          # [tod_s, date, lat, lon, h, vn, ve]
    cur = None
    date = None
    with open(path, "r", encoding="ascii", errors="replace") as f:
        for line in f:
            try:
                msg = pynmea2.parse(line.strip(), check=True)
            except pynmea2.ParseError:
                continue
            st = msg.sentence_type
            if st not in ("GGA", "RMC") or msg.timestamp is None:
                continue
            ts = msg.timestamp
            tod = ts.hour * 3600 + ts.minute * 60 + ts.second + ts.microsecond * 1e-6
            if cur is None or cur[0] != tod:
                cur = [tod, None, math.nan, math.nan, math.nan, math.nan, math.nan]
                epochs.append(cur)
            if st == "GGA":
                if msg.gps_qual is not None and int(msg.gps_qual) >= 1 and msg.lat:
                    cur[2], cur[3] = msg.latitude, msg.longitude
                    if msg.altitude is not None:
                        cur[4] = float(msg.altitude) + (float(msg.geo_sep) if msg.geo_sep else 0.0)
            else:
                if msg.datestamp is not None:
                    date = msg.datestamp
                cur[1] = msg.datestamp
                if msg.status == "A" and msg.spd_over_grnd is not None and msg.true_course is not None:
                    v = float(msg.spd_over_grnd) * KNOT_MPS
                    c = math.radians(float(msg.true_course))
                    cur[5], cur[6] = v * math.cos(c), v * math.sin(c)
    # time line: the date of the epoch (or the last one seen) + time of day
    t = np.empty(len(epochs))
    last = date
    for i, e in enumerate(epochs):
        d = e[1] or last
        last = d
        t[i] = (d.toordinal() * 86400.0 if d else 0.0) + e[0]
    a = np.array([e[2:] for e in epochs], dtype=float)
    return t, a


def neu(t, a):
    """ENU about the geodetic point of the mean ECEF position; returns the series on the grid."""
    lat, lon, h = a[:, 0], a[:, 1], a[:, 2]
    fix = np.isfinite(lat) & np.isfinite(h)
    x, y, z = TO_ECEF.transform(lon[fix], lat[fix], h[fix])
    xyz = np.column_stack([x, y, z])
    m = xyz.mean(axis=0)
    rlon, rlat, rh = TO_ECEF.transform(m[0], m[1], m[2], direction="INVERSE")
    r0 = np.array(TO_ECEF.transform(rlon, rlat, rh))
    p, l = np.radians(rlat), np.radians(rlon)
    sp, cp, sl, cl = np.sin(p), np.cos(p), np.sin(l), np.cos(l)
    R = np.array([[-sp * cl, -sp * sl, cp], [-sl, cl, 0.0], [cp * cl, cp * sl, sp]])
    enu = np.full((len(t), 3), np.nan)
    enu[fix] = (xyz - r0) @ R.T            # columns north, east, up
    dt = float(np.median(np.diff(t)))
    dt = round(dt * 1000.0) / 1000.0
    k = np.round((t - t[0]) / dt).astype(np.int64)
    n = int(k[-1]) + 1
    cols = {"north": enu[:, 0], "east": enu[:, 1], "up": enu[:, 2], "vel_north": a[:, 3], "vel_east": a[:, 4]}
    grid = {}
    for name, v in cols.items():
        g = np.full(n, np.nan)
        g[k] = v
        grid[name] = g
    return dt, grid


def segment_variance(x, L):
    step = L // 2
    segs = [x[i * step:i * step + L] for i in range((len(x) - step) // step)]
    return float(np.mean([np.var(s) for s in segs]))


def aicc(chi2, n, p):
    return chi2 + 2 * p + (2 * p * (p + 1) / (n - p - 1) if n > p + 1 else math.inf)


def fit_axis(x, dt):
    """Fits the spectrum; as the core's automatic segment length (src/analyze.rs), doubles the
    segment while the first-order beta sits below twice the lowest frequency fitted and at least
    four segments remain (at most four times)."""
    if np.isnan(x).any():
        raise ValueError("gaps: the benchmark logs have none")
    f = fit_segments(x, dt)
    for _ in range(4):
        nperseg = 2 * f["psd_options"]["nperseg"]
        if f["gm1"]["beta_per_s"] >= 2 * f["bins"]["omega_rad_s"][0] or (len(x) - nperseg // 2) // (nperseg // 2) < 4:
            break
        f = fit_segments(x, dt, nperseg)
    return f


def fit_segments(x, dt, nperseg=None):
    """Welch PSD (segments of NPERSEG, or fit_ref's automatic length), log bins, the four fits
    and the choice by AICc."""
    opts, b = fit_ref.welch_bins(x, dt, per_decade=10, k_min=K_MIN, nperseg=nperseg)
    omega, y, s = (np.asarray(b[k]) for k in ("omega_rad_s", "y", "s"))
    n = len(y)
    var = segment_variance(x, opts["nperseg"])
    s0, s_hi = math.exp(np.mean(y[:3])), math.exp(np.mean(y[-3:]))
    w0 = math.log(max(math.sqrt(0.5 * s_hi / dt), 1e-12))
    nyq = math.pi / dt
    beta0 = min(max(2 * var / s0, omega[0] * 0.1), nyq)
    fits = {}
    for white in (False, True):
        k1 = "gm1" if white else "gm1_nowhite"
        st = [[math.log(math.sqrt(var)), math.log(beta0 * m)] + ([w0] if white else []) for m in (0.3, 1.0, 3.0)]
        g1 = fit_ref.fit_model(k1, omega, y, s, dt, st, CF_KW)
        fits[k1] = g1
        if g1 is None:
            continue
        sig, beta = g1["sigma_m"], g1["beta_per_s"]
        st2 = []
        for r in (3.0, 30.0, 300.0):
            p2 = min(beta * r, 10 * nyq)
            wn = math.sqrt(beta * p2)
            zeta = (beta + p2) / (2 * wn)
            bb = math.sqrt(2 * sig * sig / beta) * wn * wn
            for za in (0.3, 3.0):
                aa = bb / (p2 * za)
                st2.append([math.log(aa), math.log(bb), math.log(wn), math.log(zeta)] + ([g1["theta"][2]] if white else []))
        fits["gm2" if white else "gm2_nowhite"] = fit_ref.fit_model("gm2" if white else "gm2_nowhite", omega, y, s, dt, st2, CF_KW)
    ic = {k: aicc(v["chi2"], n, v["n_params"]) for k, v in fits.items() if v}
    g1k = min((k for k in ic if k.startswith("gm1")), key=ic.get)
    g2k = min((k for k in ic if k.startswith("gm2")), key=ic.get, default=None)
    sel = "gm2" if g2k and ic[g2k] <= ic[g1k] - 2 else "gm1"
    return {"bins": b, "psd_options": opts, "gm1": fits[g1k], "gm2": fits[g2k] if g2k else None,
            "selected": sel, "all": fits}


def flatness(x, dt):
    x = x[np.isfinite(x)]
    _, b = fit_ref.welch_bins(x, dt, per_decade=10, k_min=K_MIN)
    lw, y, s = np.log(b["omega_rad_s"]), np.asarray(b["y"]), np.asarray(b["s"])
    w = 1 / s ** 2
    X = np.column_stack([np.ones_like(lw), lw])
    cov = np.linalg.inv(X.T @ (w[:, None] * X))
    icpt, slope = cov @ (X.T @ (w * y))
    chi2 = float(np.sum(w * (y - icpt - slope * lw) ** 2))
    se = math.sqrt(cov[1, 1]) * math.sqrt(max(1.0, chi2 / max(len(y) - 2, 1)))
    level = math.exp(np.sum(w * y) / np.sum(w))
    return {"slope_db_per_decade": float(10 * slope), "slope_db_per_decade_se": 10 * se,
            "flat": bool(abs(10 * slope) < max(3 * 10 * se, 1.0)), "level": level,
            "sigma_from_level": math.sqrt(level / dt), "sigma": float(np.std(x)), "n_bins": len(y)}


def python_pipeline(path):
    times = {}
    t0 = time.perf_counter()
    t, a = read_log(path)
    t1 = time.perf_counter()
    dt, grid = neu(t, a)
    t2 = time.perf_counter()
    fits = {axis: fit_axis(grid[axis], dt) for axis in ("north", "east", "up")}
    t3 = time.perf_counter()
    vel = {axis[4:]: flatness(grid[axis], dt) for axis in ("vel_north", "vel_east")}
    t4 = time.perf_counter()
    times = {"read_s": t1 - t0, "neu_s": t2 - t1, "psd_fit_s": t3 - t2, "velocity_s": t4 - t3, "total_s": t4 - t0}
    return {"epochs": len(t), "dt_s": dt, "fits": fits, "velocity_noise": vel, "times": times}


# ---------------------------------------------------------------------------------------------
# Native and wasm


def native_runs(path, runs):
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        subprocess.run([common.CLI, *ANALYZE, path], check=True, stdout=subprocess.DEVNULL)
        times.append(time.perf_counter() - t)
    return times


def compare(py, other):
    """Largest differences between the Python results and the core's (native or wasm) ones."""
    out = {}
    for axis, f in py["fits"].items():
        o = other["fits"].get(axis)
        if o is None:
            out[axis] = "missing"
            continue
        d = {"selected": [f["selected"], o.get("selected")]}
        ob = o.get("bins") or {}
        if "y" not in ob:
            d["bins_count"] = [len(f["bins"]["y"]), None]
        elif len(ob["y"]) == len(f["bins"]["y"]):
            d["bins_y_max_abs_diff"] = float(np.max(np.abs(np.asarray(ob["y"]) - np.asarray(f["bins"]["y"]))))
        else:
            d["bins_count"] = [len(f["bins"]["y"]), len(ob["y"])]
        g = o.get("gm1")
        if g and f["gm1"]:
            d["gm1_white"] = [f["gm1"]["model"] == "gm1", g.get("with_white")]
            for k in ("sigma_m", "beta_per_s", "white_m"):
                if k in f["gm1"] and g.get(k):
                    d["gm1_" + k + "_rel_diff"] = abs(f["gm1"][k] / g[k] - 1)
        out[axis] = d
    return out


def slim(py):
    """The Python results without the bins and the covariance matrices (for the JSON)."""
    keep = ("sigma_m", "beta_per_s", "white_m", "sigma_m_se", "beta_per_s_se", "white_m_se", "a", "b",
            "omega_n_rad_s", "zeta", "a_se", "b_se", "omega_n_rad_s_se", "zeta_se", "chi2", "n_bins", "model")
    fits = {}
    for axis, f in py["fits"].items():
        fits[axis] = {"selected": f["selected"], "psd_options": f["psd_options"],
                      "gm1": {k: v for k, v in f["gm1"].items() if k in keep} if f["gm1"] else None,
                      "gm2": {k: v for k, v in f["gm2"].items() if k in keep} if f["gm2"] else None}
    return {"epochs": py["epochs"], "dt_s": py["dt_s"], "fits": fits, "velocity_noise": py["velocity_noise"]}


def main():
    a = common.arguments(__doc__, [("py_runs", 3, "runs of the Python pipeline"),
                                   ("runs", 7, "runs of the native and the wasm side")])
    cases, py_runs, runs = (QUICK_CASES, 1, 1) if a.quick else (CASES, a.py_runs, a.runs)
    results = []
    for hours, rate_hz in cases:
        label = f"{hours} h at {rate_hz} Hz"
        path = os.path.join(common.OUT, f"sim_{hours}h_{rate_hz}hz.nmea")
        common.simulate(path, hours, rate_hz)
        size = os.path.getsize(path)
        py_times, py = [], None
        for _ in range(py_runs):
            py = python_pipeline(path)
            py_times.append(py["times"])
        native_json = json.loads(common.sh(common.CLI, *ANALYZE, path))
        nt = native_runs(path, runs)
        wasm = common.wasm("analyze", path, runs)
        tot = [t["total_s"] for t in py_times]
        r = {
            "case": label, "file": os.path.relpath(path, common.ROOT), "file_bytes": size, "epochs": py["epochs"],
            "dt_s": py["dt_s"], "python_runs": py_runs, "runs": runs,
            "python_median_s": statistics.median(tot), "python_min_s": min(tot),
            "python_stages_median_s": {k: statistics.median(t[k] for t in py_times) for k in py_times[0]},
            "native_median_s": statistics.median(nt), "native_min_s": min(nt),
            "wasm_median_s": wasm["median_s"], "wasm_min_s": wasm["min_s"],
            "wasm_memory_bytes": wasm["wasm_memory_bytes"],
            "agreement_native": compare(py, native_json),
            "agreement_wasm": compare(py, wasm),
            "python_results": slim(py),
        }
        r["native_vs_python"] = r["python_median_s"] / r["native_median_s"]
        r["wasm_vs_python"] = r["python_median_s"] / r["wasm_median_s"]
        results.append(r)
        for name, ag in (("native", r["agreement_native"]), ("wasm", r["agreement_wasm"])):
            for axis, d in ag.items():
                same = not isinstance(d, str) and "bins_count" not in d and d.get("bins_y_max_abs_diff", 0) <= 1e-6
                assert same, f"{label} {name} {axis}: not the same bins as Python, so not the same work: {d}"
    machine = common.machine(f"numpy {np.__version__}", f"scipy {scipy.__version__}",
                             f"pynmea2 {pynmea2.version}", f"pyproj {pyproj.__version__}")
    with open(os.path.join(common.OUT, "analyze.json"), "w") as fh:
        json.dump({"machine": machine, "cases": results}, fh, indent=1)
    if a.json:
        common.emit("analyze", [common.row(f"analyze a {r['file_bytes'] / 1e6:.1f} MB log ({r['case']})",
                                           "Python pipeline (pynmea2, pyproj, scipy)", r["python_median_s"], r["wasm_median_s"],
                                           r["native_median_s"]) for r in results], machine,
                    python_stages_median_s={r["case"]: r["python_stages_median_s"] for r in results})
        return 0
    print(f"Whole identification (read, N/E/U, Welch, log bins, GM1/GM2 fits, velocity flatness). {machine}.\n")
    print("| log | file | Python (median of %d) | wasm in Node (median of %d) | native CLI (median of %d) | wasm vs Python | native vs Python |"
          % (py_runs, runs, runs))
    print("|---|---|---|---|---|---|---|")
    for r in results:
        print(f"| {r['case']} | {r['file_bytes'] / 1e6:.1f} MB | {r['python_median_s']:.2f} s | "
              f"{r['wasm_median_s'] * 1e3:.0f} ms | {r['native_median_s'] * 1e3:.0f} ms | "
              f"{r['wasm_vs_python']:.0f}× | {r['native_vs_python']:.0f}× |")
    print()
    for r in results:
        st = r["python_stages_median_s"]
        print(f"Python stages, {r['case']}: read {st['read_s']:.2f} s, N/E/U {st['neu_s']:.3f} s, "
              f"Welch + bins + fits {st['psd_fit_s']:.3f} s, velocity {st['velocity_s']:.3f} s; "
              f"best runs: Python {r['python_min_s']:.2f} s, native {r['native_min_s'] * 1e3:.0f} ms, "
              f"wasm {r['wasm_min_s'] * 1e3:.0f} ms.")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
