#!/usr/bin/env python3
"""Independent reference implementation of the NMEA 0183 log summary.

Implements docs/reading-nmea.md with pynmea2 (field layout of the sentences), pyproj (WGS-84
geodetic <-> ECEF) and numpy (ENU rotation, statistics). It is written without looking at the
Rust code; its output is the golden files in tests/data/expected/.

Usage (paths are relative to the repository root, found from this file's location):
  python3 tests/reference/summary_ref.py FILE...   one JSON object per file, one per line
  python3 tests/reference/summary_ref.py --write   writes tests/data/expected/<name>.json
  python3 tests/reference/summary_ref.py --check   exits 1 if an expected file is not current

Readings of ambiguous points
----------------------------
Lines
 L1. "Empty line" means a line of zero bytes. A line holding only blanks (e.g. a lone TAB) is a
     counted line; it has no `$`, so it is rejected `no_sentence`.
 L2. Checks are applied in the contract's order, the first failing one decides:
     overlong (> 1024 bytes, terminator excluded) > comment (first byte that is not SPACE or TAB
     is `#`) > no_sentence > bad_checksum > non_ascii > bad_address > unused_type > malformed.
     So an overlong comment is `overlong`, and a body with non-ASCII bytes and a wrong checksum is
     `bad_checksum`.
 L3. The checksum digits are the two bytes right after the `*`; both must be hex digits (either
     case), else `bad_checksum`. Only the body (between the chosen `$` and the `*`) is tested for
     non-printable bytes; the prefix and what follows the checksum are not.
 L4. Address rules apply to every address (proprietary too): shorter than 3 characters
     (`P`, `PX`) or holding anything but A-Z and 0-9 (`@A?NX`, `gpgga`, `GP GGA`) ->
     `bad_address`. `PUBX` with no second field gets the type `PUBX,` (unused).
 L5. `sentences` and `missing_checksum` count only lines that end up accepted, i.e. not rejected
     for any reason, *including* `malformed`. Thus
        lines = sum(rejected) + not_used.comment + sum(sentences)
     and unused_type / before_first_epoch / duplicate_in_epoch lines are inside `sentences`.
     `missing_checksum` counts the lines of `sentences` that have no `*`.
Fields ("needed fields" that are validated; an invalid one makes the whole line `malformed`)
 F1. All needed fields of a used sentence are validated, whether or not they end up used (a
     garbage latitude in an RMC with status V is still malformed). Needed fields:
       GGA time, lat, N/S, lon, E/W, quality, altitude, geoid separation
       RMC time, lat, N/S, lon, E/W, speed, course, date
       GNS time, lat, N/S, lon, E/W, altitude, geoid separation (mode is free text)
       GLL lat, N/S, lon, E/W, time (status free text)
       VTG course true, speed knots, speed km/h (magnetic course and unit letters not needed)
       GST time only;  GSA none (never malformed)
       ZDA time, day, month, year
       PUBX,00 time, lat, N/S, lon, E/W, altRef, SOG, COG, vVel (navStat free text)
     Status / mode / navStat fields are free text: only their value matters (`A`, `N`, `NF`).
 F2. Time: `^\\d{6}(\\.\\d*)?$`, hh <= 23, mm <= 59, ss <= 59 (a leap second 60 is malformed).
     The fraction is truncated (not rounded) to milliseconds: `.1239` -> 123 ms.
 F3. Latitude / longitude: `^\\d+\\d\\d(\\.\\d*)?$` (at least three integer digits; the last two
     integer digits and the fraction are minutes). Minutes must be < 60; the value must be
     <= 90 deg (lat) / <= 180 deg (lon). When the value is given, its hemisphere must be exactly
     `N`/`S` (`E`/`W`); an empty or other hemisphere makes the line malformed. A hemisphere given
     with an empty value is fine (value not given).
 F4. Other numbers (altitude, separation, speeds, courses, altRef, vVel): `^[+-]?(\\d+\\.?\\d*|\\.\\d+)$`.
     GGA quality: `^\\d+$`. No range checks on them.
 F5. Dates: RMC `^\\d{6}$` ddmmyy; ZDA day `^\\d{1,2}$`, month `^\\d{1,2}$`, year `^\\d{4}$`; the
     date must exist in the proleptic Gregorian calendar with year >= 1 (so `000000`, 31 Feb
     and year 0000 are malformed). A ZDA with only some of day/month/year given has no date.
 F6. VTG layout: the sentence is the modern one when field 2 is `T` or field 4 is `M` or
     field 6 is `N` or field 8 is `K`; otherwise it is the old one (1 course true, 2 course
     magnetic, 3 knots, 4 km/h). pynmea2 knows only the modern layout, so the old one is split
     by hand.
Epochs
 E1. A malformed sentence is dropped entirely (does not start or join an epoch, gives nothing).
 E2. Validation comes first, then epoch assignment, then the duplicate test. The duplicate test
     is by type (talker ignored) over the sentences kept in the current epoch; the sentence that
     starts an epoch is never a duplicate.
 E3. GNS "mode other than all N": the mode field must be non-empty and contain at least one
     character that is not `N`. PUBX,00 "navStat not NF": navStat must be non-empty and not
     `NF`. GGA quality must be given and >= 1.
 E4. Height is taken from the same sentence as the position; if that sentence's altitude
     (altRef) is empty, the epoch has no height even if another sentence of the epoch has one.
 E5. Velocity: a source applies when it gives a speed and (a course, or speed == 0 with an empty
     course); otherwise the next source is tried. RMC needs status `A`; VTG and PUBX,00 need no
     status. Up velocity comes from PUBX,00 vVel alone, whatever gives north/east.
 E6. Date of an epoch: the first kept RMC with a date, else the first kept ZDA with a date
     (RMC has priority over ZDA, whatever their order). RMC dates count whatever the RMC status.
 E7. Day counter: compared between consecutive epochs in file order; "falls by more than 12 h"
     means tod < previous_tod - 43 200 s (strict), rises: tod > previous_tod + 43 200 s.
     Mode of the offsets, ties broken by the larger offset (the later date).
 E8. Without any date the epoch time is day_counter * 86400 + time of day (the counter is still
     used, so a midnight crossing is not a backward step); start/end print the time of day.
 E9. Times are held as integer milliseconds. dt_s = dt_ms / 1000. The nominal interval is
     numpy.median of the positive dt_s; rate_hz = 1 / interval; a gap is dt_s > 1.5 * interval;
     longest_s is the largest gap dt_s (null without gaps). No positive dt: rate_hz null, no gaps.
     duration_s = (last - first) / 1000, negative when the last epoch is earlier.
Reference and statistics
 R1. kind "mean": pyproj inverse of the mean ECEF of the fixed epochs having a height.
     kind "mean_horizontal" (no fixed epoch has a height): each fixed epoch put at height 0,
     mean ECEF, pyproj inverse for lat/lon, and height_m set to exactly 0.0.
 R2. ENU of an epoch: R(ref lat, lon) @ (ECEF(epoch) - ECEF(reference geodetic point)). Epochs
     without height are placed at the reference height; they enter north/east, r, cep, drms2 but
     not up / vertical95. position.up is null when no fixed epoch has a height.
 R3. Velocity statistics are over the fixed epochs only (the "Statistics over fixed epochs"
     bullet covers them); each axis over those fixed epochs that have that component.
 R4. std with fewer than 2 values is null; means/rms/percentiles of one value are that value.
Fix kinds, heights, speeds, GLL (issue 10)
 K1. A sentence "claims a fix" when it would give a position (GGA quality >= 1 with lat/lon; GNS
     mode with a letter other than N, with lat/lon; PUBX,00 navStat not ''/NF with lat/lon; GLL
     status A with lat/lon) or a velocity (RMC status A, with or without lat/lon; VTG with a
     speed). Its kind: GGA quality 1..8 -> gps dgps pps rtk_fixed rtk_float estimated manual
     simulator, 9+ -> other; RMC/GLL/VTG mode letter (the field must be exactly one letter of
     ADPRFEMSN, else gps); GNS: its first letter that is not N (unknown letter -> other);
     PUBX,00: DR estimated, D2/D3 dgps, else gps. Kinds estimated, manual, simulator, not_valid
     make the sentence not used (it is still in `sentences`): not_used estimated_fix,
     manual_fix, simulated_fix, mode_not_valid; it opens no epoch and joins none. (Default
     options only: estimated is never included here.)
 K2. fix_kinds counts the fixed epochs by the kind of the sentence their position came from.
 K3. Height kind: GGA/GNS with a separation -> ellipsoidal (alt + sep), without -> above_msl (alt);
     PUBX,00 altRef -> ellipsoidal. Among fixed epochs with a height the more frequent kind wins
     (ellipsoidal on a tie); heights of the other kind are treated as absent (no up, not in the
     reference mean). reference.height_kind is that kind ("mean"), null for "mean_horizontal".
 K4. A speed without a course never gives north/east velocity (zero included). velocity.speed:
     statistics over the fixed epochs of the epoch speed: the first of RMC (status A), VTG,
     PUBX,00 that gives a speed, with or without course.
 K5. GLL set aside: if some epoch holds a GGA, RMC, GNS or PUBX,00 and no epoch holds both a GLL
     and one of those, every epoch holding a GLL is removed (before the time line).
"""

