#!/usr/bin/env python3
"""Independent reference for the model fits: scipy.optimize.curve_fit on the core's log bins.

For every bins file tests/data/expected/fit/<name>.bins.json (written by
`gpsnoise fit --series tests/data/series/<name>.csv --dt DT --json`; it holds `dt_s` and
`bins: {omega_rad_s, y, s}`), fits the sampled (aliased) Gauss-Markov spectra below with
scipy.optimize.curve_fit(f, omega, y, p0, sigma=s, absolute_sigma=True, method='lm') from several
starting points, keeps the smallest chi^2 and writes tests/data/expected/fit/<name>.curve_fit.json.
It is written from the conventions in the issue, without looking at the Rust fitting code.

Usage (paths relative to the repository root, found from this file's location):
  python3 tests/reference/fit_ref.py --write          writes <name>.curve_fit.json next to
                                                      every <name>.bins.json
  python3 tests/reference/fit_ref.py --check          exits 1 if a curve_fit file is missing or
                                                      not what this script computes, or a
                                                      self-check of the model spectra fails
  python3 tests/reference/fit_ref.py --self-check     only the model-spectrum self-checks
  python3 tests/reference/fit_ref.py --dev-bins DIR   writes DIR/gm1_white.bins.json from
                                                      scipy.signal.welch + this script's own log
                                                      binning (for development only)
  --bins-dir DIR   read (and write next to) bins files in DIR instead of tests/data/expected/fit

Conventions
-----------
 F1. PSD: two-sided S(w) per rad/s (x^2 s). Fitted quantity y_i = ln S_i - log_bias_i (the
     bias-corrected log of the bin mean), weight 1/s_i with s_i = sqrt(trigamma(nu_i / 2));
     residual_i = (y_i - ln S_model(w_i; theta)) / s_i, chi^2 = sum residual_i^2. The script takes
     y and s from the bins file as they are (`bins` at the top level or under `fit`, i.e. the whole
     `gpsnoise fit --json` output). When the file carries `dof`, s is recomputed with
     scipy.special.polygamma(1, dof/2) (must agree to 1e-8; the difference is recorded as
     s_vs_scipy_trigamma_max_rel_diff); with psd/log_bias too, y as well (1e-12). When
     tests/data/series/<name>.csv exists, the bins are also recomputed from it with scipy.signal.welch
     and this script's binning ("bins_vs_scipy", see welch_bins: the core's default PSD options
     assumed; the first FFT bin k_min, 3 in the issue and 2 in the core as of writing, is read off
     the file's first bin).
 F2. gm1 (first-order Gauss-Markov, sampled at dt, plus white noise of sd w):
       S(w) = dt sigma^2 (1 - Psi^2) / (1 - 2 Psi cos(w dt) + Psi^2) + w^2 dt,  Psi = exp(-beta dt)
     evaluated as dt sigma^2 (1-Psi)(1+Psi) / ((1-Psi)^2 + 4 Psi sin^2(w dt/2)), 1-Psi = -expm1(-beta dt).
     theta = (ln sigma, ln beta, ln w); "gm1_nowhite": theta = (ln sigma, ln beta), no w^2 dt.
 F3. gm2 (eq. 9-10): G(s) = (a s + b)/(s^2 + 2 zeta wn s + wn^2) driven by unit white noise.
     State x = [xi, xi'], A = [[0, 1], [-wn^2, -2 zeta wn]], B = [0, 1]^T, output c = [b, a];
     stationary covariance P = diag(1/(4 zeta wn^3), 1/(4 zeta wn)) (A P + P A^T + B B^T = 0);
     R(tau) = c expm(A tau) P c^T for tau >= 0, R(-tau) = R(tau). Sampled spectrum
       S_d(w) = dt sum_k R(k dt) e^{-i w k dt} = dt (2 Re[c (I - Phi e^{-i w dt})^{-1} P c^T] - c P c^T),
     Phi = scipy.linalg.expm(A dt); plus w^2 dt. theta = (ln a, ln b, ln wn, ln zeta, ln w);
     "gm2_nowhite": theta = (ln a, ln b, ln wn, ln zeta). Poles -wn (zeta -+ sqrt(zeta^2 - 1)) (two
     real poles when zeta > 1), zero -b/a.
     The self-check (--self-check, also run by --write/--check) compares it with the brute-force
     dt sum_{|k|<=K} R(|k| dt) e^{-i w k dt} (expm(A k dt) for every lag, K from the slowest pole),
     with a gm1 in the pole-zero-cancelled case, with (1/2pi) int S_d dw = c P c^T, and with the
     aliased continuous spectrum sum_m |G(i(w + 2 pi m/dt))|^2 (Poisson summation; |m| <= 1e5 plus
     the a^2/w^2 tail), |G(iw)|^2 = (b^2 + a^2 w^2)/(w^4 + 2 wn^2 (2 zeta^2 - 1) w^2 + wn^4).
 F4. Starting points (all are tried; the smallest chi^2 wins): S_lo = exp(mean of the first
     three y), S_hi = exp(mean of the last three y). gm1: beta on 8 log-spaced values from
     w_min/10 to w_max, sigma from S_lo = 2 sigma^2/beta, w = sqrt(S_hi/dt)/2.
     gm2: wn on 6 log-spaced values from w_min/3 to w_max, zeta in {0.3, 0.7, 2, 8, 30},
     b = wn^2 sqrt(S_lo), a = b/wn, w as gm1. curve_fit(..., method='lm', ftol=xtol=1e-14,
     gtol=0, maxfev=20000); a start that raises or gives a non-finite chi^2 is skipped.
 F5. Uncertainty: "cov" is curve_fit's pcov with absolute_sigma=True, i.e. (J^T J)^{-1} of the
     weighted residuals at the optimum (MINPACK's forward-difference Jacobian). "cov_central_diff"
     is the same from this script's own central-difference Jacobian (step 1e-5 in theta), as a check
     of pcov. Standard errors are unscaled: X_se = X * sqrt(cov[i][i]) for X = exp(theta_i) (delta
     method). "cov_scale" = max(1, chi2/(n - p)) is given for a caller that scales (it is not applied).
 F6. --check recomputes and compares: theta, chi2 and the parameters to 1e-8 relative, cov and the
     standard errors to 1e-6 relative (floor 1e-12 of the largest magnitude); versions are ignored.
"""

