#!/usr/bin/env python3
"""Independent reference for the exact maximum likelihood (src/ml): dense multivariate-normal
restricted log-likelihoods, GLS means and Fisher informations of short series with gaps.

Written from the formulas below (numpy and scipy only), not from the Rust code, which computes
the same quantities in O(n) with a Kalman filter. tests/ml.rs reads the files this writes.

Usage (paths relative to the repository root, found from this file's location):
  .venv/bin/python tests/reference/ml_ref.py --write   writes tests/data/expected/ml/<case>.json
  .venv/bin/python tests/reference/ml_ref.py --check   recomputes every value from the stored
                                                       series and models; exits 1 on a mismatch
                                                       (relative 1e-12) or a failed self-check

Conventions
-----------
 M1. A record x(k), k = 0..n-1, at step dt, null (NaN) where missing. The samples present are
     y = mu 1 + z + v with z the correlated part, v white noise of sd w (w = 0 without a floor),
     and mu an unknown constant.
 M2. Autocovariance of z at lag tau:
       gm1: sigma^2 exp(-beta |tau|);
       gm2: the output of G(s) = (a s + b)/(s^2 + 2 zeta wn s + wn^2) driven by white noise of
       unit two-sided PSD, S(w) = (a^2 w^2 + b^2)/((w^2 + p1^2)(w^2 + p2^2)) with
       p1,2 = wn (zeta -+ sqrt(zeta^2 - 1)) (complex conjugates when zeta < 1). By partial
       fractions S = A1/(w^2 + p1^2) + A2/(w^2 + p2^2), A1 = (b^2 - a^2 p1^2)/(p2^2 - p1^2),
       A2 = (a^2 p2^2 - b^2)/(p2^2 - p1^2), and (1/2pi) int e^{iwt}/(w^2 + p^2) dw = e^{-p|t|}/(2p):
       R(tau) = Re[A1 e^{-p1|tau|}/(2 p1) + A2 e^{-p2|tau|}/(2 p2)].
     The self-check compares R(tau) with (1/pi) int_0^inf S(w) cos(w tau) dw (scipy quad).
 M3. Sigma = R(|t_i - t_j|) + w^2 I over the samples present. Restricted (diffuse-mean)
     log-likelihood, with s11 = 1'Sigma^-1 1, s1y = 1'Sigma^-1 y, syy = y'Sigma^-1 y:
       ln L_R = -1/2 [(n-1) ln 2pi + ln det Sigma + ln s11 + syy - s1y^2/s11],
     the GLS mean mu = s1y/s11 and its standard error 1/sqrt(s11). Dense Cholesky (scipy).
 M4. Fisher information (mean known; its block is decoupled) in the natural log-parameters
     theta: gm1 (ln sigma, ln beta[, ln w]), gm2 (ln a, ln b, ln wn, ln zeta[, ln w]), ln w only
     when the model has a floor: I_ij = 1/2 tr(Sigma^-1 dSigma_i Sigma^-1 dSigma_j), dSigma_i by
     central differences of step 1e-5 in theta_i of the analytic Sigma.
 M5. Cases: a fixed gap pattern on n = 200 (missing 10-13, 40-41, 77-82, 120-149, 190), data
     drawn from the case's model (numpy default_rng(seed), Cholesky of Sigma, mean 3.0), each
     evaluated at the drawing model and at a perturbed one (rates x 1.3, scales x 0.8, w x 1.5).
"""

import argparse
import json
import math
import pathlib
import sys

import numpy as np
from scipy import integrate
from scipy.linalg import cho_factor, cho_solve

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = ROOT / "tests" / "data" / "expected" / "ml"
N = 200
MISSING = set(range(10, 14)) | {40, 41} | set(range(77, 83)) | set(range(120, 150)) | {190}
MEAN = 3.0

CASES = [
    ("gm1", 1.0, {"sigma_m": 2.0, "beta_per_s": 0.05}, 1),
    ("gm1_white", 1.0, {"sigma_m": 2.0, "beta_per_s": 0.05, "white_m": 0.5}, 2),
    ("gm2", 1.0, {"a": 0.3, "b": 0.02, "zeta": 2.0, "omega_n_rad_s": 0.1}, 3),
    ("gm2_white", 0.5, {"a": 0.3, "b": 0.02, "zeta": 2.0, "omega_n_rad_s": 0.1, "white_m": 0.1}, 4),
    ("gm2_underdamped_white", 1.0, {"a": 0.5, "b": 0.1, "zeta": 0.4, "omega_n_rad_s": 0.3, "white_m": 0.05}, 5),
]


def is_gm1(m):
    return "sigma_m" in m


def acov(m, tau):
    """M2: the correlated part's autocovariance at lags tau (array)."""
    tau = np.abs(np.asarray(tau, dtype=float))
    if is_gm1(m):
        return m["sigma_m"] ** 2 * np.exp(-m["beta_per_s"] * tau)
    a, b, z, wn = m["a"], m["b"], m["zeta"], m["omega_n_rad_s"]
    q = np.sqrt(complex(z * z - 1.0))
    p1, p2 = wn * (z - q), wn * (z + q)
    d = p2 * p2 - p1 * p1
    a1 = (b * b - a * a * p1 * p1) / d
    a2 = (a * a * p2 * p2 - b * b) / d
    return np.real(a1 * np.exp(-p1 * tau) / (2 * p1) + a2 * np.exp(-p2 * tau) / (2 * p2))


def psd(m, w):
    if is_gm1(m):
        s, b = m["sigma_m"], m["beta_per_s"]
        return 2 * s * s * b / (w * w + b * b)
    a, b, z, wn = m["a"], m["b"], m["zeta"], m["omega_n_rad_s"]
    return (a * a * w * w + b * b) / (w**4 + 2 * wn * wn * (2 * z * z - 1) * w * w + wn**4)


