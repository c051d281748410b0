#!/usr/bin/env python3
"""Independent reference for the spectra core: Welch PSD, overlapping Allan deviation, ACF.

Makes the committed input series (tests/data/series/*.csv, seeded numpy) and computes, from the
values read back from those files, what the Rust core must reproduce: scipy.signal.welch
(converted to the core's convention), allantools.oadev and a numpy biased autocorrelation. It is
written without looking at the Rust code; its output is tests/data/expected/spectra/<series>.json.

Usage (paths are relative to the repository root, found from this file's location):
  python3 tests/reference/spectra_ref.py --make-series  writes tests/data/series/*.csv
  python3 tests/reference/spectra_ref.py --write        writes tests/data/expected/spectra/*.json
  python3 tests/reference/spectra_ref.py --check        exits 1 if a series file is not what the
                                                        generator makes or an expected file is
                                                        not what this script computes (1e-12)

Conventions
-----------
 C1. PSD: the core's (and the paper's) S(w) is two-sided per rad/s (units x^2 s), with
     variance = (1/2pi) int_{-inf}^{inf} S dw. scipy.signal.welch(scaling='density',
     return_onesided=True) returns P(f), one-sided per Hz. For the interior bins P(f) = 2 S(2 pi f);
     scipy does not double the DC bin, nor the Nyquist bin when nperseg is even, so there S = P.
     Bins: w_k = 2 pi k / (nperseg dt), k = 0 .. nperseg // 2 (scipy's rfftfreq, times 2 pi).
 C2. Windows: "hann" is scipy.signal.get_window('hann', nperseg), which is the periodic
     (DFT-even, sym=False) Hann w[j] = 0.5 - 0.5 cos(2 pi j / nperseg); "rect" is 'boxcar'.
     Density scale 1 / (fs sum w^2). Detrend per segment: "mean" = 'constant', "linear" =
     'linear' (least-squares line over the segment), "none" = False.
 C3. Segments: scipy's default for welch (boundary=None, padded=False): segment i starts at
     i (nperseg - noverlap), n_segments = (n - noverlap) // (nperseg - noverlap); the samples after
     the last whole segment are not used. The segment periodograms are averaged with the mean.
     The script recomputes every case with its own numpy loop (rfft of each segment) and asserts
     agreement with scipy, so n_segments and the conversion are checked, not assumed.
 C4. Allan: allantools.oadev(x, rate=1/dt, data_type='freq', taus='octave'): the series is rate
     ("frequency") data, its mean is subtracted and it is integrated to phase
     (phase_0 = 0, phase_{k+1} = phase_k + (x_k - mean) dt, n + 1 points); averaging factors
     m = 1, 2, 4, ... 2^floor(log2(n + 1)), kept while m < n + 1 and the count of second
     differences N = n + 1 - 2m is > 1; tau = m / rate (rate = 1/dt). adev(m) =
     sqrt( sum_i (phase_{i+2m} - 2 phase_{i+m} + phase_i)^2 / (2 N) ) / (m dt), i.e. the
     overlapping Allan deviation of the tau-averages of x. "n" is N as allantools returns it.
 C5. ACF: biased, r_k = sum_{i<n-k} (x_i - m)(x_{i+k} - m) / sum_i (x_i - m)^2, k = 0 .. 200,
     lag_s = k dt. "variance" is the population variance sum (x - m)^2 / n (ddof = 0).
 C7. Bridged gaps (series gm1_gaps, NaN = missing; tests/data/expected/spectra/gm1_gaps.json),
     the rule of the core's PsdOptions.bridge_gaps_s as its docs state it, written here from
     that statement: a gap is a maximal stretch of g NaNs with a measured sample on each side;
     it may be bridged when g dt <= S (seconds of missing time); gaps are taken in time order,
     and a gap is bridged only if every segment of the run being built (the run starts at its
     first measured sample, segments of nperseg start at its start + j step) that overlaps the
     gap then holds at most nperseg // 100 bridged samples (this gap's and the run's earlier
     bridges); a gap not bridged ends the run and the next starts after it. Bridged samples are
     numpy.interp between the two neighbours. The filled series is split at the NaNs left; each
     run of at least nperseg samples goes through scipy.signal.welch alone (its segments as C3),
     and the runs' PSDs are averaged weighted by their segment counts. With nperseg = None the
     length is the automatic one: from 16, doubled while the doubled length fits in the longest
     run its own bridging gives and gives at least 8 segments over its runs.
 C6. --check compares with |a - b| <= 1e-12 max(|a|, |b|) + 1e-12 max|array| per array (values
     that are rounding noise, e.g. the DC bin of a rect window after mean removal, about 1e-31 of
     the largest bin, would fail a purely relative test).
"""