import os

# One BLAS thread: the fits solve tiny (2x2) systems, and OpenBLAS's thread pool on a busy
# 2-core machine made them 6-15x slower (must be set before numpy is imported).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import argparse
import json
import math
import sys
import warnings

import numpy as np
import scipy
import scipy.linalg
import scipy.optimize
import scipy.signal
import scipy.special

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FIT_DIR = os.path.join(ROOT, "tests", "data", "expected", "fit")
SERIES_DIR = os.path.join(ROOT, "tests", "data", "series")
RTOL_VALUE = 1e-8
RTOL_COV = 1e-6
CF_KW = dict(method="lm", ftol=1e-14, xtol=1e-14, gtol=0.0, maxfev=20000)

# ---------------------------------------------------------------------------------------------
# Model spectra (two-sided, per rad/s)


def gm1_psd(omega, dt, sigma, beta):
    omega = np.asarray(omega, float)
    psi = math.exp(-beta * dt)
    one_m = -math.expm1(-beta * dt)                      # 1 - Psi without cancellation
    den = one_m * one_m + 4.0 * psi * np.sin(0.5 * omega * dt) ** 2
    return dt * sigma * sigma * one_m * (1.0 + psi) / den


def gm2_matrices(a, b, wn, zeta):
    A = np.array([[0.0, 1.0], [-wn * wn, -2.0 * zeta * wn]])
    P = np.diag([1.0 / (4.0 * zeta * wn ** 3), 1.0 / (4.0 * zeta * wn)])
    c = np.array([b, a])
    return A, P, c


def gm2_psd(omega, dt, a, b, wn, zeta):
    """dt (2 Re[c (I - Phi z)^{-1} P c^T] - c P c^T), z = exp(-i w dt)."""
    omega = np.asarray(omega, float)
    A, P, c = gm2_matrices(a, b, wn, zeta)
    phi = scipy.linalg.expm(A * dt)
    z = np.exp(-1j * omega * dt)
    M = np.eye(2)[None, :, :] - z[:, None, None] * phi[None, :, :]
    v = np.broadcast_to((P @ c).astype(complex), (len(omega), 2))[..., None]
    x = np.linalg.solve(M, v)[..., 0]
    r0 = c @ P @ c
    return dt * (2.0 * np.real(x @ c) - r0)


def gm2_continuous(omega, a, b, wn, zeta):
    w2 = np.asarray(omega, float) ** 2
    return (b * b + a * a * w2) / (w2 * w2 + 2.0 * wn * wn * (2.0 * zeta * zeta - 1.0) * w2 + wn ** 4)


def _finite_log(s):
    with np.errstate(all="ignore"):
        y = np.log(s)
    # A step into overflow or a negative spectrum must look bad to LM, not crash it.
    return np.nan_to_num(y, nan=-1e3, posinf=1e3, neginf=-1e3)