import argparse
import collections
import datetime
import json
import math
import os
import re
import sys

import numpy as np
import pynmea2
import pyproj

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LOG_DIR = os.path.join(ROOT, "tests", "data", "logs")
EXP_DIR = os.path.join(ROOT, "tests", "data", "expected")

MAX_LINE = 1024
USED = {"GGA", "RMC", "VTG", "GNS", "GLL", "GST", "GSA", "ZDA", "PUBX,00", "GSV"}
NO_DUP_CHECK = {"GSA", "GST", "GSV"}
HEX = set(b"0123456789abcdefABCDEF")

RE_TIME = re.compile(r"(\d\d)(\d\d)(\d\d)(?:\.(\d*))?")
RE_LATLON = re.compile(r"(\d+)(\d\d(?:\.\d*)?)")
RE_NUM = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)")
RE_INT = re.compile(r"\d+")
RE_RMC_DATE = re.compile(r"(\d\d)(\d\d)(\d\d)")
RE_DAYMON = re.compile(r"\d{1,2}")
RE_YEAR = re.compile(r"\d{4}")

KNOT = 1852.0 / 3600.0
UNIX0 = datetime.date(1970, 1, 1)

_TO_ECEF = pyproj.Transformer.from_crs("EPSG:4979", "EPSG:4978", always_xy=True)