import argparse
import json
import math
import os
import sys

import allantools
import numpy as np
import scipy
import scipy.signal

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SERIES_DIR = os.path.join(ROOT, "tests", "data", "series")
EXP_DIR = os.path.join(ROOT, "tests", "data", "expected", "spectra")
RTOL = 1e-12
ACF_MAX_LAG = 200

# Every series gets every Welch case (each fits in every series: white has 8192 samples, the
# shortest case needs 2048). (nperseg, noverlap, window, detrend)
WELCH_CASES = [
    (1024, 512, "hann", "mean"),
    (1024, 0, "rect", "mean"),      # Bartlett: the paper's
    (2048, 1024, "hann", "linear"),
    (1000, 250, "hann", "none"),    # even, not a power of two, overlap 1/4
    (999, 0, "hann", "mean"),       # odd nperseg: no Nyquist bin, every bin but DC doubled
]
SCIPY_WINDOW = {"hann": "hann", "rect": "boxcar"}
SCIPY_DETREND = {"mean": "constant", "linear": "linear", "none": False}


# ---------------------------------------------------------------------------------------------
# Series


def gm1(rng, n, sigma, beta, dt):
    """Exact discretisation: x0 ~ N(0, s^2), x(k+1) = Psi x(k) + s sqrt(1 - Psi^2) u(k)."""
    psi = math.exp(-beta * dt)
    q = sigma * math.sqrt(1.0 - psi * psi)
    x = np.empty(n)
    x[0] = sigma * rng.standard_normal()
    u = rng.standard_normal(n - 1)
    for k in range(n - 1):
        x[k + 1] = psi * x[k] + q * u[k]
    return x


def make_gm1_white(p):
    rng = np.random.default_rng(p["seed"])
    x = gm1(rng, p["n"], p["sigma_m"], p["beta_per_s"], p["dt_s"])
    return x + p["white_sigma_m"] * rng.standard_normal(p["n"])


def make_white(p):
    rng = np.random.default_rng(p["seed"])
    return p["white_sigma_m"] * rng.standard_normal(p["n"])


def make_ramp_gm1(p):
    rng = np.random.default_rng(p["seed"])
    x = gm1(rng, p["n"], p["sigma_m"], p["beta_per_s"], p["dt_s"])
    t = p["dt_s"] * np.arange(p["n"])
    return x + (p["trend_offset_m"] + p["trend_slope_m_per_s"] * t)


RNG = "numpy.random.default_rng(seed) (PCG64), standard_normal"
SERIES = {
    "gm1_white": (make_gm1_white, {
        "model": "GM1 + white: x0 ~ N(0, sigma^2), x(k+1) = Psi x(k) + sigma sqrt(1-Psi^2) u(k), "
                 "Psi = exp(-beta dt); then + white_sigma * w(k)",
        "draw_order": "x0, u(0..n-2), w(0..n-1)",
        "sigma_m": 4.0, "beta_per_s": 0.002, "white_sigma_m": 0.5, "dt_s": 1.0, "n": 20000,
        "seed": 20240601, "rng": RNG}),
    "white": (make_white, {
        "model": "white: white_sigma * w(k)",
        "draw_order": "w(0..n-1)",
        "white_sigma_m": 0.03, "dt_s": 0.2, "n": 8192, "seed": 20240602, "rng": RNG}),
    "ramp_gm1": (make_ramp_gm1, {
        "model": "GM1 + linear trend: GM1 as in gm1_white (no white noise), "
                 "then + trend_offset + trend_slope * k dt",
        "draw_order": "x0, u(0..n-2)",
        "sigma_m": 2.0, "beta_per_s": 0.01, "trend_offset_m": 5.0, "trend_slope_m_per_s": 0.002,
        "dt_s": 1.0, "n": 6000, "seed": 20240603, "rng": RNG}),
}


def make_gm1_gaps(p):
    rng = np.random.default_rng(p["seed"])
    x = gm1(rng, p["n"], p["sigma_m"], p["beta_per_s"], p["dt_s"])
    x = x + p["white_sigma_m"] * rng.standard_normal(p["n"])
    starts = np.sort(rng.choice(np.arange(100, p["n"] - 100), size=p["short_gaps"], replace=False))
    lengths = rng.integers(1, p["short_max"] + 1, size=p["short_gaps"])
    for s0, g in zip(starts, lengths):
        x[s0:s0 + g] = np.nan
    for s0, g in p["long_gaps"]:
        x[s0:s0 + g] = np.nan
    return x