MODELS = {
    "gm1": {"names": ["ln_sigma_m", "ln_beta_per_s", "ln_white_m"],
            "params": ["sigma_m", "beta_per_s", "white_m"]},
    "gm1_nowhite": {"names": ["ln_sigma_m", "ln_beta_per_s"],
                    "params": ["sigma_m", "beta_per_s"]},
    "gm2": {"names": ["ln_a", "ln_b", "ln_omega_n_rad_s", "ln_zeta", "ln_white_m"],
            "params": ["a", "b", "omega_n_rad_s", "zeta", "white_m"]},
    "gm2_nowhite": {"names": ["ln_a", "ln_b", "ln_omega_n_rad_s", "ln_zeta"],
                    "params": ["a", "b", "omega_n_rad_s", "zeta"]},
}


def model_fn(model, dt):
    """ln S_model(omega; theta) for curve_fit. Steps into overflow (theta far off) return a
    large finite residual instead of raising, so LM rejects them."""
    if model == "gm1":
        def psd(omega, ls, lb, lw):
            return gm1_psd(omega, dt, math.exp(ls), math.exp(lb)) + math.exp(2 * lw) * dt
    elif model == "gm1_nowhite":
        def psd(omega, ls, lb):
            return gm1_psd(omega, dt, math.exp(ls), math.exp(lb))
    elif model == "gm2":
        def psd(omega, la, lb, lwn, lz, lw):
            return gm2_psd(omega, dt, math.exp(la), math.exp(lb), math.exp(lwn), math.exp(lz)) + math.exp(2 * lw) * dt
    elif model == "gm2_nowhite":
        def psd(omega, la, lb, lwn, lz):
            return gm2_psd(omega, dt, math.exp(la), math.exp(lb), math.exp(lwn), math.exp(lz))
    else:
        raise KeyError(model)

    def f(omega, *theta):
        try:
            with np.errstate(all="ignore"):
                return _finite_log(psd(omega, *theta))
        except (OverflowError, ZeroDivisionError, np.linalg.LinAlgError, ValueError):
            return np.full(len(omega), 1e3)
    return f


# ---------------------------------------------------------------------------------------------
# Self-checks of the model spectra


def brute_force_gm2(omega, dt, a, b, wn, zeta):
    A, P, c = gm2_matrices(a, b, wn, zeta)
    slow = min(abs(np.linalg.eigvals(A).real))
    K = int(math.ceil(45.0 / (slow * dt)))
    E = scipy.linalg.expm(A[None, :, :] * (dt * np.arange(K + 1))[:, None, None])  # e^{A k dt}, every k
    r = np.einsum("i,kij,j->k", c, E, P @ c)
    k = np.arange(1, K + 1)
    # sum over k = -K..K of R(|k| dt) e^{-i w k dt} = R(0) + 2 sum_{k>=1} R(k dt) cos(w k dt)
    return np.array([dt * (r[0] + 2.0 * np.dot(r[1:], np.cos(w * k * dt))) for w in omega]), K