def self_check(m):
    """R(tau) against the inverse Fourier transform of S by quadrature."""
    worst = 0.0
    r0 = float(acov(m, 0.0))
    for tau in [0.0, 0.7, 3.0, 11.0]:
        if tau == 0.0:
            v, _ = integrate.quad(lambda w: psd(m, w), 0, np.inf, epsabs=0, epsrel=1e-12, limit=500)
        else:
            v, _ = integrate.quad(lambda w: psd(m, w), 0, np.inf, weight="cos", wvar=tau, epsabs=1e-11 * r0, limlst=200)
        v /= math.pi
        r = float(acov(m, tau))
        worst = max(worst, abs(v - r) / r0)
    return worst


def sigma_matrix(m, idx, dt):
    t = np.asarray(idx, dtype=float) * dt
    s = acov(m, t[:, None] - t[None, :])
    return s + m.get("white_m", 0.0) ** 2 * np.eye(len(idx))


def restricted(m, x, dt):
    """M3."""
    idx = [i for i, v in enumerate(x) if v is not None]
    y = np.array([x[i] for i in idx])
    n = len(y)
    c = cho_factor(sigma_matrix(m, idx, dt), lower=True)
    logdet = 2.0 * np.sum(np.log(np.diag(c[0])))
    one = np.ones(n)
    si1, siy = cho_solve(c, one), cho_solve(c, y)
    s11, s1y, syy = one @ si1, one @ siy, y @ siy
    ll = -0.5 * ((n - 1) * math.log(2 * math.pi) + logdet + math.log(s11) + syy - s1y * s1y / s11)
    return ll, s1y / s11, 1.0 / math.sqrt(s11)


def theta_names(m):
    names = ["ln_sigma_m", "ln_beta"] if is_gm1(m) else ["ln_a", "ln_b", "ln_omega_n", "ln_zeta"]
    return names + (["ln_white_m"] if m.get("white_m", 0.0) > 0 else [])


KEYS = {"ln_sigma_m": "sigma_m", "ln_beta": "beta_per_s", "ln_a": "a", "ln_b": "b", "ln_omega_n": "omega_n_rad_s", "ln_zeta": "zeta", "ln_white_m": "white_m"}


def fisher(m, x, dt):
    """M4."""
    idx = [i for i, v in enumerate(x) if v is not None]
    names = theta_names(m)
    c = cho_factor(sigma_matrix(m, idx, dt), lower=True)
    h = 1e-5
    ds = []
    for nm in names:
        up, dn = dict(m), dict(m)
        up[KEYS[nm]] = m[KEYS[nm]] * math.exp(h)
        dn[KEYS[nm]] = m[KEYS[nm]] * math.exp(-h)
        ds.append(cho_solve(c, (sigma_matrix(up, idx, dt) - sigma_matrix(dn, idx, dt)) / (2 * h)))
    p = len(names)
    info = [[0.5 * float(np.sum(ds[i] * ds[j].T)) for j in range(p)] for i in range(p)]
    return names, info


def perturbed(m):
    out = {}
    for k, v in m.items():
        out[k] = v * (1.3 if k in ("beta_per_s", "omega_n_rad_s") else 0.8 if k in ("sigma_m", "a", "b") else 1.5 if k == "white_m" else 1.0)
    return out


def evaluate(models, x, dt):
    out = []
    for m in models:
        ll, mu, se = restricted(m, x, dt)
        names, info = fisher(m, x, dt)
        out.append({"model": m, "log_likelihood": ll, "mean_m": mu, "mean_m_se": se, "fisher_information": {"params": names, "matrix": info}})
    return out


def draw(m, dt, seed):
    idx = [i for i in range(N) if i not in MISSING]
    l = np.linalg.cholesky(sigma_matrix(m, idx, dt))
    y = MEAN + l @ np.random.default_rng(seed).standard_normal(len(idx))
    x = [None] * N
    for i, v in zip(idx, y):
        x[i] = float(v)
    return x


def close(a, b, tol=1e-12):
    if isinstance(a, dict):
        return all(close(a[k], b[k], tol) for k in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(close(u, v, tol) for u, v in zip(a, b))
    if isinstance(a, str) or a is None:
        return a == b
    return abs(a - b) <= tol * max(1.0, abs(a), abs(b))


def main():
    ap = argparse.ArgumentParser()
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--write", action="store_true")
    g.add_argument("--check", action="store_true")
    args = ap.parse_args()
    ok = True
    for name, dt, m, seed in CASES:
        err = self_check(m)
        if not err < 1e-8:
            print(f"{name}: autocovariance differs from the PSD's inverse transform by {err:.2e}")
            ok = False
        path = OUT / f"{name}.json"
        if args.write:
            x = draw(m, dt, seed)
            doc = {"name": name, "dt_s": dt, "x": x, "evaluations": evaluate([m, perturbed(m)], x, dt)}
            OUT.mkdir(parents=True, exist_ok=True)
            path.write_text(json.dumps(doc, indent=1) + "\n")
            print(f"wrote {path.relative_to(ROOT)}")
        else:
            if not path.exists():
                print(f"{path} missing")
                ok = False
                continue
            doc = json.loads(path.read_text())
            got = evaluate([e["model"] for e in doc["evaluations"]], doc["x"], doc["dt_s"])
            if not close(doc["evaluations"], got):
                print(f"{name}: stored values differ from the recomputed ones")
                ok = False
            else:
                print(f"{name}: ok")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
