#!/usr/bin/env python3
"""Independent reference of the F9K drive's errors against the SPAN truth (issue 12).

Written from the issue and docs (not from the Rust code): plain-Python NMEA parsing (GGA, and
RMC for the positions of epochs without GGA), pyproj (WGS-84 geodetic -> ECEF), numpy (the
rotation into the truth's local North/East/Up, least squares, percentiles).

- Log epochs: UTC time of day of the F9K's GGA (or valid RMC, else GLL, where the epoch has
  no GGA: one epoch at 02:32:30 has only a GLL),
  quality from GGA (4 = RTK fixed); height = altitude + geoid separation (GGA only).
- Truth: the SPAN's GGA lines (their checksums verify; its RMC lines do not and are not used),
  the same day. A log epoch is matched when the truth has an epoch at the same time.
- Error = log ECEF - truth ECEF rotated into the truth's NEU (an epoch without height takes
  the truth's height; its up error is not counted).
- Truth velocity: central differences of its ECEF positions (one-sided at the ends), rotated
  into NEU; heading atan2(v_e, v_n); speed the horizontal norm.
- Offsets on RTK-fixed epochs with truth speed >= 3 m/s: along = a + b*speed by least squares,
  cross = mean; time offset = -b; the mean along-track error too.
- Removal: every matched epoch's error minus R(heading) (a + b*speed, c), the truth's own
  heading at or above 0.5 m/s, held below it from the last faster epoch (the first such heading
  before it).

Usage: truth_span_ref.py [--write | --check] (writes/checks tests/data/expected/truth/f9k_span.json)
"""
import json
import math
import sys
from pathlib import Path

import numpy as np
from pyproj import Transformer

ROOT = Path(__file__).resolve().parents[2]
LOG = ROOT / "tests/data/logs/google_MTV_ublox-F9K_20200206.nmea"
TRUTH = ROOT / "tests/data/logs/google_MTV_SPAN_reference_20200206.gga"
OUT = ROOT / "tests/data/expected/truth/f9k_span.json"
MIN_SPEED = 3.0
HOLD_BELOW = 0.5

TO_ECEF = Transformer.from_crs("EPSG:4979", "EPSG:4978", always_xy=True)


def checksum_ok(line):
    if not line.startswith("$") or "*" not in line:
        return False
    body, _, cs = line[1:].partition("*")
    x = 0
    for ch in body.encode():
        x ^= ch
    try:
        return int(cs[:2], 16) == x
    except ValueError:
        return False


def tod_ms(t):
    h, m, s = int(t[0:2]), int(t[2:4]), float(t[4:])
    return int(round((h * 3600 + m * 60 + s) * 1000))


def angle(v, hemi, deg_digits):
    d = int(v[:deg_digits])
    m = float(v[deg_digits:])
    x = d + m / 60.0
    return -x if hemi in "SW" else x


def read(path):
    """Epochs by time of day: {tod: dict(lat, lon, h, quality)}; GGA preferred over RMC, RMC
    over GLL (an epoch with GLL alone has a position without height)."""
    epochs = {}
    for line in path.read_text(errors="replace").splitlines():
        line = line.strip()
        if not checksum_ok(line):
            continue
        f = line.split("*")[0].split(",")
        kind = f[0][3:]
        if kind == "GGA" and f[2] and f[6] not in ("", "0"):
            t = tod_ms(f[1])
            epochs[t] = dict(lat=angle(f[2], f[3], 2), lon=angle(f[4], f[5], 3), h=float(f[9]) + float(f[11]), q=int(f[6]))
        elif kind == "RMC" and f[2] == "A" and f[3]:
            t = tod_ms(f[1])
            epochs.setdefault(t, dict(lat=angle(f[3], f[4], 2), lon=angle(f[5], f[6], 3), h=None, q=None))
        elif kind == "GLL" and len(f) > 6 and f[6] == "A" and f[1]:
            t = tod_ms(f[5])
            epochs.setdefault(t, dict(lat=angle(f[1], f[2], 2), lon=angle(f[3], f[4], 3), h=None, q=None))
    return epochs