def self_check(verbose=True):
    ok = True
    msgs = []
    cases = [  # (a, b, wn, zeta, dt)
        (0.05, 0.002, 0.02, 0.4, 1.0),       # underdamped, complex poles
        (0.5, 0.01, 0.05, 5.0, 1.0),         # overdamped (the paper's case), two real poles
        (0.2, 0.003, 0.3, 1.0, 0.05),        # critically damped, 20 Hz
    ]
    for a, b, wn, zeta, dt in cases:
        nyq = math.pi / dt
        omega = np.concatenate([np.geomspace(1e-4 * nyq, nyq, 25), [0.0, 0.5 * nyq, nyq]])
        s = gm2_psd(omega, dt, a, b, wn, zeta)
        bf, K = brute_force_gm2(omega, dt, a, b, wn, zeta)
        e = float(np.max(np.abs(s - bf) / np.abs(bf)))
        good = e < 1e-9
        ok &= good
        msgs.append("gm2 closed form vs brute-force lag sum (a=%g b=%g wn=%g zeta=%g dt=%g, K=%d): "
                    "max rel diff %.1e %s" % (a, b, wn, zeta, dt, K, e, "ok" if good else "FAIL"))
        # Parseval: (1/2pi) int_{-pi/dt}^{pi/dt} S_d dw = R(0) (trapezoid on a periodic function)
        A, P, c = gm2_matrices(a, b, wn, zeta)
        wg = np.linspace(-nyq, nyq, 20001)
        var = np.trapezoid(gm2_psd(wg, dt, a, b, wn, zeta), wg) / (2 * math.pi)
        e = abs(var / (c @ P @ c) - 1)
        good = e < 1e-6
        ok &= good
        msgs.append("gm2 (1/2pi) int S_d dw = c P c^T: rel diff %.1e %s" % (e, "ok" if good else "FAIL"))
        # Poisson summation: S_d(w) = sum_m |G(i(w + 2 pi m/dt))|^2, m = -M..M, plus the a^2/w^2
        # tail beyond M on both sides, 2 a^2 (dt/2pi)^2 trigamma(M + 1)
        M = 100000
        wl = np.geomspace(1e-3 * wn, nyq, 12)
        shifts = 2 * math.pi / dt * np.arange(-M, M + 1)
        alias = np.array([np.sum(gm2_continuous(w + shifts, a, b, wn, zeta)) for w in wl])
        alias += 2 * a * a * (dt / (2 * math.pi)) ** 2 * float(scipy.special.polygamma(1, M + 1))
        e = float(np.max(np.abs(gm2_psd(wl, dt, a, b, wn, zeta) / alias - 1)))
        good = e < 1e-8
        ok &= good
        msgs.append("gm2 sampled vs aliased continuous sum_m |G(i(w + 2 pi m/dt))|^2: max rel diff %.1e %s"
                    % (e, "ok" if good else "FAIL"))
    # Pole-zero cancellation: overdamped, zero at the fast pole -> GM1 with beta = slow pole,
    # 2 sigma^2 beta = a^2.
    wn, zeta, a, dt = 0.05, 3.0, 0.7, 1.0
    fast, slow = wn * (zeta + math.sqrt(zeta * zeta - 1)), wn * (zeta - math.sqrt(zeta * zeta - 1))
    b = a * fast
    omega = np.geomspace(1e-4, math.pi / dt, 40)
    g2 = gm2_psd(omega, dt, a, b, wn, zeta)
    g1 = gm1_psd(omega, dt, a / math.sqrt(2 * slow), slow)
    e = float(np.max(np.abs(g2 / g1 - 1)))
    good = e < 1e-10
    ok &= good
    msgs.append("gm2 with the zero on the fast pole = gm1(beta = slow pole, sigma = a/sqrt(2 beta)): "
                "max rel diff %.1e %s" % (e, "ok" if good else "FAIL"))
    # gm1 closed form vs its own lag sum R(k) = sigma^2 Psi^|k|
    sigma, beta, dt = 4.0, 0.002, 1.0
    psi = math.exp(-beta * dt)
    K = int(50 / (beta * dt))
    k = np.arange(1, K + 1)
    omega = np.geomspace(1e-5, math.pi, 20)
    bf = np.array([dt * sigma ** 2 * (1 + 2 * np.dot(psi ** k, np.cos(w * k * dt))) for w in omega])
    e = float(np.max(np.abs(gm1_psd(omega, dt, sigma, beta) / bf - 1)))
    good = e < 1e-9
    ok &= good
    msgs.append("gm1 closed form vs lag sum: max rel diff %.1e %s" % (e, "ok" if good else "FAIL"))
    if verbose:
        for m in msgs:
            print("  " + m)
    return ok


# ---------------------------------------------------------------------------------------------
# Fitting


def starts(model, omega, y, dt):
    s_lo, s_hi = math.exp(np.mean(y[:3])), math.exp(np.mean(y[-3:]))
    w0 = math.log(math.sqrt(s_hi / dt) / 2.0)
    out = []
    if model in ("gm1", "gm1_nowhite"):
        for beta in np.geomspace(omega[0] / 10.0, omega[-1], 8):
            ls = math.log(math.sqrt(s_lo * beta / 2.0))
            out.append([ls, math.log(beta)] + ([w0] if model == "gm1" else []))
    else:
        for wn in np.geomspace(omega[0] / 3.0, omega[-1], 6):
            for zeta in (0.3, 0.7, 2.0, 8.0, 30.0):
                b = wn * wn * math.sqrt(s_lo)
                out.append([math.log(b / wn), math.log(b), math.log(wn), math.log(zeta)] + ([w0] if model == "gm2" else []))
    return out


def chi2_of(f, omega, y, s, theta):
    r = (y - f(omega, *theta)) / s
    return float(np.dot(r, r))


def central_jacobian(f, omega, s, theta, h=1e-5):
    J = np.empty((len(omega), len(theta)))
    for j in range(len(theta)):
        tp, tm = np.array(theta, float), np.array(theta, float)
        tp[j] += h
        tm[j] -= h
        # residual r = (y - f)/s, so dr/dtheta = -df/dtheta / s
        J[:, j] = -(f(omega, *tp) - f(omega, *tm)) / (2 * h) / s
    return J