class Malformed(Exception):
    pass


# ---------------------------------------------------------------------------------------------
# Line level


def split_lines(data):
    """Lines end at LF, CR or CRLF; zero-length lines are dropped."""
    return [ln for ln in re.split(rb"\r\n|\r|\n", data) if ln]


def classify_line(line):
    """Returns ('comment',) | ('rejected', reason) | ('ok', body:str, type, has_star)."""
    if len(line) > MAX_LINE:
        return ("rejected", "overlong")
    stripped = line.lstrip(b" \t")
    if stripped.startswith(b"#"):
        return ("comment",)
    first = line.find(b"$")
    if first < 0:
        return ("rejected", "no_sentence")
    star = line.find(b"*", first + 1)
    end = star if star >= 0 else len(line)
    start = line.rfind(b"$", first, end) + 1
    body = line[start:end]
    if star >= 0:
        digits = line[star + 1:star + 3]
        if len(digits) != 2 or not all(c in HEX for c in digits):
            return ("rejected", "bad_checksum")
        cs = 0
        for c in body:
            cs ^= c
        if cs != int(digits, 16):
            return ("rejected", "bad_checksum")
        # cross-check with pynmea2's own checksum routine
        assert pynmea2.NMEASentence.checksum(body.decode("latin-1")) == cs
    if any(c < 0x20 or c > 0x7E for c in body):
        return ("rejected", "non_ascii")
    text = body.decode("ascii")
    parts = text.split(",")
    address = parts[0]
    if not re.fullmatch(r"[A-Z0-9]{3,}", address):
        return ("rejected", "bad_address")
    if address.startswith("P"):
        if address == "PUBX":
            stype = "PUBX," + (parts[1] if len(parts) > 1 else "")
        else:
            stype = address
    else:
        stype = address[-3:]
    return ("ok", text, stype, star >= 0)


# ---------------------------------------------------------------------------------------------
# Field access through pynmea2


