#!/usr/bin/env python3
"""Independent reference vectors for the Kalman filters of issue 5 (FilterPy, numpy, scipy).

Written from the paper's section 4 and ../shared/paper/NOTES.md, not from the Rust code. On a
record simulated here with numpy's own generator (PCG64, seed 2012), it runs:
  - FilterPy KalmanFilter: the hybrid filter (state augmentation + measurement differencing)
    with predict() + update_correlated(); FilterPy's M is E[w(k-1) s(k)^T], the S of
    Simon 7.1 and of the Rust core, so M = S = Q_a A^T; k = 0 is an ordinary update() with
    H0 = C_a, R0 = diag(0, D);
  - FilterPy update() for the augmented filter (R = diag(eps, D)) and the naive filter
    (3 states, R = diag(V/(1-Psi^2), D));
  - numpy: the conditional mean and covariance E[x(k) | z(0..k)] from the joint Gaussian of the
    whole trajectory, one Cholesky solve per k (scipy.linalg.cho_solve);
  - scipy.linalg.solve_discrete_are: the steady-state P+ and gain of the hybrid filter.

Usage (paths relative to the repository root):
  python3 tests/reference/kalman_ref.py --write   writes tests/data/expected/kalman/filterpy.json
  python3 tests/reference/kalman_ref.py --check   exits 1 if that file is not what this computes
"""
import argparse
import json
import os
import sys

import numpy as np
import scipy.linalg
from filterpy.kalman import KalmanFilter

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUT = os.path.join(ROOT, "tests", "data", "expected", "kalman", "filterpy.json")

STEPS = 300
SEED = 2012
DT, Q, D, V, PSI = 0.05, 0.001 ** 2, 0.01 ** 2, 0.03 ** 2, 0.999925
X0 = [0.0, 0.0, 0.0]
P0 = [1.0, 0.01, 0.0001]
EPS = 1e-9


def model():
    t = DT
    phi = np.array([[1, t, t * t / 2], [0, 1, t], [0, 0, 1]], dtype=float)
    q = Q * np.array([[t**5 / 20, t**4 / 8, t**3 / 6],
                      [t**4 / 8, t**3 / 3, t**2 / 2],
                      [t**3 / 6, t**2 / 2, t]])
    phi_a = np.zeros((4, 4)); phi_a[:3, :3] = phi; phi_a[3, 3] = PSI
    q_a = np.zeros((4, 4)); q_a[:3, :3] = q; q_a[3, 3] = V
    c_a = np.array([[1.0, 0, 0, 1], [0, 1, 0, 0]])
    n = np.array([[1.0, 0], [0, 0]])
    a = PSI * n @ c_a @ np.linalg.inv(phi_a)           # A = Psi N C_a Phi_a^-1
    h = c_a - a
    r = a @ q_a @ a.T + np.diag([0.0, D])             # NOTES.md: no extra V
    s = q_a @ a.T
    return phi, q, phi_a, q_a, c_a, h, r, s


def simulate(phi, q):
    rng = np.random.Generator(np.random.PCG64(SEED))
    ev = V / (1 - PSI * PSI)
    x = np.array(X0) + np.sqrt(P0) * rng.standard_normal(3)
    e = np.sqrt(ev) * rng.standard_normal()
    lq = np.linalg.cholesky(q)
    zp, zv = [], []
    for _ in range(STEPS):
        zp.append(x[0] + e)
        zv.append(x[1] + np.sqrt(D) * rng.standard_normal())
        x = phi @ x + lq @ rng.standard_normal(3)
        e = PSI * e + np.sqrt(V) * rng.standard_normal()
    return np.array(zp), np.array(zv)


def out_of(xs, ps):
    xs, ps = np.array(xs), np.array(ps)
    return {"p": xs[:, 0].tolist(), "v": xs[:, 1].tolist(), "a": xs[:, 2].tolist(),
            "var_p": ps[:, 0, 0].tolist(), "var_v": ps[:, 1, 1].tolist(), "var_a": ps[:, 2, 2].tolist()}


def filterpy_hybrid(phi_a, q_a, c_a, h, r, s, zp, zv):
    kf = KalmanFilter(dim_x=4, dim_z=2)
    kf.x = np.array([X0[0], X0[1], X0[2], 0.0])
    kf.P = np.diag(P0 + [V / (1 - PSI * PSI)])
    kf.F, kf.Q, kf.M = phi_a, q_a, s
    xs, ps = [], []
    for k in range(STEPS):
        if k == 0:
            kf.update(np.array([zp[0], zv[0]]), R=np.diag([0.0, D]), H=c_a)
        else:
            kf.predict()
            kf.update_correlated(np.array([zp[k] - PSI * zp[k - 1], zv[k]]), R=r, H=h)
        xs.append(kf.x.copy()); ps.append(kf.P.copy())
    return out_of(xs, ps)


def filterpy_ordinary(f, q, hm, rm, x0, p0, zp, zv):
    kf = KalmanFilter(dim_x=len(x0), dim_z=2)
    kf.x, kf.P, kf.F, kf.Q, kf.H, kf.R = np.array(x0), np.diag(p0), f, q, hm, rm
    xs, ps = [], []
    for k in range(STEPS):
        if k > 0:
            kf.predict()
        kf.update(np.array([zp[k], zv[k]]))
        xs.append(kf.x.copy()); ps.append(kf.P.copy())
    return out_of(xs, ps)