def fit_model(model, omega, y, s, dt, p0_list=None, cf_kw=None):
    f = model_fn(model, dt)
    best = None
    n_ok = 0
    tried = p0_list if p0_list is not None else starts(model, omega, y, dt)
    chis = []
    for p0 in tried:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                popt, pcov, info, mesg, ier = scipy.optimize.curve_fit(
                    f, omega, y, p0=p0, sigma=s, absolute_sigma=True, full_output=True,
                    **(CF_KW if cf_kw is None else cf_kw))
            except (RuntimeError, ValueError, np.linalg.LinAlgError):
                continue
        c2 = chi2_of(f, omega, y, s, popt)
        if not math.isfinite(c2):
            continue
        n_ok += 1
        chis.append(c2)
        if best is None or c2 < best["chi2"]:
            best = {"theta": popt, "pcov": pcov, "chi2": c2, "p0": list(p0), "nfev": int(info["nfev"]),
                    "ier": int(ier), "mesg": str(mesg)}
    if best is None:
        return None
    n, p = len(omega), len(best["theta"])
    J = central_jacobian(f, omega, s, best["theta"])
    try:
        cov_cd = np.linalg.inv(J.T @ J)
    except np.linalg.LinAlgError:
        cov_cd = np.full((p, p), np.nan)
    r = (y - f(omega, *best["theta"])) / s
    theta = [float(v) for v in best["theta"]]
    cov = np.asarray(best["pcov"], float)
    res = {
        "model": model,
        "theta_names": MODELS[model]["names"],
        "theta": theta,
        "cov": cov.tolist(),
        "cov_central_diff": cov_cd.tolist(),
        "chi2": best["chi2"],
        "n_bins": n,
        "n_params": p,
        "chi2_per_dof": best["chi2"] / (n - p) if n > p else None,
        "cov_scale": max(1.0, best["chi2"] / (n - p)) if n > p else None,
        # gradient of chi^2/2 in theta at the optimum: J^T r (should be ~0)
        "grad_half_chi2": (J.T @ r).tolist(),
        "p0_best": best["p0"],
        "n_starts": len(tried),
        "n_starts_ok": n_ok,
        "n_starts_at_best": int(sum(1 for c in chis if c <= best["chi2"] * (1 + 1e-9) + 1e-12)),
        "nfev": best["nfev"],
        "ier": best["ier"],
    }
    for i, name in enumerate(MODELS[model]["params"]):
        v = math.exp(theta[i])
        res[name] = v
        d = cov[i][i]
        res[name + "_se"] = v * math.sqrt(d) if d >= 0 and math.isfinite(d) else None
    if model.startswith("gm2"):
        wn, z = res["omega_n_rad_s"], res["zeta"]
        disc = complex(z * z - 1.0) ** 0.5
        res["poles_rad_s"] = [[p.real, p.imag] for p in (-wn * (z - disc), -wn * (z + disc))]
        res["zero_rad_s"] = -res["b"] / res["a"]
    return res


def bins_of(doc):
    """`bins` at the top level, or under `fit` (the whole `gpsnoise fit --json` output)."""
    return doc["bins"] if "bins" in doc else doc["fit"]["bins"]


def fit_bins(doc):
    dt = float(doc["dt_s"])
    b = bins_of(doc)
    omega = np.asarray(b["omega_rad_s"], float)
    y = np.asarray(b["y"], float)
    s = np.asarray(b["s"], float)
    assert len(omega) == len(y) == len(s) and len(omega) > 5, "bins: lengths"
    assert np.all(np.diff(omega) > 0) and np.all(s > 0), "bins: omega increasing, s > 0"
    s_vs_trigamma = None
    if "dof" in b:
        s2 = np.sqrt(scipy.special.polygamma(1, np.asarray(b["dof"], float) / 2.0))
        s_vs_trigamma = float(np.max(np.abs(s / s2 - 1)))
        assert s_vs_trigamma < 1e-8, "bins: s != sqrt(trigamma(dof/2)) (%.1e)" % s_vs_trigamma
    if all(k in b for k in ("psd", "log_bias", "dof")):
        y2 = np.log(np.asarray(b["psd"], float)) - np.asarray(b["log_bias"], float)
        s2 = np.sqrt(scipy.special.polygamma(1, np.asarray(b["dof"], float) / 2.0))
        lb2 = scipy.special.digamma(np.asarray(b["dof"], float) / 2) - np.log(np.asarray(b["dof"], float) / 2)
        assert np.allclose(y, y2, rtol=1e-12, atol=1e-12), "bins: y != ln psd - log_bias"
        assert np.allclose(s, s2, rtol=1e-12, atol=0), "bins: s != sqrt(trigamma(dof/2))"
        assert np.allclose(b["log_bias"], lb2, rtol=1e-12, atol=1e-14), "bins: log_bias != psi(nu/2) - ln(nu/2)"
    out = {"bins_file": None, "dt_s": dt, "n_bins": len(omega),
           "omega_min_rad_s": float(omega[0]), "omega_max_rad_s": float(omega[-1]),
           "s_vs_scipy_trigamma_max_rel_diff": s_vs_trigamma}
    for m in MODELS:
        out[m] = fit_model(m, omega, y, s, dt)
    out["versions"] = {"numpy": np.__version__, "scipy": scipy.__version__}
    out["conventions"] = ("curve_fit(f, omega, y, p0, sigma=s, absolute_sigma=True, method='lm'); "
                          "f = ln S_model (sampled, two-sided per rad/s, + w^2 dt); best chi^2 over the "
                          "starts of fit_ref.py F4; cov = pcov (unscaled); X_se = X sqrt(cov_ii)")
    return out


