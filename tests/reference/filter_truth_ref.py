#!/usr/bin/env python3
"""Independent reference of the filter of a vehicle against its truth (issue 12).

Written from the paper's equations (section 4, with ../shared/paper/NOTES.md's errata) and the
issue, not from the Rust code. On seeded simulated drives (gpsnoise simulate --drive
--truth-out, the paper's Table 2 errors, a lever arm) the log is aligned to its truth by
truth_ref.py (pynmea2, pyproj, numpy: the lever arm and time offset removed), then here:

  F1. Frame: North/East/Up at the truth's first matched epoch (pyproj). Vehicle position
      z = R0 (T + Rk^T e - X0), truth t = R0 (T - X0), velocity v = R0 Rk^T [vN, vE, 0]; T the
      truth's ECEF, e the error (log - truth, offsets removed) in the frame Rk at T.
  F2. q of each axis: mean of the truth's third differences squared over 11 h^5 / 20 (white
      jerk through three boxcars: the quadratic B-spline's integral of squares).
  F3. Per horizontal axis, FilterPy: the hybrid filter (state [p, v, a, e] augmented with the
      GM1 error, measurement differencing y = z(k) - Psi z(k-1), H = C_a - A, A = Psi N C_a
      Phi_a^-1, R = A Q_a A^T + diag(0, D), S = Q_a A^T: update_correlated), k = 0 an ordinary
      update with R = diag(0, D); the prior p, v, a ~ N(0, diag(1e4, 1, 1e-2)), e ~ N(0, sigma^2);
      RTS smoothing of its posteriors (numpy); the naive filter (3 states, R = diag(sigma^2, D)).
  F4. RMS of raw, filtered, smoothed, naive minus t at the matched epochs; NEES of the filter:
      mean of (p - t)^2 / P_pp (the simulated truth has no sigma of its own).

  python3 tests/reference/filter_truth_ref.py --check   the CLI's `filter --truth --json` against
        this on the drives: RMS and NEES to 1e-9 relative, q to 1e-6; PASS/FAIL per rule.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import pyproj
from filterpy.kalman import KalmanFilter

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import summary_ref as R  # noqa: E402
import truth_ref as T  # noqa: E402

_GEO = pyproj.Transformer.from_crs("EPSG:4979", "EPSG:4978", always_xy=True)
TABLE2 = {"north": (4.053, 0.0023), "east": (3.023, 0.0020), "up": (10.93, 0.0016)}
VEL_SIGMA = 0.03
P0 = [1e4, 1.0, 1e-2]


def lat_lon(x):
    lon, lat, _ = _GEO.transform(x[:, 0], x[:, 1], x[:, 2], direction="INVERSE")
    return np.atleast_1d(lat), np.atleast_1d(lon)


def vehicle(d):
    """F1: (t_s, z, v, t) of the matched epochs, in the frame at the first."""
    ok = d["matched"]
    tx = d["align"]["ecef"][ok]
    e = d["errors"][ok]
    lat, lon = lat_lon(tx)
    r0 = R.enu_matrix(lat[0], lon[0])
    rk = np.stack([R.enu_matrix(a, b) for a, b in zip(lat, lon)])
    pos = tx + np.einsum("nji,nj->ni", rk, e)
    z = (pos - tx[0]) @ r0.T
    t = (tx - tx[0]) @ r0.T
    vel = d["log"]["vel"][ok]
    v = np.einsum("ij,nj->ni", r0, np.einsum("nji,nj->ni", rk, np.column_stack([vel, np.zeros(len(vel))])))
    t_s = (d["log"]["t_ms"][ok] - d["log"]["t_ms"][ok][0]) / 1000.0
    return t_s, z, v, t


def q_hat(t, h):
    """F2."""
    d3 = t[3:] - 3 * t[2:-1] + 3 * t[1:-2] - t[:-3]
    return float(np.mean(d3 * d3) / (11.0 / 20.0 * h**5))


def matrices(dt, q, sigma, beta):
    psi = np.exp(-beta * dt)
    v = sigma * sigma * (1 - psi * psi)
    phi = np.array([[1, dt, dt * dt / 2], [0, 1, dt], [0, 0, 1]], dtype=float)
    qm = q * np.array([[dt**5 / 20, dt**4 / 8, dt**3 / 6], [dt**4 / 8, dt**3 / 3, dt**2 / 2], [dt**3 / 6, dt**2 / 2, dt]])
    phi_a = np.zeros((4, 4)); phi_a[:3, :3] = phi; phi_a[3, 3] = psi
    q_a = np.zeros((4, 4)); q_a[:3, :3] = qm; q_a[3, 3] = v
    return psi, phi, qm, phi_a, q_a


def filters(zp, zv, dt, q, sigma, beta):
    """F3 on one axis: filtered p and P_pp, smoothed p, naive p."""
    d = VEL_SIGMA ** 2
    psi, phi, qm, phi_a, q_a = matrices(dt, q, sigma, beta)
    c_a = np.array([[1.0, 0, 0, 1], [0, 1, 0, 0]])
    a = psi * np.array([[1.0, 0], [0, 0]]) @ c_a @ np.linalg.inv(phi_a)
    h, r, s = c_a - a, a @ q_a @ a.T + np.diag([0.0, d]), q_a @ a.T
    kf = KalmanFilter(dim_x=4, dim_z=2)
    kf.x = np.zeros(4)
    kf.P = np.diag(P0 + [sigma * sigma])
    kf.F, kf.Q, kf.M = phi_a, q_a, s
    xs, ps = [], []
    for k in range(len(zp)):
        if k == 0:
            kf.update(np.array([zp[0], zv[0]]), R=np.diag([0.0, d]), H=c_a)
        else:
            kf.predict()
            kf.update_correlated(np.array([zp[k] - psi * zp[k - 1], zv[k]]), R=r, H=h)
        xs.append(kf.x.copy()); ps.append(kf.P.copy())
    # RTS on the posteriors E[x(k) | z(0..k)].
    xsm, psm = xs[-1].copy(), ps[-1]
    smooth = [xsm[0]]
    for k in range(len(zp) - 2, -1, -1):
        pp = phi_a @ ps[k] @ phi_a.T + q_a
        g = ps[k] @ phi_a.T @ np.linalg.inv(pp)
        xsm = xs[k] + g @ (xsm - phi_a @ xs[k])
        smooth.append(xsm[0])
    nv = KalmanFilter(dim_x=3, dim_z=2)
    nv.x, nv.P, nv.F, nv.Q = np.zeros(3), np.diag(P0), phi, qm
    nv.H, nv.R = np.array([[1.0, 0, 0], [0, 1, 0]]), np.diag([sigma * sigma, d])
    naive = []
    for k in range(len(zp)):
        if k > 0:
            nv.predict()
        nv.update(np.array([zp[k], zv[k]]))
        naive.append(nv.x[0])
    return np.array([x[0] for x in xs]), np.array([p[0, 0] for p in ps]), np.array(smooth[::-1]), np.array(naive)


def reference(log, truth):
    """F1-F4 for a drive: per horizontal axis q, RMS and mean NEES."""
    _, d = T.against(log, truth)
    t_s, z, v, t = vehicle(d)
    dt = float(np.median(np.diff(t_s)))
    assert np.allclose(np.diff(t_s), dt), "the reference takes a drive without gaps"
    out = {}
    for i, axis in enumerate(["north", "east"]):
        q = q_hat(t[:, i], dt)
        f, pf, sm, nv = filters(z[:, i], v[:, i], dt, q, *TABLE2[axis])
        rms = lambda x: float(np.sqrt(np.mean((x - t[:, i]) ** 2)))  # noqa: E731
        out[axis] = {"q": q, "raw_m": rms(z[:, i]), "filtered_m": rms(f), "smoothed_m": rms(sm), "naive_m": rms(nv),
                     "nees": float(np.mean((f - t[:, i]) ** 2 / pf))}
    return out


def cli(log, truth, extra):
    models = []
    for axis, (s, b) in TABLE2.items():
        models += ["--model-" + axis, "%r,%r" % (s, b)]
    args = [T.BIN, "filter", log, "--truth", truth, "--json", "--vel-sigma-north", repr(VEL_SIGMA), "--vel-sigma-east", repr(VEL_SIGMA)] + models + extra
    return json.loads(subprocess.run(args, check=True, capture_output=True).stdout)


def check(tmp):
    ok = T.Rules()
    rel = lambda a, b: abs(a - b) / max(abs(b), 1e-300)  # noqa: E731
    for seed, arm in [(2, "0.8,-0.3"), (5, "0,0"), (11, "-0.5,0.4")]:
        log, truth, _ = T.simulate(tmp, "f%d" % seed, ["--hours", "0.25", "--seed", str(seed), "--lever-arm", arm])
        ref = reference(log, truth)
        own_q = cli(log, truth, [])
        for axis in ["north", "east"]:
            r = ref[axis]
            qc = own_q["axes"][axis]["model"]["q_m2_s5"]
            ok("seed %d %s q from the truth" % (seed, axis), rel(qc, r["q"]) < 1e-6 and own_q["axes"][axis]["truth"]["q_source"] == "truth_motion",
               "%r vs %r" % (qc, r["q"]))
            # The same q in both filters: the reference's, given.
            c = cli(log, truth, ["--q", repr(r["q"])])["axes"][axis]
            worst = max(rel(c["rms"][k], r[k]) for k in ["raw_m", "filtered_m", "smoothed_m", "naive_m"])
            ok("seed %d %s RMS against the truth" % (seed, axis), c["rms"]["about"] == "truth" and worst < 1e-9,
               "raw %.4f filtered %.4f smoothed %.4f naive %.4f m, worst relative difference %.1e"
               % (r["raw_m"], r["filtered_m"], r["smoothed_m"], r["naive_m"], worst))
            ok("seed %d %s NEES" % (seed, axis), rel(c["truth"]["nees_filtered"]["mean"], r["nees"]) < 1e-9,
               "%r vs %r" % (c["truth"]["nees_filtered"]["mean"], r["nees"]))
    return ok.bad


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true", help="the CLI's filter --truth against this reference")
    a = ap.parse_args(argv)
    if not a.check:
        ap.print_help()
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        bad = check(tmp)
    print("filter_truth_ref: %s" % ("FAIL (%d)" % bad if bad else "PASS"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