class Fields:
    """Raw field strings of a used sentence, looked up by pynmea2's field names.

    pynmea2 is asked to parse "$" + body (no checksum); its `data` list gives the fields and the
    sentence class gives the name -> index layout. pynmea2 requires a talker of exactly two
    characters (`\\w{2}\\w{3},`); for other addresses (e.g. `GGA`, `GPSGGA`) and bodies without a
    comma it raises, and the body is split by hand with the same layout. Values are converted by
    this script's own strict parsers (pynmea2's converters accept things like ' 1' or return the
    raw string on failure), so only pynmea2's layout and splitting are relied on.
    """

    def __init__(self, stype, body):
        self.stype = stype
        parts = body.split(",")
        if stype == "PUBX,00":
            cls = pynmea2.types.proprietary.ubx.UBX00
        else:
            cls = pynmea2.TalkerSentence.sentence_types[stype]
        self.cls = cls
        data = None
        try:
            msg = pynmea2.parse("$" + body, check=False)
            if type(msg) is cls:
                data = list(msg.data)
        except Exception:  # pynmea2.ParseError and friends
            data = None
        # the contract's split: UBX00's data starts with a blank, then '00'
        hand = [""] + parts[1:] if stype == "PUBX,00" else parts[1:]
        if data is not None and data != hand:
            print("warning: pynmea2 split differs from the contract's: %r" % body, file=sys.stderr)
            data = None
        self.data = hand if data is None else data

    def __getitem__(self, name):
        i = self.cls.name_to_idx[name]
        return self.data[i] if i < len(self.data) else ""


# ---------------------------------------------------------------------------------------------
# Strict value parsers ('' -> None, invalid -> Malformed)


def p_time(s):
    if s == "":
        return None
    m = RE_TIME.fullmatch(s)
    if not m:
        raise Malformed("time")
    hh, mm, ss = int(m.group(1)), int(m.group(2)), int(m.group(3))
    if hh > 23 or mm > 59 or ss > 59:
        raise Malformed("time range")
    frac = (m.group(4) or "") + "000"
    ms = int(frac[:3])
    return ((hh * 60 + mm) * 60 + ss) * 1000 + ms


def p_coord(value, hemi, pos, neg, maxdeg):
    if value == "":
        return None
    m = RE_LATLON.fullmatch(value)
    if not m:
        raise Malformed("coord")
    deg = int(m.group(1))
    minutes = float(m.group(2))
    if minutes >= 60.0:
        raise Malformed("minutes")
    v = deg + minutes / 60.0
    if v > maxdeg:
        raise Malformed("coord range")
    if hemi == pos:
        return v
    if hemi == neg:
        return -v
    raise Malformed("hemisphere")


def p_num(s):
    if s == "":
        return None
    if not RE_NUM.fullmatch(s):
        raise Malformed("number")
    return float(s)


def p_int(s):
    if s == "":
        return None
    if not RE_INT.fullmatch(s):
        raise Malformed("int")
    return int(s)


def mk_date(y, mo, d):
    try:
        return datetime.date(y, mo, d)
    except ValueError:
        raise Malformed("date")


def p_rmc_date(s):
    if s == "":
        return None
    m = RE_RMC_DATE.fullmatch(s)
    if not m:
        raise Malformed("rmc date")
    d, mo, yy = int(m.group(1)), int(m.group(2)), int(m.group(3))
    return mk_date(2000 + yy if yy < 80 else 1900 + yy, mo, d)


def p_zda_date(d, mo, y):
    for s, rx in ((d, RE_DAYMON), (mo, RE_DAYMON), (y, RE_YEAR)):
        if s != "" and not rx.fullmatch(s):
            raise Malformed("zda field")
    if d == "" or mo == "" or y == "":
        return None
    return mk_date(int(y), int(mo), int(d))


QUALITY_KIND = {1: "gps", 2: "dgps", 3: "pps", 4: "rtk_fixed", 5: "rtk_float", 6: "estimated",
                7: "manual", 8: "simulator"}
MODE_KIND = {"A": "gps", "D": "dgps", "P": "pps", "R": "rtk_fixed", "F": "rtk_float",
             "E": "estimated", "M": "manual", "S": "simulator", "N": "not_valid"}
NOT_A_FIX = {"estimated": "estimated_fix", "manual": "manual_fix", "simulator": "simulated_fix",
             "not_valid": "mode_not_valid"}


def mode_kind(field):
    """RMC/GLL/VTG mode indicator -> kind; gps when absent or not one known letter."""
    return MODE_KIND.get(field, "gps") if len(field) == 1 else "gps"


def velocity(speed_mps, course_deg):
    """(north, east) or None: a speed without a course gives none."""
    if speed_mps is None or course_deg is None:
        return None
    c = math.radians(course_deg)
    return (speed_mps * math.cos(c), speed_mps * math.sin(c))


# ---------------------------------------------------------------------------------------------
# Sentence decoding -> dict of what the epoch logic needs