# ---------------------------------------------------------------------------------------------
# Log bins of a Welch PSD (development bins and the Python benchmark)


def welch_dof(w, k, step):
    """Equivalent dof of the mean of k overlapping periodograms (Percival & Walden 292b)."""
    wss = np.dot(w, w)
    corr = 0.0
    for m in range(1, k):
        sh = m * step
        if sh >= len(w):
            break
        rho2 = (np.dot(w[:-sh], w[sh:]) / wss) ** 2
        if rho2 < 1e-16:
            break
        corr += (k - m) * rho2
    return 2.0 * k * k / (k + 2.0 * corr)


def log_bins(omega, psd, nu, w, per_decade=10, k_min=1):
    """Bins of the FFT frequencies k >= k_min, bin index floor(per_decade log10(w_k / w_kmin) + 1e-9)
    (edges from the first frequency used), linear means of S and w; dof = nu m^2 / (m + 2 sum_{d<m}
    (m - d) rho2(d)) with rho2(d) = |sum w^2 e^{-2 pi i d n/L}|^2 / (sum w^2)^2 (d < 64), nu/2 for a
    lone Nyquist bin; bins whose mean is not > 0 are dropped."""
    L = len(w)
    w2 = w * w
    rho2 = np.abs(np.fft.fft(w2)[:min(64, L)]) ** 2 / np.sum(w2) ** 2
    k = np.arange(k_min, len(omega))
    idx = np.floor(np.log10(omega[k] / omega[k_min]) * per_decade + 1e-9).astype(int)
    out = {"omega_rad_s": [], "psd": [], "dof": [], "count": []}
    for e in np.unique(idx):
        ks = k[idx == e]
        m = len(ks)
        c = m + 2.0 * sum((m - d) * rho2[d] for d in range(1, min(m, 64)))
        nyq_only = m == 1 and L % 2 == 0 and ks[0] == L // 2
        if not np.mean(psd[ks]) > 0:
            continue
        out["omega_rad_s"].append(float(np.mean(omega[ks])))
        out["psd"].append(float(np.mean(psd[ks])))
        out["dof"].append(nu / 2.0 if nyq_only else nu * m * m / c)
        out["count"].append(int(m))
    dof = np.array(out["dof"])
    out["log_bias"] = (scipy.special.digamma(dof / 2) - np.log(dof / 2)).tolist()
    out["y"] = (np.log(out["psd"]) - np.array(out["log_bias"])).tolist()
    out["s"] = np.sqrt(scipy.special.polygamma(1, dof / 2)).tolist()
    return out


def nperseg_for(n, segments=8):
    """Largest power of two L (>= 16) giving at least `segments` segments at 50 % overlap."""
    L = 16
    while 2 * L <= n and (n - L) // L >= segments:   # (n - L/2·2)//(L) with L_new = 2L, step L
        L *= 2
    return L


def welch_bins(x, dt, per_decade=10, k_min=3, nperseg=None):
    """scipy.signal.welch (periodic Hann, 50 % overlap, mean detrend; segments of NPERSEG or
    nperseg_for) -> the core's two-sided S(w) per rad/s -> log bins."""
    n = len(x)
    L = nperseg or nperseg_for(n)
    nov = L // 2
    f, p = scipy.signal.welch(x, fs=1.0 / dt, window="hann", nperseg=L, noverlap=nov,
                              detrend="constant", return_onesided=True, scaling="density")
    s = p / 2.0
    s[0] = p[0]
    s[-1] = p[-1]
    w = scipy.signal.get_window("hann", L)
    k = (n - nov) // (L - nov)
    nu = welch_dof(w, k, L - nov)
    b = log_bins(2 * np.pi * f, s, nu, w, per_decade, k_min)
    return {"nperseg": L, "noverlap": nov, "n_segments": k, "dof": nu}, b


def read_series(path):
    with open(path) as fh:
        lines = fh.read().split("\n")
    assert lines[0].strip() == "x"
    return np.array([float(v) if v.strip() else np.nan for v in lines[1:] if v != ""])


