#!/usr/bin/env python3
"""Independent reference of the errors of a log against a ground truth (issue 12).

Written from the issue and the interface, not from the Rust code. Both files are read by
series_ref.py (the independent reading of docs/reading-nmea.md: pynmea2, pyproj, numpy), so a
truth whose RMC fail their checksums has no velocity, as the project's reader says. Then, here:

  T1. Times: integer milliseconds of UTC with the date. A truth without dates takes the log's:
      the day that puts its first epoch nearest the log's first (its midnight crossings kept).
  T2. The truth interval is the median of its positive steps. A log epoch equal to a truth
      epoch (within 0.5 ms) is "matched" to it. Otherwise it needs truth epochs t0 < t < t1
      with t1 - t0 <= 2 intervals (never across a longer gap), else it is unmatched (also
      before the truth's first epoch and after its last). Interpolation of the truth's ECEF:
      the cubic through t-1, t0, t1, t2 (Lagrange) when both exist and neither outer step is
      longer than 2 intervals, else linear ("at the ends").
  T3. Bound of an interpolated epoch: (t - t0)(t1 - t)/2 * max(|a0|, |a1|), a the truth's
      second divided differences (ECEF, m/s^2) at t0 and t1: the linear interpolation's error
      bound, stated as the bound of the cubic too (whose error is far smaller on a vehicle).
      Zero at matched epochs.
  T4. Error: the log's ECEF minus the truth's, rotated into North/East/Up at the truth's point
      (pyproj inverse of the interpolated ECEF). Truth velocity: its RMC (interpolated linearly,
      North/East) where it has one, else central differences of its positions in the local
      frame; heading = atan2(v_east, v_north), speed = |v|.
  T5. Offsets, on the epochs whose truth speed is at least 3 m/s (only the log's RTK-fixed ones
      when at least 10 of them are: the issue's rule): along = e_N cos(psi) + e_E sin(psi),
      cross = -e_N sin(psi) + e_E cos(psi) (cross positive to the right); least squares
      along = L_along - v * tau, tau the log's time offset (positive: the log's stamps are
      late against the truth's), cross = L_cross (along_mean_m: the along-track mean alone).
      Removed from every matched epoch: e_NE -= (L_along - v tau) t_hat + L_cross r_hat, with
      the heading held through slow stretches (below 0.5 m/s the last heading before).
  T6. Statistics of the errors: mean, std (n - 1), RMS per axis; CEP50/95 = numpy.percentile of
      the horizontal error, 2DRMS, vertical 95 % = percentile 95 of |up|.

Modes:
  python3 tests/reference/truth_ref.py LOG TRUTH       prints the reference's findings (JSON)
  python3 tests/reference/truth_ref.py --drive         (a) simulated drives (gpsnoise simulate
        --drive --errors-out): the injected errors, the lever arm and time offset, the matched
        and unmatched counts recovered; PASS/FAIL per rule
  python3 tests/reference/truth_ref.py --check         (b) gpsnoise summary/series --truth
        against this reference on the drives and the F9K/SPAN pair; PASS/FAIL per rule
"""
import argparse
import datetime
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import pyproj

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import series_ref as S  # noqa: E402
import summary_ref as R  # noqa: E402

BIN = os.path.join(R.ROOT, "target", "release", "gpsnoise")
F9K = os.path.join(R.LOG_DIR, "google_MTV_ublox-F9K_20200206.nmea")
# The SPAN truth of the F9K drive is not committed: ../shared, as scripts/check-shared.py finds it.
SHARED = os.environ.get("GPSNOISE_SHARED", os.path.join(R.ROOT, "..", "shared", "data", "nmea"))
SPAN = os.path.join(SHARED, "moving", "google_MTV_SPAN_reference_20200206.gga")
MIN_SPEED_MPS = 3.0
MIN_FIXED_EPOCHS = 10
HOLD_HEADING_BELOW_MPS = 0.5
_GEO = pyproj.Transformer.from_crs("EPSG:4979", "EPSG:4978", always_xy=True)
COL = {c: i for i, c in enumerate(S.COLUMNS)}
KIND_OF_QUALITY = R.QUALITY_KIND