def decode(stype, body):
    """Returns dict with keys: time (ms or None), pos ((lat, lon, h|None) or None, only when the
    sentence reports a fix), vel ((n, e) or None), up (float or None), date (date or None),
    speed (m/s or None), kind (the fix kind claimed, K1, or None)."""
    out = {"time": None, "pos": None, "vel": None, "up": None, "date": None, "speed": None,
           "kind": None}
    if stype in ("GSA", "GSV"):
        return out
    if stype == "VTG":
        parts = body.split(",")
        g = lambda n: parts[n] if n < len(parts) else ""
        modern = g(2) == "T" or g(4) == "M" or g(6) == "N" or g(8) == "K"
        if modern:
            f = Fields(stype, body)
            course, kn, kmh = f["true_track"], f["spd_over_grnd_kts"], f["spd_over_grnd_kmph"]
        else:
            # old VTG (course-true, course-magnetic, knots, km/h): pynmea2 would read the
            # magnetic course as `true_track_sym` etc., so split by hand.
            course, kn, kmh = g(1), g(3), g(4)
        course, kn, kmh = p_num(course), p_num(kn), p_num(kmh)
        speed = kmh / 3.6 if kmh is not None else (kn * KNOT if kn is not None else None)
        out["vel"] = velocity(speed, course)
        out["speed"] = speed
        if speed is not None:
            out["kind"] = mode_kind(Fields(stype, body)["faa_mode"]) if modern else "gps"
        return out

    f = Fields(stype, body)
    if stype == "GGA":
        out["time"] = p_time(f["timestamp"])
        lat = p_coord(f["lat"], f["lat_dir"], "N", "S", 90.0)
        lon = p_coord(f["lon"], f["lon_dir"], "E", "W", 180.0)
        q = p_int(f["gps_qual"])
        alt = p_num(f["altitude"])
        sep = p_num(f["geo_sep"])
        if q is not None and q >= 1 and lat is not None and lon is not None:
            out["pos"] = (lat, lon) + height(alt, sep)
            out["kind"] = QUALITY_KIND.get(q, "other")
    elif stype == "GNS":
        out["time"] = p_time(f["timestamp"])
        lat = p_coord(f["lat"], f["lat_dir"], "N", "S", 90.0)
        lon = p_coord(f["lon"], f["lon_dir"], "E", "W", 180.0)
        mode = f["mode_indicator"]
        alt = p_num(f["altitude"])
        sep = p_num(f["geo_sep"])
        not_n = [c for c in mode if c != "N"]
        if not_n and lat is not None and lon is not None:
            out["pos"] = (lat, lon) + height(alt, sep)
            out["kind"] = MODE_KIND.get(not_n[0], "other")
    elif stype == "PUBX,00":
        out["time"] = p_time(f["timestamp"])
        lat = p_coord(f["lat"], f["lat_dir"], "N", "S", 90.0)
        lon = p_coord(f["lon"], f["lon_dir"], "E", "W", 180.0)
        alt = p_num(f["alt_ref"])
        nav = f["nav_stat"]
        sog = p_num(f["sog"])
        cog = p_num(f["cog"])
        vv = p_num(f["v_vel"])
        if nav != "" and nav != "NF" and lat is not None and lon is not None:
            out["pos"] = (lat, lon, alt, None if alt is None else "ellipsoidal")
            out["kind"] = {"DR": "estimated", "D2": "dgps", "D3": "dgps"}.get(nav, "gps")
        out["speed"] = None if sog is None else sog / 3.6
        out["vel"] = velocity(out["speed"], cog)
        out["up"] = None if vv is None else -vv
    elif stype == "RMC":
        out["time"] = p_time(f["timestamp"])
        status = f["status"]
        lat = p_coord(f["lat"], f["lat_dir"], "N", "S", 90.0)
        lon = p_coord(f["lon"], f["lon_dir"], "E", "W", 180.0)
        spd = p_num(f["spd_over_grnd"])
        crs = p_num(f["true_course"])
        out["date"] = p_rmc_date(f["datestamp"])
        if status == "A":
            if lat is not None and lon is not None:
                out["pos"] = (lat, lon, None, None)
            out["speed"] = None if spd is None else spd * KNOT
            out["vel"] = velocity(out["speed"], crs)
            out["kind"] = mode_kind(f["mode_indicator"])
    elif stype == "GLL":
        lat = p_coord(f["lat"], f["lat_dir"], "N", "S", 90.0)
        lon = p_coord(f["lon"], f["lon_dir"], "E", "W", 180.0)
        out["time"] = p_time(f["timestamp"])
        if f["status"] == "A" and lat is not None and lon is not None:
            out["pos"] = (lat, lon, None, None)
            out["kind"] = mode_kind(f["faa_mode"])
    elif stype == "GST":
        out["time"] = p_time(f["timestamp"])
    elif stype == "ZDA":
        out["time"] = p_time(f["timestamp"])
        out["date"] = p_zda_date(f["day"], f["month"], f["year"])
    return out