def dev_bins(outdir):
    os.makedirs(outdir, exist_ok=True)
    x = read_series(os.path.join(SERIES_DIR, "gm1_white.csv"))
    opts, b = welch_bins(x, 1.0)
    doc = {"series": "tests/data/series/gm1_white.csv", "dt_s": 1.0, "made_by": "fit_ref.py --dev-bins",
           "psd_options": opts, "bins": b}
    path = os.path.join(outdir, "gm1_white.bins.json")
    with open(path, "w") as fh:
        json.dump(doc, fh, indent=1)
    print("wrote", path, "(%d bins, nperseg %d)" % (len(b["y"]), opts["nperseg"]))


# ---------------------------------------------------------------------------------------------
# Comparison


def close(a, b, rtol):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        return False
    if a.size == 0:
        return True
    if np.any(np.isnan(a) != np.isnan(b)):
        return False
    a, b = np.nan_to_num(a), np.nan_to_num(b)
    floor = 1e-12 * np.max(np.abs(b))
    return bool(np.all(np.abs(a - b) <= rtol * np.maximum(np.abs(a), np.abs(b)) + floor))


def diff(got, want, path=""):
    out = []
    rtol = RTOL_COV if ("cov" in path or path.endswith("_se") or "grad" in path) else RTOL_VALUE
    if isinstance(want, dict):
        if not isinstance(got, dict) or set(got) != set(want):
            return [path or "/"]
        for k in want:
            if k in ("versions", "grad_half_chi2", "nfev", "n_starts_at_best", "n_starts_ok"):
                continue
            out += diff(got[k], want[k], path + "/" + k)
    elif isinstance(want, list) and want and isinstance(want[0], list) and want[0] and \
            isinstance(want[0][0], (int, float)):
        if not close(got, want, rtol):
            out.append(path)
    elif isinstance(want, list) and want and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in want):
        if not isinstance(got, list) or not close(got, want, rtol):
            out.append(path)
    elif isinstance(want, float) and isinstance(got, (int, float)):
        if not close([got], [want], rtol):
            out.append(path)
    elif got != want:
        out.append(path)
    return out


def bins_files(d):
    if not os.path.isdir(d):
        return []
    return sorted(f[:-len(".bins.json")] for f in os.listdir(d) if f.endswith(".bins.json"))


def bins_vs_scipy(name, doc):
    """The bins file against this script's own bins of the same series (scipy.signal.welch with
    the core's defaults: Hann, nperseg the largest power of two giving >= 8 segments at 50 %
    overlap, mean removal; 10 bins per decade from FFT bin k_min, read off the file). None if the series is not there."""
    path = os.path.join(SERIES_DIR, name + ".csv")
    if not os.path.exists(path):
        return None
    x = read_series(path)
    b = bins_of(doc)
    # The first FFT bin used (the core's k_min) is read off the file: the k whose bins start at
    # the file's first frequency and give as many bins.
    for k_min in (1, 2, 3, 4, 5, 6):
        opts, mine = welch_bins(x, float(doc["dt_s"]), k_min=k_min)
        if len(mine["y"]) == len(b["y"]) and abs(mine["omega_rad_s"][0] / b["omega_rad_s"][0] - 1) < 1e-12:
            break
    opts["k_min"] = k_min
    out = {"psd_options": opts, "n_bins": len(mine["y"]), "same_count": len(mine["y"]) == len(b["y"])}
    if out["same_count"]:
        rel = lambda k: float(np.max(np.abs(np.asarray(b[k]) / np.asarray(mine[k]) - 1)))
        out["omega_max_rel_diff"] = rel("omega_rad_s")
        out["y_max_abs_diff"] = float(np.max(np.abs(np.asarray(b["y"]) - np.asarray(mine["y"]))))
        out["s_max_rel_diff"] = rel("s")
        if "dof" in b:
            out["dof_max_rel_diff"] = rel("dof")
        out["agree_1e-9"] = bool(max(v for k, v in out.items() if k.endswith("diff")) <= 1e-9)
    else:
        out["agree_1e-9"] = False
    return out


def core_vs_curve_fit(doc, res):
    """Printed only: the core's fits, when the bins file is a whole `gpsnoise fit --json`
    output, against curve_fit's (relative differences; the core's standard errors are scaled by
    max(1, chi2/(n - p)), so they are compared after the same scaling)."""
    fit = doc.get("fit") or {}
    lines = []
    for key, names in (("gm1", ["sigma_m", "beta_per_s", "white_m"]),
                       ("gm2", ["a", "b", "omega_n_rad_s", "zeta", "white_m"])):
        core = fit.get(key)
        if not core:
            continue
        mine = res[key if core.get("with_white") else key + "_nowhite"]
        if not mine:
            continue
        sc = math.sqrt(mine["cov_scale"] or 1.0)
        d = {"chi2": core["stats"]["chi2"] / mine["chi2"] - 1}
        for n in names:
            if n in mine and core.get(n):
                d[n] = core[n] / mine[n] - 1
                if core.get(n + "_se") and mine.get(n + "_se"):
                    d[n + "_se"] = core[n + "_se"] / (mine[n + "_se"] * sc) - 1
                    i = MODELS[mine["model"]]["params"].index(n)
                    cd = mine["cov_central_diff"][i][i]
                    if cd and cd > 0:
                        d[n + "_se(cd)"] = core[n + "_se"] / (mine[n] * math.sqrt(cd) * sc) - 1
        lines.append("    core %s (%s) vs curve_fit, relative: %s" % (
            key, "white" if core.get("with_white") else "no white",
            ", ".join("%s %+.1e" % kv for kv in d.items())))
    return lines


