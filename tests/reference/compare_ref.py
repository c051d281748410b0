#!/usr/bin/env python3
"""Independent reference of `gpsnoise compare` (src/compare.rs): the differences and the
correlation of two receivers' errors at common epochs, against numpy.

Written from the module docs of src/compare.rs, not from its code. The fixture is made by the
simulator, not by hand: pairs of logs `gpsnoise simulate --seed S --shared SEED:MODEL` whose
errors are their own first-order Gauss-Markov processes plus a component they share (the same
--shared), so the true correlation per axis is known:
  rho = s^2 / sqrt(V_a V_b),   V = s^2 + sigma^2 + w^2
(s the shared sigma, sigma and w a log's own correlated and white sigmas); one more log shares
nothing with the others (rho = 0). The logs are read here with summary_ref.py/series_ref.py
(pynmea2, pyproj, numpy), put in the first log's frame (the ECEF mean of its fixes, with
pyproj), and matched on their UTC times.

Rules (PASS/FAIL each):
  C1  the common epochs are those of numpy's intersection of the two logs' times;
  C2  per axis, mean, n-1 standard deviation, RMS and n of e_a - e_b equal numpy's (1e-6 m);
  C3  the 50th and 95th percentiles of the horizontal difference equal np.percentile's;
  C4  r equals np.corrcoef (1e-9);
  C5  n_eff equals n / (1 + 2 sum_k rho_a(k) rho_b(k)) summed term by term from the JSON's own
      models (rho(k) = c phi^k, phi = exp(-dt/tau_e), c = sigma^2/(sigma^2 + w^2)), and the
      interval is Fisher's tanh(atanh r +- z/sqrt(n_eff - 3)) with scipy's z (1e-9);
  C6  n_eff is within a factor of 2 of the same sum over the true models' autocorrelations;
  C7  over every pair and axis, the 95 % intervals contain the true correlation at least
      COVERAGE_MIN of the time: 15 of 18 (fewer than 15 has a binomial probability of about
      1 % for true 95 % intervals). Measured: 15 of 18, and C6's ratios reach 1.8: reducing
      each log's error to one tau_e makes n_eff too large (the intervals too narrow) when the
      error is a sum of processes of different time constants, as here.

  .venv/bin/python tests/reference/compare_ref.py --check    runs the rules; exits 1 on a FAIL
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy.stats import norm

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import summary_ref as R  # noqa: E402
import series_ref as S  # noqa: E402

BIN = os.path.join(R.ROOT, "target", "release", "gpsnoise")
AXES = ["north", "east", "up"]
HOURS = 2
# Each log's own error per axis (sigma_m, beta_per_s, white_m) and the shared one (sigma, beta).
OWN_A = {"north": (2.0, 0.02, 0.3), "east": (2.0, 0.02, 0.3), "up": (3.0, 0.02, 0.5)}
OWN_B = {"north": (1.5, 0.03, 0.3), "east": (1.5, 0.03, 0.3), "up": (3.0, 0.03, 0.5)}
SHARED = (2.0, 0.01)
# Seeds (log a, log b, shared) of the pairs.
PAIRS = [(11, 12, 7), (21, 22, 8), (31, 32, 9), (41, 42, 10), (51, 52, 11)]
UNSHARED_SEED = 99
COVERAGE_MIN = 15 / 18


def simulate(path, seed, own, shared):
    args = [BIN, "simulate", "--hours", str(HOURS), "--seed", str(seed)]
    for axis in AXES:
        args += [f"--{axis}", ",".join(str(v) for v in own[axis])]
    if shared is not None:
        args += ["--shared", f"{shared}:{SHARED[0]},{SHARED[1]}"]
    with open(path, "wb") as fh:
        subprocess.run(args, stdout=fh, check=True)


def fixes(path):
    """UTC text, latitude, longitude, height of every fixed epoch (series_ref's reading)."""
    rows = S.series(path)
    return [r[0] for r in rows], np.array([[r[2], r[3], r[4]] for r in rows], float)


def frame_errors(llh, ref_llh):
    """North/East/Up of the fixes about the first log's mean position."""
    if ref_llh is None:
        rlat, rlon, rh, _, _, _ = R.reference_and_neu(llh[:, 0], llh[:, 1], llh[:, 2])
        ref_llh = (rlat, rlon, rh)
    ref = R.to_ecef(*ref_llh)[0]
    d = R.to_ecef(llh[:, 0], llh[:, 1], llh[:, 2]) - ref
    return d @ R.enu_matrix(ref_llh[0], ref_llh[1]).T, ref_llh


def n_eff_sum(n, c_a, phi_a, c_b, phi_b):
    """n / (1 + 2 sum_k c_a c_b (phi_a phi_b)^k), term by term until the terms vanish."""
    total, term, k = 0.0, 1.0, 0
    while k < 10_000_000:
        k += 1
        term = c_a * c_b * (phi_a * phi_b) ** k
        total += term
        if term < 1e-17 * max(total, 1e-300):
            break
    return min(n / (1.0 + 2.0 * total), float(n))


def true_rho_k(own, axis, shared, dt, k):
    s, bs = SHARED if shared else (0.0, 1.0)
    sig, b, w = own[axis]
    v = s * s + sig * sig + w * w
    return (s * s * math.exp(-bs * k * dt) + sig * sig * math.exp(-b * k * dt)) / v


def true_n_eff(n, dt, own_a, own_b, axis, shared):
    k = np.arange(1, 20000)
    ra = np.array([true_rho_k(own_a, axis, shared, dt, x) for x in k])
    rb = np.array([true_rho_k(own_b, axis, shared, dt, x) for x in k])
    return n / (1.0 + 2.0 * float(np.sum(ra * rb)))


def true_rho(own_a, own_b, axis, shared):
    s = SHARED[0] if shared else 0.0
    va = s * s + sum(v * v for v in (own_a[axis][0], own_a[axis][2]))
    vb = s * s + sum(v * v for v in (own_b[axis][0], own_b[axis][2]))
    return s * s / math.sqrt(va * vb)


class Rules:
    def __init__(self):
        self.fails = 0
        self.counts = {}

    def check(self, rule, ok, what):
        self.counts.setdefault(rule, [0, 0])
        self.counts[rule][0 if ok else 1] += 1
        if not ok:
            self.fails += 1
            print(f"FAIL {rule}: {what}")


def close(a, b, tol):
    return a is not None and b is not None and abs(a - b) <= tol


def check_pair(rules, got, files, own_a, own_b, shared, covered):
    (ua, la), (ub, lb) = fixes(files[0]), fixes(files[1])
    ea, ref = frame_errors(la, None)
    eb, _ = frame_errors(lb, ref)
    common, ia, ib = np.intersect1d(np.array(ua), np.array(ub), assume_unique=True, return_indices=True)
    rules.check("C1", got["common_epochs"] == len(common), f"{got['common_epochs']} common epochs, numpy {len(common)}")
    dt = 1.0  # the simulated logs' step
    for i, axis in enumerate(AXES):
        x, y = ea[ia, i], eb[ib, i]
        d = x - y
        g = got["differences"][axis]
        want = (d.mean(), d.std(ddof=1), math.sqrt(np.mean(d * d)))
        ok = all(close(a, b, 1e-6) for a, b in zip((g["mean_m"], g["std_m"], g["rms_m"]), want)) and g["n"] == len(d)
        rules.check("C2", ok, f"{axis}: {g} against {want}, n {len(d)}")
        k = got["correlation"][axis]
        r = float(np.corrcoef(x, y)[0, 1])
        rules.check("C4", close(k["r"], r, 1e-9), f"{axis}: r {k['r']} against {r}")
        ma, mb = got["rows"][0]["axes"][axis], got["rows"][1]["axes"][axis]
        c = lambda m: m["sigma_m"] ** 2 / (m["sigma_m"] ** 2 + m["white_m"] ** 2)
        ne = n_eff_sum(len(d), c(ma), math.exp(-dt / ma["tau_e_s"]), c(mb), math.exp(-dt / mb["tau_e_s"]))
        z = norm.ppf(0.975)
        lo, hi = math.tanh(math.atanh(r) - z / math.sqrt(ne - 3)), math.tanh(math.atanh(r) + z / math.sqrt(ne - 3))
        ok = close(k["n_eff"], ne, 1e-6 * ne) and close(k["ci_low"], lo, 1e-9) and close(k["ci_high"], hi, 1e-9)
        rules.check("C5", ok, f"{axis}: n_eff {k['n_eff']} [{k['ci_low']}, {k['ci_high']}] against {ne} [{lo}, {hi}]")
        tn = true_n_eff(len(d), dt, own_a, own_b, axis, shared)
        rules.check("C6", 0.5 <= k["n_eff"] / tn <= 2.0, f"{axis}: n_eff {k['n_eff']:.1f} against {tn:.1f} of the true models")
        rho = true_rho(own_a, own_b, axis, shared)
        covered.append(k["ci_low"] <= rho <= k["ci_high"])
    h = np.hypot(ea[ia, 0] - eb[ib, 0], ea[ia, 1] - eb[ib, 1])
    want = (np.percentile(h, 50), np.percentile(h, 95))
    g = got["horizontal"]
    rules.check("C3", close(g["p50_m"], want[0], 1e-6) and close(g["p95_m"], want[1], 1e-6), f"{g} against {want}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true", required=True)
    ap.parse_args()
    rules = Rules()
    covered = []
    with tempfile.TemporaryDirectory() as tmp:
        unshared = os.path.join(tmp, "unshared.nmea")
        simulate(unshared, UNSHARED_SEED, OWN_B, None)
        for sa, sb, sh in PAIRS:
            files = [os.path.join(tmp, f"a{sa}.nmea"), os.path.join(tmp, f"b{sb}.nmea")]
            simulate(files[0], sa, OWN_A, sh)
            simulate(files[1], sb, OWN_B, sh)
            jobs = [(files, OWN_A, OWN_B, True)]
            if sa == PAIRS[0][0]:
                jobs.append(([files[0], unshared], OWN_A, OWN_B, False))
            for fs, oa, ob, shared in jobs:
                out = subprocess.run([BIN, "compare", *fs, "--json"], capture_output=True, check=True).stdout
                doc = json.loads(out)
                pair = dict(doc["pairs"][0], rows=doc["logs"])
                check_pair(rules, pair, fs, oa, ob, shared, covered)
    share = sum(covered) / len(covered)
    rules.check("C7", share >= COVERAGE_MIN, f"{sum(covered)} of {len(covered)} intervals contain the true correlation")
    for rule, (ok, bad) in sorted(rules.counts.items()):
        print(f"{'PASS' if bad == 0 else 'FAIL'} {rule} ({ok} of {ok + bad})")
    print(f"coverage: {sum(covered)} of {len(covered)} intervals contain the true correlation")
    sys.exit(1 if rules.fails else 0)


if __name__ == "__main__":
    main()