def ms_of_iso(s):
    """(milliseconds, date known) of the CSV's utc: ISO 8601 with a date, or a time of day."""
    if "T" in s:
        t = datetime.datetime.strptime(s, "%Y-%m-%dT%H:%M:%S.%fZ")
        return round((t - datetime.datetime(1970, 1, 1)).total_seconds() * 1000), True
    h, m, rest = s.rstrip("Z").split(":")
    return round((int(h) * 3600 + int(m) * 60 + float(rest)) * 1000), False


def read(path):
    """A file's fixes: times (ms), ECEF, geodetic, velocity North/East (NaN without), kinds."""
    rows = S.series(path)
    num = lambda c: np.array([np.nan if r[COL[c]] is None else float(r[COL[c]]) for r in rows])  # noqa: E731
    t0, dated = ms_of_iso(rows[0][COL["utc"]])
    t_s = num("t_s")
    t_ms = t0 + np.round(t_s * 1000).astype(np.int64)
    lat, lon, h = num("lat_deg"), num("lon_deg"), num("height_m")
    h = np.where(np.isnan(h), 0.0, h)
    x, y, z = _GEO.transform(lon, lat, h)
    q = [r[COL["fix_quality"]] for r in rows]
    return {
        "t_ms": t_ms, "dated": dated, "ecef": np.column_stack([x, y, z]), "lat": lat, "lon": lon,
        "vel": np.column_stack([num("vel_north_mps"), num("vel_east_mps")]),
        "kind": [KIND_OF_QUALITY.get(k, "other") if k else "gps" for k in q],
    }


