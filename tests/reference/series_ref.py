#!/usr/bin/env python3
"""Independent reference of `gpsnoise series --csv` (docs/receiver.md, "The per-epoch export").

Written from the docs, not from the Rust code: the reading rules (line classes, decoding,
epochs, the time line, the reference and North/East/Up) come from summary_ref.py (pynmea2,
pyproj, numpy); the quality columns are read here with pynmea2's field layout (GGA num_sats,
horizontal_dil; GSA sv_id01..12, pdop/hdop/vdop, the NMEA 4.10 system ID; GSV sv_prn_num_k,
snr_k; GST std_dev_latitude/longitude/altitude).

  python3 tests/reference/series_ref.py FILE                prints the CSV
  python3 tests/reference/series_ref.py --write             writes tests/data/expected/series/<log>.csv
  python3 tests/reference/series_ref.py --check             exits 1 if an expected file is not current
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import summary_ref as R  # noqa: E402

OUT_DIR = os.path.join(R.ROOT, "tests", "data", "expected", "series")
# The committed logs the export is checked on: GST, GSA, GSV of one talker (SkyTraq), and
# several talkers behind GN GSAs (u-blox F9K drive, ST Teseo with GST, Quectel L76K).
LOGS = ["gpsd_skytraq-dgps.log", "gpsd_st-teseo-liv4f.log", "gpsd_quectel-l76k-nmea.log", "google_MTV_ublox-F9K_20200206.nmea"]

COLUMNS = ["utc", "t_s", "lat_deg", "lon_deg", "height_m", "height_kind", "north_m", "east_m",
           "up_m", "vel_north_mps", "vel_east_mps", "vel_up_mps", "fix_quality", "satellites_used",
           "hdop", "vdop", "pdop", "cn0_mean_dbhz", "gst_sigma_north_m", "gst_sigma_east_m",
           "gst_sigma_up_m"]

TALKER_SYSTEM = {"GP": 1, "GL": 2, "GA": 3, "GB": 4, "BD": 4, "GQ": 5, "GI": 6}


def prn_system(prn):
    """System of a satellite number when nothing else says it: 1-64 GPS (and SBAS), 65-96
    GLONASS, else unknown (0)."""
    if 1 <= prn <= 64:
        return 1
    if 65 <= prn <= 96:
        return 2
    return 0


def lenient_num(s):
    try:
        return R.p_num(s)
    except R.Malformed:
        return None


def lenient_int(s):
    try:
        return R.p_int(s)
    except R.Malformed:
        return None


class Quality:
    def __init__(self):
        self.fix = None
        self.sats = None
        self.hdop = self.vdop = self.pdop = None
        self.gst = None
        self.used = []
        self.seen = {}

    def take(self, stype, talker, body):
        f = R.Fields(stype, body)
        if stype == "GGA" and self.fix is None:
            self.fix = lenient_int(f["gps_qual"]) or 0
            self.sats = lenient_int(f["num_sats"])
            self.hdop = lenient_num(f["horizontal_dil"])
        elif stype == "GSA":
            if self.pdop is None and self.vdop is None:
                self.pdop, self.vdop = lenient_num(f["pdop"]), lenient_num(f["vdop"])
                if self.hdop is None:
                    self.hdop = lenient_num(f["hdop"])
            parts = body.split(",")
            sysid = lenient_int(parts[18]) if len(parts) > 18 else None
            if sysid is not None and not 1 <= sysid <= 15:
                sysid = None
            system = sysid if sysid is not None else TALKER_SYSTEM.get(talker, 0)
            for i in range(1, 13):
                prn = lenient_int(f["sv_id%02d" % i])
                if prn:
                    key = (system or prn_system(prn), prn)
                    if key not in self.used:
                        self.used.append(key)
        elif stype == "GSV":
            system = TALKER_SYSTEM.get(talker, 0)
            parts = body.split(",")
            for k in range(4):
                i = 4 + 4 * k
                prn = lenient_int(parts[i]) if len(parts) > i else None
                snr = lenient_num(parts[i + 3]) if len(parts) > i + 3 else None
                if prn and snr is not None and snr > 0:
                    key = (system or prn_system(prn), prn)
                    self.seen[key] = max(self.seen.get(key, snr), snr)
        elif stype == "GST" and self.gst is None:
            self.gst = [lenient_num(f[n]) for n in ("std_dev_latitude", "std_dev_longitude", "std_dev_altitude")]

    def row(self):
        c = [self.seen[k] for k in self.used if k in self.seen]
        sats = self.sats if self.sats is not None else (len(self.used) if self.used else None)
        gst = self.gst or [None, None, None]
        return [self.fix, sats, self.hdop, self.vdop, self.pdop, float(np.mean(c)) if c else None] + gst


def talker_of(body):
    addr = body.split(",", 1)[0]
    return "" if addr.startswith("P") else addr[:-3]


def series(path):
    with open(path, "rb") as fh:
        lines = R.split_lines(fh.read())
    epochs = []
    cur = None
    for line in lines:
        c = R.classify_line(line)
        if c[0] != "ok":
            continue
        _, body, stype, _ = c
        if stype not in R.USED:
            continue
        try:
            dec = R.decode(stype, body)
        except R.Malformed:
            continue
        t = dec["time"]
        if t is not None and (cur is None or t != cur.tod):
            cur = R.Epoch(t)
            cur.quality = Quality()
            epochs.append(cur)
            cur.add(stype, dec)
        elif cur is None or not cur.add(stype, dec):
            continue  # before the first epoch, or a duplicate: not used
        cur.quality.take(stype, talker_of(body), body)
    times, date_known = R.time_line(epochs)
    fixed = [(e, t) for e, t in zip(epochs, times) if e.position() is not None]
    rows = []
    if not fixed:
        return rows
    lat = np.array([e.position()[0] for e, _ in fixed])
    lon = np.array([e.position()[1] for e, _ in fixed])
    hgt = np.array([np.nan if e.position()[2] is None else e.position()[2] for e, _ in fixed])
    _, _, _, _, enu, has_h = R.reference_and_neu(lat, lon, hgt)
    for i, (e, t) in enumerate(fixed):
        v = e.velocity()
        rows.append([R.iso(t, date_known), (t - times[0]) / 1000, lat[i], lon[i],
                     None if not has_h[i] else hgt[i], e.position()[3] if has_h[i] else "",
                     enu[i, 0], enu[i, 1], enu[i, 2] if has_h[i] else None,
                     None if v is None else v[0], None if v is None else v[1], e.up()]
                    + e.quality.row())
    return rows


def csv_text(rows):
    def cell(x):
        if x is None:
            return ""
        if isinstance(x, str):
            return x
        return repr(float(x)) if not isinstance(x, (int, np.integer)) else str(int(x))
    return ",".join(COLUMNS) + "\n" + "".join(",".join(cell(x) for x in r) + "\n" for r in rows)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--write", action="store_true")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("files", nargs="*")
    a = ap.parse_args(argv)
    if a.write or a.check:
        bad = 0
        os.makedirs(OUT_DIR, exist_ok=True)
        for name in LOGS:
            text = csv_text(series(os.path.join(R.LOG_DIR, name)))
            out = os.path.join(OUT_DIR, name + ".csv")
            if a.write:
                with open(out, "w") as fh:
                    fh.write(text)
                print("wrote", os.path.relpath(out, R.ROOT))
            elif not os.path.exists(out) or open(out).read() != text:
                print("FAIL", name)
                bad += 1
        return 1 if bad else 0
    for p in a.files:
        sys.stdout.write(csv_text(series(p)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