def compute(d, name, verbose=False):
    with open(os.path.join(d, name + ".bins.json")) as fh:
        doc = json.load(fh)
    res = fit_bins(doc)
    res["bins_file"] = name + ".bins.json"
    res["bins_vs_scipy"] = bins_vs_scipy(name, doc)
    if verbose:
        for line in core_vs_curve_fit(doc, res):
            print(line)
    return res


def dumps(res):
    return json.dumps(res, indent=1) + "\n"


def summary_line(name, res):
    g1, g0, g2 = res["gm1"], res["gm1_nowhite"], res["gm2"]
    fmt = lambda r, k: "%.6g ± %.3g" % (r[k], r[k + "_se"]) if r and r.get(k + "_se") is not None else "-"
    print("  %s: %d bins" % (name, res["n_bins"]))
    if g1:
        print("    gm1+white: sigma %s m, beta %s /s, white %s m; chi2 %.3f (%d-%d)" % (
            fmt(g1, "sigma_m"), fmt(g1, "beta_per_s"), fmt(g1, "white_m"), g1["chi2"], g1["n_bins"], g1["n_params"]))
    if g0:
        print("    gm1:       sigma %s m, beta %s /s; chi2 %.3f" % (fmt(g0, "sigma_m"), fmt(g0, "beta_per_s"), g0["chi2"]))
    g3 = res.get("gm2_nowhite")
    if g3:
        print("    gm2:       a %s, b %s, omega_n %s, zeta %s; chi2 %.3f" % (
            fmt(g3, "a"), fmt(g3, "b"), fmt(g3, "omega_n_rad_s"), fmt(g3, "zeta"), g3["chi2"]))
    bv = res.get("bins_vs_scipy")
    if bv:
        print("    bins vs scipy.signal.welch + own binning: %s" % {k: v for k, v in bv.items() if k != "psd_options"})
    if g2:
        print("    gm2+white: a %s, b %s, omega_n %s, zeta %s, white %s; chi2 %.3f" % (
            fmt(g2, "a"), fmt(g2, "b"), fmt(g2, "omega_n_rad_s"), fmt(g2, "zeta"), fmt(g2, "white_m"), g2["chi2"]))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--write", action="store_true")
    g.add_argument("--check", action="store_true")
    g.add_argument("--self-check", action="store_true")
    g.add_argument("--dev-bins", metavar="DIR")
    ap.add_argument("--bins-dir", default=FIT_DIR)
    a = ap.parse_args(argv)
    if a.dev_bins:
        dev_bins(a.dev_bins)
        return 0
    print("self-check of the model spectra:")
    sc = self_check()
    if a.self_check:
        return 0 if sc else 1
    if not sc:
        print("FAIL self-check")
        if a.write:
            return 1
    names = bins_files(a.bins_dir)
    if not names:
        print("FAIL no *.bins.json in %s" % a.bins_dir)
        return 1
    if a.write:
        for name in names:
            res = compute(a.bins_dir, name, verbose=True)
            out = os.path.join(a.bins_dir, name + ".curve_fit.json")
            with open(out, "w") as fh:
                fh.write(dumps(res))
            print("wrote", os.path.relpath(out, ROOT))
            summary_line(name, res)
        return 0
    passed, failed = (1, 0) if sc else (0, 1)
    for name in names:
        exp = os.path.join(a.bins_dir, name + ".curve_fit.json")
        try:
            with open(exp) as fh:
                want = json.load(fh)
        except (OSError, ValueError) as err:
            print("FAIL %s.curve_fit.json: %s" % (name, err))
            failed += 1
            continue
        got = json.loads(dumps(compute(a.bins_dir, name, verbose=True)))
        bad = diff(got, want)
        if bad:
            print("FAIL %s.curve_fit.json: differs in %s" % (name, ", ".join(bad)))
            failed += 1
        else:
            passed += 1
    for f in sorted(os.listdir(a.bins_dir)):
        if f.endswith(".curve_fit.json") and f[:-len(".curve_fit.json")] not in names:
            print("FAIL %s: no bins file for it" % f)
            failed += 1
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