def date_truth(truth, log):
    """T1: a truth without dates on the log's day nearest its start."""
    if truth["dated"]:
        return "truth"
    day = 86_400_000
    base = (log["t_ms"][0] // day) * day
    cands = [base + k * day + truth["t_ms"][0] for k in (-1, 0, 1)]
    best = min(cands, key=lambda c: abs(c - log["t_ms"][0]))
    truth["t_ms"] = truth["t_ms"] - truth["t_ms"][0] + best
    return "log"


def ned(lat, lon):
    """Rows: North, East, Up unit vectors in ECEF, per point (n, 3, 3)."""
    return np.stack([R.enu_matrix(a, b) for a, b in zip(lat, lon)])


def second_diff(t, x):
    """Norm of the second divided difference at every interior truth epoch (NaN at the ends)."""
    a = np.full(len(t), np.nan)
    h0, h1 = t[1:-1] - t[:-2], t[2:] - t[1:-1]
    d = 2.0 * ((x[2:] - x[1:-1]) / h1[:, None] - (x[1:-1] - x[:-2]) / h0[:, None]) / (h0 + h1)[:, None]
    a[1:-1] = np.linalg.norm(d, axis=1)
    return a


def align(log, truth):
    """T2-T4: per log epoch the truth's ECEF, geodetic, velocity, bound and interpolation."""
    tt = truth["t_ms"] / 1000.0
    dt = float(np.median(np.diff(tt)[np.diff(tt) > 0]))
    limit = 2.0 * dt + 1e-6
    acc = second_diff(tt, truth["ecef"])
    # Truth velocity where RMC gave none: central differences in the local frame.
    vel = truth["vel"].copy()
    source = "rmc" if not np.isnan(vel).all() else "differences"
    if source == "differences":
        rot = ned(truth["lat"], truth["lon"])
        nb = np.r_[0, np.arange(len(tt) - 1)]
        na = np.r_[np.arange(1, len(tt)), len(tt) - 1]
        d = truth["ecef"][na] - truth["ecef"][nb]
        span = tt[na] - tt[nb]
        ok = (span > 0) & (span <= 2 * limit)
        v = np.einsum("nij,nj->ni", rot, d)[:, :2] / np.where(ok, span, np.nan)[:, None]
        vel = v
    n = len(log["t_ms"])
    out = {"kind": [None] * n, "ecef": np.full((n, 3), np.nan), "vel": np.full((n, 2), np.nan),
           "bound": np.full(n, np.nan), "interval_s": dt, "velocity": source}
    for i, t_ms in enumerate(log["t_ms"]):
        t = t_ms / 1000.0
        j = int(np.searchsorted(tt, t, side="right")) - 1
        if j >= 0 and abs(tt[j] - t) < 5e-4:
            out["kind"][i], out["ecef"][i], out["vel"][i], out["bound"][i] = "matched", truth["ecef"][j], vel[j], 0.0
            continue
        if j + 1 < len(tt) and abs(tt[j + 1] - t) < 5e-4:
            out["kind"][i], out["ecef"][i], out["vel"][i], out["bound"][i] = "matched", truth["ecef"][j + 1], vel[j + 1], 0.0
            continue
        if j < 0 or j + 1 >= len(tt) or tt[j + 1] - tt[j] > limit:
            continue
        t0, t1 = tt[j], tt[j + 1]
        w = (t - t0) / (t1 - t0)
        out["vel"][i] = (1 - w) * vel[j] + w * vel[j + 1]
        a = np.nanmax([acc[j], acc[j + 1]]) if not (np.isnan(acc[j]) and np.isnan(acc[j + 1])) else 0.0
        out["bound"][i] = (t - t0) * (t1 - t) / 2.0 * a
        if j >= 1 and j + 2 < len(tt) and t0 - tt[j - 1] <= limit and tt[j + 2] - t1 <= limit:
            ts = tt[j - 1:j + 3]
            ls = [np.prod([(t - ts[m]) / (ts[k] - ts[m]) for m in range(4) if m != k]) for k in range(4)]
            out["ecef"][i] = sum(l * truth["ecef"][j - 1 + k] for k, l in enumerate(ls))
            out["kind"][i] = "cubic"
        else:
            out["ecef"][i] = (1 - w) * truth["ecef"][j] + w * truth["ecef"][j + 1]
            out["kind"][i] = "linear"
    return out


def errors(log, al):
    """T4: North/East/Up and velocity errors of the matched epochs (NaN elsewhere)."""
    ok = np.array([k is not None for k in al["kind"]])
    e = np.full((len(ok), 3), np.nan)
    ve = np.full((len(ok), 2), np.nan)
    if ok.any():
        lon, lat, _ = _GEO.transform(al["ecef"][ok, 0], al["ecef"][ok, 1], al["ecef"][ok, 2], direction="INVERSE")
        rot = ned(np.atleast_1d(lat), np.atleast_1d(lon))
        e[ok] = np.einsum("nij,nj->ni", rot, log["ecef"][ok] - al["ecef"][ok])
        ve[ok] = log["vel"][ok] - al["vel"][ok]
    return ok, e, ve


def heading(tv, hold_below_mps=HOLD_HEADING_BELOW_MPS):
    """Heading from the truth's velocity, held through standstills (below hold_below_mps: the
    vehicle does not turn standing, and its course is then noise or 0): the last heading
    before, or the first after at the start."""
    psi = np.arctan2(tv[:, 1], tv[:, 0])
    moving = np.hypot(tv[:, 0], tv[:, 1]) >= hold_below_mps
    if not moving.any():
        return psi
    idx = np.where(moving, np.arange(len(psi)), -1)
    idx = np.maximum.accumulate(idx)
    idx[idx < 0] = np.argmax(moving)
    return psi[idx]


def offsets(e, tv, kinds, min_speed=MIN_SPEED_MPS):
    """T5: lever arm (along, cross) and time offset from the epochs at min_speed or faster."""
    speed = np.hypot(tv[:, 0], tv[:, 1])
    use = (speed >= min_speed) & ~np.isnan(e[:, 0])
    fixed = use & (np.array(kinds) == "rtk_fixed")
    on = "rtk_fixed" if fixed.sum() >= MIN_FIXED_EPOCHS else "all"
    if on == "rtk_fixed":
        use = fixed
    psi = np.arctan2(tv[:, 1], tv[:, 0])
    along = e[:, 0] * np.cos(psi) + e[:, 1] * np.sin(psi)
    cross = -e[:, 0] * np.sin(psi) + e[:, 1] * np.cos(psi)
    n = int(use.sum())
    if n < 3:
        return {"n": n, "on": on, "along_track_m": None, "cross_track_m": None, "time_s": None}
    a = np.column_stack([np.ones(n), -speed[use]])
    (la, tau), *_ = np.linalg.lstsq(a, along[use], rcond=None)
    return {"n": n, "on": on, "along_track_m": float(la), "cross_track_m": float(np.mean(cross[use])), "time_s": float(tau),
            "along_mean_m": float(np.mean(along[use])),
            "along_sd_m": float(np.std(along[use] + speed[use] * tau, ddof=1)),
            "cross_sd_m": float(np.std(cross[use], ddof=1)), "min_speed_mps": min_speed}


def remove_offsets(e, tv, off):
    """T5's removal (every matched epoch; slower ones too)."""
    if off["along_track_m"] is None:
        return e
    speed = np.hypot(tv[:, 0], tv[:, 1])
    psi = heading(tv)
    along = off["along_track_m"] - speed * off["time_s"]
    out = e.copy()
    out[:, 0] -= along * np.cos(psi) - off["cross_track_m"] * np.sin(psi)
    out[:, 1] -= along * np.sin(psi) + off["cross_track_m"] * np.cos(psi)
    return out


def stats(e):
    """T6 over the rows given."""
    r = np.hypot(e[:, 0], e[:, 1])
    axis = lambda x: {"mean_m": float(np.mean(x)), "std_m": float(np.std(x, ddof=1)), "rms_m": float(np.sqrt(np.mean(x * x)))}  # noqa: E731
    return {"north": axis(e[:, 0]), "east": axis(e[:, 1]), "up": axis(e[:, 2]),
            "cep50_m": float(np.percentile(r, 50)), "cep95_m": float(np.percentile(r, 95)),
            "drms2_m": float(2 * np.sqrt(np.mean(r * r))), "vertical95_m": float(np.percentile(np.abs(e[:, 2]), 95))}


def against(log_path, truth_path, keep_offsets=False):
    """Everything the reference finds for one pair."""
    log, truth = read(log_path), read(truth_path)
    date_from = date_truth(truth, log)
    al = align(log, truth)
    ok, e, ve = errors(log, al)
    off = offsets(e, al["vel"], log["kind"])
    e_out = e if keep_offsets else remove_offsets(e, al["vel"], off)
    kinds = {}
    for k, m in zip(log["kind"], ok):
        if m:
            kinds[k] = kinds.get(k, 0) + 1
    interp = sorted({k for k in al["kind"] if k is not None})
    b = al["bound"][ok]
    res = {
        "truth": {"epochs": len(truth["t_ms"]), "rate_hz": 1.0 / al["interval_s"], "date_from": date_from,
                  "matched": int(ok.sum()), "unmatched": int((~ok).sum()), "interpolation": interp,
                  "interpolation_bound_m": {"median": float(np.median(b)), "max": float(np.max(b))} if len(b) else None,
                  "velocity": al["velocity"], "offsets": dict(off, removed=not keep_offsets), "fix_kinds": kinds},
        "position": stats(e_out[ok]) if ok.any() else None,
    }
    return res, {"log": log, "align": al, "matched": ok, "raw": e, "errors": e_out, "vel_errors": ve}


# ---------------------------------------------------------------------------------------------
# (a) simulated drives

class Rules:
    def __init__(self):
        self.bad = 0

    def __call__(self, name, ok, detail):
        print("%s %s: %s" % ("PASS" if ok else "FAIL", name, detail))
        self.bad += 0 if ok else 1


def simulate(tmp, name, args):
    paths = {k: os.path.join(tmp, "%s.%s" % (name, k)) for k in ("nmea", "truth.nmea", "errors.csv")}
    subprocess.run([BIN, "simulate", "--drive", "--out", paths["nmea"], "--truth-out", paths["truth.nmea"],
                    "--errors-out", paths["errors.csv"]] + args, check=True)
    inj = np.genfromtxt(paths["errors.csv"], delimiter=",", names=True)
    return paths["nmea"], paths["truth.nmea"], inj


# Printed precision of two fixes: 1e-6 minute of arc (0.93 mm) a side of each, 1 mm of height.
PRINTED_M = 2 * 0.93e-3 * np.sqrt(2) + 1e-3


def drive_checks(tmp):
    ok = Rules()
    # 1. Table 2 errors, a 3 Hz rover against a 10 Hz truth (two thirds of its epochs between truth
    #    epochs: cubic), a lever arm: with the known lever arm put back the injected errors come
    #    back to the printed precision plus the bound; every epoch matched.
    log, truth, inj = simulate(tmp, "t2", ["--hours", "0.5", "--rate", "3", "--seed", "3", "--lever-arm", "0.9,-0.4"])
    res, d = against(log, truth, keep_offsets=True)
    n = len(inj)
    ok("matched", res["truth"]["matched"] == n and res["truth"]["unmatched"] == 0, "%d of %d" % (res["truth"]["matched"], n))
    kinds = d["align"]["kind"]
    ok("interpolation", set(kinds) == {"matched", "cubic"} and kinds.count("cubic") >= n // 2,
       "%d matched, %d cubic" % (kinds.count("matched"), kinds.count("cubic")))
    e = d["raw"]
    got = np.column_stack([e[:, 0] - inj["lever_north_m"], e[:, 1] - inj["lever_east_m"], e[:, 2]])
    want = np.column_stack([inj["north_m"], inj["east_m"], inj["up_m"]])
    worst = np.max(np.abs(got - want) - d["align"]["bound"][:, None])
    ok("injected errors", worst <= PRINTED_M, "largest |recovered - injected| %.2e m, %.2e m beyond the bound (printed precision %.1e m; bound median %.1e, max %.1e m)"
       % (np.max(np.abs(got - want)), worst, PRINTED_M, np.median(d["align"]["bound"]), np.max(d["align"]["bound"])))
    st_got, st_want = stats(got), stats(want)
    dev = max(abs(st_got[k] - st_want[k]) for k in ("cep50_m", "cep95_m", "drms2_m", "vertical95_m"))
    ok("statistics", dev <= PRINTED_M, "CEP50 %.3f m (injected %.3f m), largest difference %.1e m" % (st_got["cep50_m"], st_want["cep50_m"], dev))
    # 2. An RTK-like rover (cm errors) with a lever arm and a time offset: the offsets come back.
    args = ["--hours", "1", "--seed", "5", "--north", "0.02,0.05", "--east", "0.02,0.05", "--up", "0.03,0.05",
            "--lever-arm", "-0.47,0.12", "--truth-time-offset", "0.04"]
    log, truth, inj = simulate(tmp, "rtk", args)
    res, d = against(log, truth)
    off = res["truth"]["offsets"]
    # Truth late by 0.04 s: its stamp T holds the path at T - 0.04, so the rover leads it by
    # v * 0.04 along-track: the log's stamps are early, tau = -0.04 s.
    ok("lever arm", abs(off["along_track_m"] + 0.47) < 0.01 and abs(off["cross_track_m"] - 0.12) < 0.01,
       "along %.4f m (-0.47), cross %.4f m (0.12), n %d" % (off["along_track_m"], off["cross_track_m"], off["n"]))
    ok("time offset", abs(off["time_s"] + 0.04) < 2e-3, "%.4f s (-0.04)" % off["time_s"])
    resid = d["errors"][:, :2] - np.column_stack([inj["north_m"], inj["east_m"]])
    ok("after removal", np.max(np.abs(resid)) < 0.02, "largest |recovered - injected| %.4f m" % np.max(np.abs(resid)))

    # 3. An outage of 5 s at 600 s: the truth's gap (599.9 to 605.0 s) is longer than two truth
    #    intervals, so the rover epochs strictly inside it are unmatched, and only those.
    log, truth, inj = simulate(tmp, "gap", ["--hours", "0.25", "--seed", "7", "--truth-outage", "600,5"])
    res, d = against(log, truth)
    want_un = int(np.sum((inj["t_s"] > 599.9) & (inj["t_s"] < 605.0)))
    ok("outage", res["truth"]["unmatched"] == want_un == 5 and res["truth"]["matched"] == len(inj) - 5,
       "%d matched, %d unmatched (expected %d)" % (res["truth"]["matched"], res["truth"]["unmatched"], want_un))
    # No lever arm, epochs on the truth's: the velocity errors are the injected white errors to
    # the printed 1e-4 knot and 1e-3 degree of both RMCs (with a lever arm the rover's RMC also
    # holds omega x arm, the antenna's own motion in turns).
    m = d["matched"]
    dv = d["vel_errors"][m] - np.column_stack([inj["vel_north_mps"], inj["vel_east_mps"]])[m]
    ok("velocity errors", np.max(np.abs(dv)) < 6e-4, "largest |recovered - injected| %.1e m/s" % np.max(np.abs(dv)))
    return ok.bad


# ---------------------------------------------------------------------------------------------
# (b) the CLI against the reference

def cli(args):
    p = subprocess.run([BIN] + args, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def check_pair(ok, name, log, truth):
    code, out, err = cli(["summary", log, "--truth", truth, "--json"])
    if code != 0 and "--truth" in err:
        print("FAIL %s: gpsnoise has no --truth yet (issue 12's truth reading not merged): %s" % (name, err.strip()))
        sys.exit(2)
    res, d = against(log, truth)
    s = json.loads(out)
    t = s.get("truth") or {}
    ok(name + " reference kind", (s.get("reference") or {}).get("kind") == "truth", str((s.get("reference") or {}).get("kind")))
    ok(name + " matched", (t.get("matched"), t.get("unmatched")) == (res["truth"]["matched"], res["truth"]["unmatched"]),
       "CLI %s/%s, reference %d/%d" % (t.get("matched"), t.get("unmatched"), res["truth"]["matched"], res["truth"]["unmatched"]))
    o, ro = t.get("offsets") or {}, res["truth"]["offsets"]
    dl = max(abs((o.get("along_track_m") or np.nan) - ro["along_track_m"]), abs((o.get("cross_track_m") or np.nan) - ro["cross_track_m"]))
    ok(name + " lever arm", dl < 0.01, "CLI along %s cross %s, reference %.4f %.4f" % (o.get("along_track_m"), o.get("cross_track_m"), ro["along_track_m"], ro["cross_track_m"]))
    dt = abs((o.get("time_s") if o.get("time_s") is not None else np.nan) - ro["time_s"])
    ok(name + " time offset", dt < 1e-3, "CLI %s s, reference %.5f s" % (o.get("time_s"), ro["time_s"]))
    p, rp = s.get("position") or {}, res["position"]
    dev = max(abs(p.get(k, np.nan) - rp[k]) for k in ("cep50_m", "cep95_m", "drms2_m"))
    ok(name + " statistics", dev < 0.01, "CEP50 CLI %s reference %.4f; largest difference %.2e m" % (p.get("cep50_m"), rp["cep50_m"], dev))
    code, out, err = cli(["series", log, "--truth", truth])
    lines = out.strip().split("\n")
    head = lines[0].split(",")
    rows = [dict(zip(head, x.split(","))) for x in lines[1:]]
    ok(name + " series rows", len(rows) == res["truth"]["matched"] and "truth_bound_m" in head, "%d rows, truth_bound_m %s" % (len(rows), "truth_bound_m" in head))
    t_ms = d["log"]["t_ms"]
    at = {int(m): i for i, m in enumerate(t_ms)}
    # Largest difference beyond the bound, apart at epochs slower than the offsets' speed (where
    # the heading the offsets are turned by is held, from a speed that is a choice).
    speed = np.hypot(d["align"]["vel"][:, 0], d["align"]["vel"][:, 1])
    worst = {True: 0.0, False: 0.0}
    for r in rows:
        i = at.get(ms_of_iso(r["utc"])[0])
        if i is None or not d["matched"][i]:
            worst[True] = np.inf
            break
        for k, c in (("north_m", 0), ("east_m", 1), ("up_m", 2)):
            if r[k]:
                fast = bool(speed[i] >= MIN_SPEED_MPS)
                worst[fast] = max(worst[fast], abs(float(r[k]) - d["errors"][i, c]) - d["align"]["bound"][i])
    ok(name + " per-epoch errors", max(worst.values()) < 0.01,
       "largest difference beyond the bound %.2e m at %.0f m/s or faster, %.2e m slower" % (worst[True], MIN_SPEED_MPS, worst[False]))


def cli_checks(tmp):
    ok = Rules()
    log, truth, _ = simulate(tmp, "c1", ["--hours", "0.5", "--rate", "3", "--seed", "3", "--lever-arm", "0.9,-0.4"])
    check_pair(ok, "drive", log, truth)
    log, truth, _ = simulate(tmp, "c2", ["--hours", "0.25", "--seed", "7", "--truth-outage", "600,5"])
    check_pair(ok, "drive with outage", log, truth)
    if os.path.exists(SPAN):
        check_pair(ok, "F9K/SPAN", F9K, SPAN)
    else:
        print("SKIPPED F9K/SPAN: %s absent" % SPAN)
    return ok.bad


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--drive", action="store_true", help="(a) simulated drives against their injected errors")
    ap.add_argument("--check", action="store_true", help="(b) the CLI's --truth against this reference")
    ap.add_argument("--keep-offsets", action="store_true")
    ap.add_argument("files", nargs="*")
    a = ap.parse_args(argv)
    if a.drive or a.check:
        with tempfile.TemporaryDirectory() as tmp:
            bad = (drive_checks(tmp) if a.drive else 0) + (cli_checks(tmp) if a.check else 0)
        return 1 if bad else 0
    if len(a.files) != 2:
        ap.error("LOG TRUTH, or --drive, or --check")
    res, _ = against(a.files[0], a.files[1], a.keep_offsets)
    print(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