def height(alt, sep):
    """(height, kind) of GGA/GNS (K3)."""
    if alt is None:
        return (None, None)
    if sep is None:
        return (alt, "above_msl")
    return (alt + sep, "ellipsoidal")


# The pynmea2 UBX00 field names used above; checked once so a pynmea2 upgrade cannot silently
# move them.
for _n, _i in (("timestamp", 2), ("lat", 3), ("lat_dir", 4), ("lon", 5), ("lon_dir", 6),
               ("alt_ref", 7), ("nav_stat", 8), ("sog", 11), ("cog", 12), ("v_vel", 13)):
    assert pynmea2.types.proprietary.ubx.UBX00.name_to_idx[_n] == _i, _n


# ---------------------------------------------------------------------------------------------
# Epochs

POS_PRIORITY = ["GGA", "GNS", "PUBX,00", "RMC", "GLL"]
VEL_PRIORITY = ["RMC", "VTG", "PUBX,00"]


class Epoch:
    def __init__(self, tod):
        self.tod = tod
        self.kept = {}  # type -> decoded (first of each type; GSA/GST not stored)
        self.dates = {"RMC": None, "ZDA": None}

    def add(self, stype, dec):
        if stype in NO_DUP_CHECK:
            return True
        if stype in self.kept:
            return False
        self.kept[stype] = dec
        return True

    def position(self):
        """(lat, lon, height|None, height kind|None, fix kind) or None."""
        for t in POS_PRIORITY:
            d = self.kept.get(t)
            if d is not None and d["pos"] is not None:
                return d["pos"] + (d["kind"],)
        return None

    def speed(self):
        for t in VEL_PRIORITY:
            d = self.kept.get(t)
            if d is not None and d["speed"] is not None:
                return d["speed"]
        return None

    def velocity(self):
        for t in VEL_PRIORITY:
            d = self.kept.get(t)
            if d is not None and d["vel"] is not None:
                return d["vel"]
        return None

    def up(self):
        d = self.kept.get("PUBX,00")
        return None if d is None else d["up"]

    def date(self):
        for t in ("RMC", "ZDA"):
            d = self.kept.get(t)
            if d is not None and d["date"] is not None:
                return d["date"]
        return None