def batch(phi_a, q_a, c_a, zp, zv):
    """E[x(k) | z(0..k)] and its covariance from the joint Gaussian of the whole trajectory."""
    n = STEPS
    m0 = np.array(X0 + [0.0])
    p = np.diag(P0 + [V / (1 - PSI * PSI)])
    means, covs = [m0], [p]
    for _ in range(1, n):
        means.append(phi_a @ means[-1]); covs.append(phi_a @ covs[-1] @ phi_a.T + q_a)
    # Cov(x_i, x_j) = Phi_a^(i-j) P_j for i >= j.
    powers = [np.eye(4)]
    for _ in range(1, n):
        powers.append(phi_a @ powers[-1])
    cross = lambda i, j: powers[i - j] @ covs[j] if i >= j else (powers[j - i] @ covs[i]).T
    rz = np.diag([0.0, D])
    szz = np.zeros((2 * n, 2 * n))
    for i in range(n):
        for j in range(n):
            szz[2 * i:2 * i + 2, 2 * j:2 * j + 2] = c_a @ cross(i, j) @ c_a.T + (rz if i == j else 0)
    z = np.column_stack([zp, zv]).reshape(-1)
    mz = np.concatenate([c_a @ m for m in means])
    xs, ps = [], []
    for k in range(n):
        nz = 2 * (k + 1)
        sxz = np.hstack([cross(k, j) @ c_a.T for j in range(k + 1)])
        cf = scipy.linalg.cho_factor(szz[:nz, :nz], lower=True)
        xs.append(means[k] + sxz @ scipy.linalg.cho_solve(cf, z[:nz] - mz[:nz]))
        ps.append(covs[k] - sxz @ scipy.linalg.cho_solve(cf, sxz.T))
    return out_of(xs, ps)


def riccati(phi_a, q_a, h, r, s):
    """Steady P+ of the hybrid: the predictor on x(k-1) with y(k) = H Phi x(k-1) + (H w + s),
    R1 = H Q H^T + H S + S^T H^T + R, cross-covariance M1 = Q H^T + S, is the DARE
    X = Phi X Phi^T - (Phi X H1^T + M1)(R1 + H1 X H1^T)^-1 (.)^T + Q, scipy's form with
    a = Phi^T, b = H1^T, s = M1."""
    h1 = h @ phi_a
    r1 = h @ q_a @ h.T + h @ s + s.T @ h.T + r
    m1 = q_a @ h.T + s
    x = scipy.linalg.solve_discrete_are(phi_a.T, h1.T, q_a, r1, s=m1)
    pm = phi_a @ x @ phi_a.T + q_a
    sig = h @ pm @ h.T + h @ s + s.T @ h.T + r
    k = (pm @ h.T + s) @ np.linalg.inv(sig)
    return {"gain": k.reshape(-1).tolist(), "p_post": x.reshape(-1).tolist()}


def compute():
    phi, q, phi_a, q_a, c_a, h, r, s = model()
    zp, zv = simulate(phi, q)
    ev = V / (1 - PSI * PSI)
    c = np.array([[1.0, 0, 0], [0, 1, 0]])
    return {
        "about": "tests/reference/kalman_ref.py: FilterPy 1.4.5 / numpy / scipy reference; "
                 "estimates p, v, a and the diagonal of the covariance per step",
        "model": {"dt_s": DT, "q": Q, "d": D, "v": V, "psi": PSI},
        "prior": {"x0": X0, "p0": P0},
        "eps": EPS,
        "seed": SEED,
        "z_pos": zp.tolist(),
        "z_vel": zv.tolist(),
        "filterpy_update_correlated": filterpy_hybrid(phi_a, q_a, c_a, h, r, s, zp, zv),
        "filterpy_augmented": filterpy_ordinary(phi_a, q_a, c_a, np.diag([EPS, D]), X0 + [0.0], P0 + [ev], zp, zv),
        "filterpy_naive": filterpy_ordinary(phi, q, c, np.diag([ev, D]), X0, P0, zp, zv),
        "numpy_batch": batch(phi_a, q_a, c_a, zp, zv),
        "scipy_riccati": riccati(phi_a, q_a, h, r, s),
    }


def max_rel_diff(a, b, path=""):
    if isinstance(a, dict):
        if set(a) != set(b):
            return float("inf"), path + " keys"
        return max((max_rel_diff(a[k], b[k], path + "." + k) for k in a), key=lambda t: t[0], default=(0.0, path))
    if isinstance(a, list):
        if len(a) != len(b):
            return float("inf"), path + " length"
        return max((max_rel_diff(x, y, "%s[%d]" % (path, i)) for i, (x, y) in enumerate(zip(a, b))), key=lambda t: t[0], default=(0.0, path))
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return abs(a - b) / max(abs(a), abs(b), 1e-300) if a != b else 0.0, path
    return (0.0 if a == b else float("inf")), path


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--write", action="store_true")
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args(argv)
    if not (a.write or a.check):
        ap.error("give --write or --check")
    got = compute()
    if a.write:
        os.makedirs(os.path.dirname(OUT), exist_ok=True)
        with open(OUT, "w") as fh:
            json.dump(got, fh)
            fh.write("\n")
        print("wrote", os.path.relpath(OUT, ROOT))
        return 0
    try:
        with open(OUT) as fh:
            want = json.load(fh)
    except (OSError, ValueError) as err:
        print("FAIL filterpy.json: %s" % err)
        print("0 passed, 1 failed")
        return 1
    # Same versions give the same numbers; allow for a different BLAS in the last bits.
    d, where = max_rel_diff(got, want)
    if d > 1e-9:
        print("FAIL filterpy.json: largest relative difference %.3g at %s" % (d, where))
        print("0 passed, 1 failed")
        return 1
    print("1 passed, 0 failed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