# Bridged cases (C7): (nperseg or None for automatic, noverlap fraction, window, detrend, S)
BRIDGE_CASES = [
    (1024, 0.5, "hann", "mean", 6.0),
    (2048, 0.5, "hann", "linear", 6.0),
    (1000, 0.25, "hann", "none", 3.0),
    (512, 0.0, "rect", "mean", 8.0),
    (None, 0.5, "hann", "mean", 6.0),
]
GAPPED = {
    "gm1_gaps": (make_gm1_gaps, {
        "model": "GM1 + white as gm1_white, then short_gaps stretches of NaN at distinct starts "
                 "drawn from [100, n - 100) (sorted), lengths uniform in 1..short_max, then the "
                 "long_gaps (start, length)",
        "draw_order": "x0, u(0..n-2), w(0..n-1), starts, lengths",
        "sigma_m": 3.0, "beta_per_s": 0.005, "white_sigma_m": 0.3, "dt_s": 1.0, "n": 16000,
        "short_gaps": 30, "short_max": 8, "long_gaps": [[5000, 40], [11000, 150]],
        "seed": 20261215, "rng": RNG}),
}


def series_path(name):
    return os.path.join(SERIES_DIR, name + ".csv")


def series_text(x):
    # repr of a Python float is the shortest string that reads back to the same double
    return "x\n" + "".join(repr(float(v)) + "\n" for v in x)


def read_series(name):
    with open(series_path(name)) as fh:
        lines = fh.read().split("\n")
    assert lines[0] == "x", "header must be x"
    return np.array([float(s) for s in lines[1:] if s != ""])


# ---------------------------------------------------------------------------------------------
# Reference computations


def own_welch(x, fs, nperseg, noverlap, window, detrend):
    """Plain numpy Welch, only to check scipy's segmentation and the conversion."""
    step = nperseg - noverlap
    nseg = (len(x) - noverlap) // step
    w = scipy.signal.get_window(SCIPY_WINDOW[window], nperseg)
    j = np.arange(nperseg)
    if window == "hann":
        assert np.allclose(w, 0.5 - 0.5 * np.cos(2 * np.pi * j / nperseg), rtol=0, atol=1e-15)
    acc = np.zeros(nperseg // 2 + 1)
    for i in range(nseg):
        s = x[i * step:i * step + nperseg]
        if detrend == "mean":
            s = s - s.mean()
        elif detrend == "linear":
            s = s - np.polyval(np.polyfit(j, s, 1), j)
        acc += np.abs(np.fft.rfft(w * s)) ** 2
    two_sided = acc / nseg / (fs * np.sum(w * w))  # S(w) per rad/s at every bin
    return nseg, two_sided


def welch_case(x, dt, nperseg, noverlap, window, detrend):
    fs = 1.0 / dt
    f, p = scipy.signal.welch(x, fs=fs, window=SCIPY_WINDOW[window], nperseg=nperseg,
                              noverlap=noverlap, detrend=SCIPY_DETREND[detrend],
                              return_onesided=True, scaling="density", average="mean")
    s = p / 2.0
    s[0] = p[0]
    if nperseg % 2 == 0:
        s[-1] = p[-1]
    omega = 2.0 * np.pi * f
    k = np.arange(nperseg // 2 + 1)
    assert len(f) == len(k)
    assert np.allclose(omega, 2.0 * np.pi * k / (nperseg * dt), rtol=1e-15, atol=0)
    nseg, own = own_welch(x, fs, nperseg, noverlap, window, detrend)
    assert close(own, s, 1e-10), "own Welch disagrees with scipy"
    if window == "rect":
        # Parseval: (1/2pi) sum over the two-sided bins of S times dw = mean segment power
        step = nperseg - noverlap
        segs = [x[i * step:i * step + nperseg] for i in range(nseg)]
        if detrend == "mean":
            segs = [v - v.mean() for v in segs]
        power = np.mean([np.mean(v * v) for v in segs])
        both = 2.0 * s[1:].sum() - (s[-1] if nperseg % 2 == 0 else 0.0) + s[0]
        assert abs(both / (nperseg * dt) - power) <= 1e-10 * power, "Parseval"
    return {
        "options": {"nperseg": nperseg, "noverlap": noverlap, "overlap": noverlap / nperseg,
                    "window": window, "detrend": detrend},
        "omega_rad_s": omega.tolist(),
        "psd": s.tolist(),
        "psd_one_sided_per_hz": p.tolist(),
        "n_segments": nseg,
    }


def allan(x, dt):
    rate = 1.0 / dt
    taus, adev, _err, ns = allantools.oadev(x, rate=rate, data_type="freq", taus="octave")
    m = np.round(np.asarray(taus) * rate)
    return {"data_type": "freq", "taus": "octave",
            "tau_s": [float(t) for t in taus], "m": [int(v) for v in m],
            "adev": [float(a) for a in adev], "n": [int(v) for v in ns]}


def acf(x, dt):
    d = x - x.mean()
    den = np.dot(d, d)
    n = len(d)
    r = [float(np.dot(d[:n - k], d[k:]) / den) for k in range(ACF_MAX_LAG + 1)]
    return {"lag_s": [k * dt for k in range(ACF_MAX_LAG + 1)], "acf": r}


def finite_runs(x):
    """(start, end) of the maximal stretches of finite values, end exclusive."""
    f = np.concatenate([[False], np.isfinite(x), [False]]).astype(int)
    d = np.diff(f)
    return list(zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1)))