def rot(lat, lon):
    sl, cl = math.sin(math.radians(lat)), math.cos(math.radians(lat))
    so, co = math.sin(math.radians(lon)), math.cos(math.radians(lon))
    return np.array([[-sl * co, -sl * so, cl], [-so, co, 0.0], [cl * co, cl * so, sl]])


def ecef(lat, lon, h):
    return np.array(TO_ECEF.transform(lon, lat, h))


def main():
    log, truth = read(LOG), read(TRUTH)
    tt = sorted(truth)
    tx = {t: ecef(truth[t]["lat"], truth[t]["lon"], truth[t]["h"]) for t in tt}
    index = {t: i for i, t in enumerate(tt)}

    def vel(i):
        a, b = max(i - 1, 0), min(i + 1, len(tt) - 1)
        return (tx[tt[b]] - tx[tt[a]]) / ((tt[b] - tt[a]) / 1000.0)

    rows = []
    for t in sorted(log):
        if t not in index:
            continue
        e, tr = log[t], truth[t]
        R = rot(tr["lat"], tr["lon"])
        h = e["h"] if e["h"] is not None else tr["h"]
        neu = R @ (ecef(e["lat"], e["lon"], h) - tx[t])
        v = R @ vel(index[t])
        speed = math.hypot(v[0], v[1])
        rows.append(dict(n=neu[0], e=neu[1], u=neu[2] if e["h"] is not None else math.nan, q=e["q"], speed=speed,
                         heading=math.atan2(v[1], v[0]) if speed >= HOLD_BELOW else math.nan))
    used = [r for r in rows if r["q"] == 4 and r["speed"] >= MIN_SPEED]
    along = np.array([r["n"] * math.cos(r["heading"]) + r["e"] * math.sin(r["heading"]) for r in used])
    cross = np.array([-r["n"] * math.sin(r["heading"]) + r["e"] * math.cos(r["heading"]) for r in used])
    sp = np.array([r["speed"] for r in used])
    b, a = np.polyfit(sp, along, 1)
    c = cross.mean()
    held = next(r["heading"] for r in rows if not math.isnan(r["heading"]))
    n_rem, e_rem = [], []
    for r in rows:
        if not math.isnan(r["heading"]):
            held = r["heading"]
        al = a + b * r["speed"]
        n_rem.append(r["n"] - (al * math.cos(held) - c * math.sin(held)))
        e_rem.append(r["e"] - (al * math.sin(held) + c * math.cos(held)))
    hor_kept = np.hypot([r["n"] for r in rows], [r["e"] for r in rows])
    hor_rem = np.hypot(n_rem, e_rem)
    ups = np.array([r["u"] for r in rows])
    out = dict(
        matched=len(rows),
        matched_with_height=int(np.isfinite(ups).sum()),
        unmatched=len(log) - len(rows),
        offsets=dict(n=len(used), along_track_m=a, along_track_mean_m=float(along.mean()), along_track_mean_sd_m=float(along.std(ddof=1)),
                     cross_track_m=float(c), time_s=-b),
        kept=dict(cep50_m=float(np.percentile(hor_kept, 50)), cep95_m=float(np.percentile(hor_kept, 95))),
        removed=dict(cep50_m=float(np.percentile(hor_rem, 50)), cep95_m=float(np.percentile(hor_rem, 95)),
                     rms_north_m=float(np.sqrt(np.mean(np.square(n_rem)))), rms_east_m=float(np.sqrt(np.mean(np.square(e_rem)))),
                     rms_up_m=float(np.sqrt(np.nanmean(ups ** 2)))),
    )
    text = json.dumps(out, indent=1, sort_keys=True) + "\n"
    if "--write" in sys.argv:
        OUT.parent.mkdir(parents=True, exist_ok=True)
        OUT.write_text(text)
    elif "--check" in sys.argv:
        if not OUT.exists() or OUT.read_text() != text:
            print(f"{OUT} is not current: run {sys.argv[0]} --write", file=sys.stderr)
            sys.exit(1)
    else:
        print(text, end="")


if __name__ == "__main__":
    main()