def iso(ms, date_known):
    if date_known:
        t = datetime.datetime(1970, 1, 1) + datetime.timedelta(milliseconds=ms)
        return t.strftime("%Y-%m-%dT%H:%M:%S.") + "%03dZ" % (t.microsecond // 1000)
    tod = ms % 86400000
    s, milli = divmod(tod, 1000)
    return "%02d:%02d:%02d.%03dZ" % (s // 3600, (s // 60) % 60, s % 60, milli)


def axis_stats(vals, suffix):
    if len(vals) == 0:
        return None
    a = np.asarray(vals, dtype=float)
    return {
        "mean_" + suffix: float(np.mean(a)),
        "std_" + suffix: float(np.std(a, ddof=1)) if len(a) >= 2 else None,
        "rms_" + suffix: float(np.sqrt(np.mean(a * a))),
    }


def enu_matrix(lat_deg, lon_deg):
    p, l = np.radians(lat_deg), np.radians(lon_deg)
    sp, cp, sl, cl = np.sin(p), np.cos(p), np.sin(l), np.cos(l)
    return np.array([
        [-sp * cl, -sp * sl, cp],   # north
        [-sl, cl, 0.0],             # east
        [cp * cl, cp * sl, sp],     # up
    ])


def to_ecef(lat, lon, h):
    x, y, z = _TO_ECEF.transform(np.asarray(lon, float), np.asarray(lat, float),
                                 np.asarray(h, float))
    return np.column_stack([np.atleast_1d(x), np.atleast_1d(y), np.atleast_1d(z)])


def to_geodetic(xyz):
    lon, lat, h = _TO_ECEF.transform(xyz[0], xyz[1], xyz[2], direction="INVERSE")
    return float(lat), float(lon), float(h)


def time_line(epochs):
    """Each epoch's milliseconds on the log's time line (midnight crossings counted, dates
    anchored by the most common offset, ties to the later), and whether a date anchored it."""
    counter = 0
    counters = []
    prev = None
    for e in epochs:
        if prev is not None:
            if e.tod < prev - 43200000:
                counter += 1
            elif e.tod > prev + 43200000:
                counter -= 1
        counters.append(counter)
        prev = e.tod
    offsets = collections.Counter()
    for e, k in zip(epochs, counters):
        d = e.date()
        if d is not None:
            offsets[(d - UNIX0).days - k] += 1
    date_known = bool(offsets)
    anchor = 0
    if date_known:
        best = max(offsets.values())
        anchor = max(o for o, n in offsets.items() if n == best)
    times = [(anchor + k) * 86400000 + e.tod for e, k in zip(epochs, counters)]
    return times, date_known


def reference_and_neu(lat, lon, hgt):
    """The mean reference (of the fixes with a height, else horizontal at height 0) and every
    fix's North/East/Up about it (at the reference height where a fix has none)."""
    has_h = ~np.isnan(hgt)
    if has_h.any():
        mean = to_ecef(lat[has_h], lon[has_h], hgt[has_h]).mean(axis=0)
        rlat, rlon, rh = to_geodetic(mean)
        kind = "mean"
    else:
        mean = to_ecef(lat, lon, np.zeros_like(lat)).mean(axis=0)
        rlat, rlon, _ = to_geodetic(mean)
        rh = 0.0
        kind = "mean_horizontal"
    ref_xyz = to_ecef(rlat, rlon, rh)[0]
    h_used = np.where(has_h, hgt, rh)
    d = to_ecef(lat, lon, h_used) - ref_xyz
    enu = d @ enu_matrix(rlat, rlon).T
    return rlat, rlon, rh, kind, enu, has_h


def summarise(path):
    with open(path, "rb") as fh:
        data = fh.read()
    lines = split_lines(data)
    sentences = collections.Counter()
    rejected = collections.Counter()
    not_used = collections.Counter()
    missing = 0
    epochs = []
    cur = None

    for line in lines:
        c = classify_line(line)
        if c[0] == "comment":
            not_used["comment"] += 1
            continue
        if c[0] == "rejected":
            rejected[c[1]] += 1
            continue
        _, body, stype, has_star = c
        if stype not in USED:
            sentences[stype] += 1
            missing += not has_star
            not_used["unused_type"] += 1
            continue
        try:
            dec = decode(stype, body)
        except Malformed:
            rejected["malformed"] += 1
            continue
        sentences[stype] += 1
        missing += not has_star
        if dec["kind"] in NOT_A_FIX:
            not_used[NOT_A_FIX[dec["kind"]]] += 1
            continue
        t = dec["time"]
        if t is not None and (cur is None or t != cur.tod):
            cur = Epoch(t)
            epochs.append(cur)
            cur.add(stype, dec)
            continue
        if cur is None:
            not_used["before_first_epoch"] += 1
            continue
        if not cur.add(stype, dec):
            not_used["duplicate_in_epoch"] += 1

    main_types = {"GGA", "RMC", "GNS", "PUBX,00"}
    if any(main_types & set(e.kept) for e in epochs) and \
            not any("GLL" in e.kept and main_types & set(e.kept) for e in epochs):
        epochs = [e for e in epochs if "GLL" not in e.kept]

    res = {
        "file": os.path.basename(path),
        "lines": len(lines),
        "sentences": dict(sentences),
        "missing_checksum": missing,
        "rejected": dict(rejected),
        "not_used": dict(not_used),
        "epochs": len(epochs),
    }

    # ---- time line
    times, date_known = time_line(epochs)

    res["date_known"] = date_known
    if times:
        res["start_utc"] = iso(times[0], date_known)
        res["end_utc"] = iso(times[-1], date_known)
        res["duration_s"] = (times[-1] - times[0]) / 1000
    else:
        res["start_utc"] = res["end_utc"] = res["duration_s"] = None
    dts = [(b - a) / 1000 for a, b in zip(times, times[1:])]
    res["time_backwards"] = sum(1 for d in dts if d < 0)
    pos_dt = [d for d in dts if d > 0]
    gaps = {"count": 0, "longest_s": None}
    if pos_dt:
        interval = float(np.median(np.asarray(pos_dt)))
        res["rate_hz"] = 1.0 / interval
        g = [d for d in dts if d > 1.5 * interval]
        if g:
            gaps = {"count": len(g), "longest_s": max(g)}
    else:
        res["rate_hz"] = None
    res["gaps"] = gaps

    # ---- positions
    fixed = []
    speeds = []
    for e in epochs:
        p = e.position()
        if p is not None:
            fixed.append((p, e.velocity(), e.up()))
            speeds.append(e.speed())
    res["fixed_epochs"] = len(fixed)
    res["fix_kinds"] = dict(collections.Counter(p[4] for p, _, _ in fixed))
    hkinds = collections.Counter(p[3] for p, _, _ in fixed if p[2] is not None)
    hkind = None
    if hkinds:
        hkind = "ellipsoidal" if hkinds["ellipsoidal"] >= hkinds["above_msl"] else "above_msl"
    # heights of the other kind count as absent (K3)
    fixed = [((p[0], p[1], p[2] if p[3] == hkind else None), v, w) for p, v, w in fixed]
    res["reference"] = None
    res["position"] = None
    vel = {"north": None, "east": None, "up": None, "speed": None}
    if fixed:
        lat = np.array([p[0] for p, _, _ in fixed])
        lon = np.array([p[1] for p, _, _ in fixed])
        hgt = np.array([np.nan if p[2] is None else p[2] for p, _, _ in fixed])
        rlat, rlon, rh, kind, enu, has_h = reference_and_neu(lat, lon, hgt)
        if kind == "mean_horizontal":
            hkind = None
        res["reference"] = {"lat_deg": rlat, "lon_deg": rlon, "height_m": rh, "kind": kind,
                            "height_kind": hkind}
        n, e, u = enu[:, 0], enu[:, 1], enu[:, 2][has_h]
        r = np.sqrt(n * n + e * e)
        res["position"] = {
            "north": axis_stats(n, "m"),
            "east": axis_stats(e, "m"),
            "up": axis_stats(u, "m"),
            "cep50_m": float(np.percentile(r, 50)),
            "cep95_m": float(np.percentile(r, 95)),
            "drms2_m": float(2.0 * np.sqrt(np.mean(r * r))),
            "vertical95_m": float(np.percentile(np.abs(u), 95)) if len(u) else None,
        }
        vn = [v[0] for _, v, _ in fixed if v is not None]
        ve = [v[1] for _, v, _ in fixed if v is not None]
        vu = [w for _, _, w in fixed if w is not None]
        vel = {"north": axis_stats(vn, "mps"), "east": axis_stats(ve, "mps"),
               "up": axis_stats(vu, "mps"),
               "speed": axis_stats([v for v in speeds if v is not None], "mps")}
    res["velocity"] = vel
    return res


def dumps(res):
    return json.dumps(res, sort_keys=True, indent=1) + "\n"


def log_files():
    return sorted(os.path.join(LOG_DIR, f) for f in os.listdir(LOG_DIR)
                  if os.path.isfile(os.path.join(LOG_DIR, f)))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--write", action="store_true")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("files", nargs="*")
    a = ap.parse_args(argv)
    if a.write:
        os.makedirs(EXP_DIR, exist_ok=True)
        for p in log_files():
            out = os.path.join(EXP_DIR, os.path.basename(p) + ".json")
            with open(out, "w") as fh:
                fh.write(dumps(summarise(p)))
            print("wrote", os.path.relpath(out, ROOT))
        return 0
    if a.check:
        passed = failed = 0
        names = set()
        for p in log_files():
            name = os.path.basename(p) + ".json"
            names.add(name)
            exp = os.path.join(EXP_DIR, name)
            got = json.loads(dumps(summarise(p)))
            try:
                with open(exp) as fh:
                    want = json.load(fh)
            except (OSError, ValueError) as err:
                print("FAIL %s: %s" % (name, err))
                failed += 1
                continue
            if got == want:
                passed += 1
            else:
                keys = sorted(k for k in set(got) | set(want) if got.get(k) != want.get(k))
                print("FAIL %s: differs in %s" % (name, ", ".join(keys)))
                failed += 1
        if os.path.isdir(EXP_DIR):
            for name in sorted(os.listdir(EXP_DIR)):
                if name.endswith(".json") and name not in names:
                    print("FAIL %s: no log for this expected file" % name)
                    failed += 1
        print("%d passed, %d failed" % (passed, failed))
        return 1 if failed else 0
    if not a.files:
        ap.error("give FILE..., --write or --check")
    for p in a.files:
        print(json.dumps(summarise(p), sort_keys=True))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