def bridge(x, dt, limit_s, nperseg, step):
    """C7: the filled series, the bridged mask and the number of gaps refused by the 1 % rule."""
    cap = nperseg // 100
    max_g = math.floor(limit_s / dt + 1e-9)
    mask = np.zeros(len(x), dtype=bool)
    runs = finite_runs(x)
    refused = 0
    run_start = runs[0][0]
    for (_, e0), (s1, _) in zip(runs[:-1], runs[1:]):
        g = s1 - e0
        ok = g <= max_g
        if ok:
            trial = mask.copy()
            trial[e0:s1] = True
            j = 0
            while run_start + j * step < s1:
                a = run_start + j * step
                if a + nperseg > e0 and trial[a:a + nperseg].sum() > cap:
                    ok = False
                    break
                j += 1
        if ok:
            mask[e0:s1] = True
        else:
            refused += int(g <= max_g)
            run_start = s1
    y = x.copy()
    idx = np.flatnonzero(mask)
    good = np.flatnonzero(np.isfinite(x))
    y[idx] = np.interp(idx, good, x[good])
    return y, mask, refused


def bridged_case(x, dt, nperseg, overlap, window, detrend, limit_s):
    fs = 1.0 / dt
    def plan(l):
        nov = int(math.floor(overlap * l))
        y, mask, refused = bridge(x, dt, limit_s, l, l - nov)
        runs = finite_runs(y)
        return nov, y, mask, refused, runs
    if nperseg is None:
        l = 16
        while True:
            l2 = 2 * l
            nov2, _, _, _, runs2 = plan(l2)
            lens = [e - s0 for s0, e in runs2]
            if l2 <= max(lens) and sum(max(0, (n - nov2) // (l2 - nov2)) for n in lens if n >= l2) >= 8:
                l = l2
            else:
                break
        nperseg = l
    noverlap, y, mask, refused, runs = plan(nperseg)
    step = nperseg - noverlap
    acc, k_total, used, bridged_used = 0.0, 0, 0, 0
    for s0, e in runs:
        n = e - s0
        if n < nperseg:
            continue
        k = (n - noverlap) // step
        f, p = scipy.signal.welch(y[s0:e], fs=fs, window=SCIPY_WINDOW[window], nperseg=nperseg,
                                  noverlap=noverlap, detrend=SCIPY_DETREND[detrend],
                                  return_onesided=True, scaling="density", average="mean")
        acc = acc + k * p
        k_total += k
        covered = (k - 1) * step + nperseg
        b = int(mask[s0:s0 + covered].sum())
        used += covered - b
        bridged_used += b
    p = acc / k_total
    s = p / 2.0
    s[0] = p[0]
    if nperseg % 2 == 0:
        s[-1] = p[-1]
    d = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return {
        "options": {"nperseg": nperseg if nperseg is not None else None, "overlap": overlap,
                    "window": window, "detrend": detrend, "bridge_gaps_s": limit_s},
        "nperseg": int(nperseg), "noverlap": int(noverlap), "n_segments": int(k_total),
        "n_runs": len(runs), "n_samples_used": int(used),
        "bridged": {"gaps": int((d == 1).sum()), "samples": int(mask.sum()),
                    "samples_in_segments": int(bridged_used), "gaps_refused": int(refused)},
        "omega_rad_s": (2.0 * np.pi * f).tolist(),
        "psd": s.tolist(),
        "psd_one_sided_per_hz": p.tolist(),
    }


def compute_gapped(name):
    _, p = GAPPED[name]
    x = read_series(name)
    assert len(x) == p["n"]
    cases = [bridged_case(x, p["dt_s"], *c) for c in BRIDGE_CASES]
    for c, case in zip(BRIDGE_CASES, cases):
        if c[0] is None:
            case["options"]["nperseg"] = None
    return {
        "series": "tests/data/series/%s.csv" % name,
        "dt_s": p["dt_s"],
        "n": len(x),
        "generator": p,
        "versions": {"numpy": np.__version__, "scipy": scipy.__version__},
        "bridged_welch": cases,
    }


def compute(name):
    _, p = SERIES[name]
    x = read_series(name)
    dt = p["dt_s"]
    assert len(x) == p["n"]
    return {
        "series": "tests/data/series/%s.csv" % name,
        "dt_s": dt,
        "n": len(x),
        "generator": p,
        "versions": {"numpy": np.__version__, "scipy": scipy.__version__,
                     "allantools": allantools.__version__},
        "welch": [welch_case(x, dt, *c) for c in WELCH_CASES],
        "allan": allan(x, dt),
        "acf": acf(x, dt),
        "variance": float(np.var(x)),
        "mean": float(np.mean(x)),
    }


# ---------------------------------------------------------------------------------------------
# Comparison


def close(a, b, rtol):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        return False
    if a.size == 0:
        return True
    floor = rtol * np.max(np.abs(b))
    return bool(np.all(np.abs(a - b) <= rtol * np.maximum(np.abs(a), np.abs(b)) + floor))


def diff(got, want, path=""):
    """List of paths where got and want differ (numbers to RTOL, arrays per C6)."""
    out = []
    if isinstance(want, dict):
        if not isinstance(got, dict) or set(got) != set(want):
            return [path or "/"]
        for k in want:
            if k == "versions":
                continue
            out += diff(got[k], want[k], path + "/" + k)
    elif isinstance(want, list) and want and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in want):
        if not isinstance(got, list) or not close(got, want, RTOL):
            out.append(path)
    elif isinstance(want, list):
        if not isinstance(got, list) or len(got) != len(want):
            return [path]
        for i, (g, w) in enumerate(zip(got, want)):
            out += diff(g, w, "%s[%d]" % (path, i))
    elif isinstance(want, float) and isinstance(got, (int, float)):
        if not close([got], [want], RTOL):
            out.append(path)
    elif got != want:
        out.append(path)
    return out


def dumps(res):
    return json.dumps(res, indent=1) + "\n"


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--make-series", action="store_true")
    g.add_argument("--write", action="store_true")
    g.add_argument("--check", action="store_true")
    a = ap.parse_args(argv)
    every = {**SERIES, **GAPPED}
    result = lambda name: compute_gapped(name) if name in GAPPED else compute(name)
    if a.make_series:
        os.makedirs(SERIES_DIR, exist_ok=True)
        for name, (make, p) in every.items():
            with open(series_path(name), "w") as fh:
                fh.write(series_text(make(p)))
            print("wrote", os.path.relpath(series_path(name), ROOT))
        return 0
    if a.write:
        os.makedirs(EXP_DIR, exist_ok=True)
        for name in every:
            out = os.path.join(EXP_DIR, name + ".json")
            with open(out, "w") as fh:
                fh.write(dumps(result(name)))
            print("wrote", os.path.relpath(out, ROOT))
        return 0
    passed = failed = 0
    for name, (make, p) in every.items():
        try:
            with open(series_path(name)) as fh:
                same = fh.read() == series_text(make(p))
        except OSError as err:
            print("FAIL %s.csv: %s" % (name, err))
            failed += 1
            continue
        if not same:
            print("FAIL %s.csv: not what the generator makes (numpy %s)" % (name, np.__version__))
            failed += 1
        else:
            passed += 1
        exp = os.path.join(EXP_DIR, name + ".json")
        try:
            with open(exp) as fh:
                want = json.load(fh)
        except (OSError, ValueError) as err:
            print("FAIL %s.json: %s" % (name, err))
            failed += 1
            continue
        got = json.loads(dumps(result(name)))
        bad = diff(got, want)
        if bad:
            print("FAIL %s.json: differs in %s" % (name, ", ".join(bad)))
            failed += 1
        else:
            passed += 1
    names = {n + ".json" for n in every}
    if os.path.isdir(EXP_DIR):
        for f in sorted(os.listdir(EXP_DIR)):
            if f.endswith(".json") and f not in names:
                print("FAIL %s: no series for this expected file" % f)
                failed += 1
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
