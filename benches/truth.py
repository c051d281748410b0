#!/usr/bin/env python3
"""Truth benchmark (issue 12, no peer: the goal is absolute): reading a 24 h 10 Hz truth and
aligning it to a 24 h 1 Hz log, in wasm under Node (benches/truth.mjs, pkg/ as the page loads it)
and natively (benches/truth.rs), for the truth as NMEA (GGA+RMC, as `gpsnoise simulate --drive
--truth-out` writes it) and as an RTKLIB .pos of the same epochs (GPST, sdn/sde/sdu; written here
from the NMEA truth). Goals: in wasm, reading plus alignment under 1 s, the alignment alone under
200 ms.

    python3 benches/truth.py [--quick] [--json]   (after scripts/build.sh)

The drive is seeded, so its files are made once and kept in bench-out/. Both sides must match the
same number of log epochs for both truths. Prints a Markdown table; with --json one JSON line for
benches/run.py. --quick uses a 1 h drive, one run each.
"""
import datetime
import os
import subprocess

import common

HOURS, RATE_HZ, TRUTH_HZ = 24, 1, 10
# GPS - UTC on the simulated drive's dates (2012-02-29 to 2012-03-02; 16 s from 2012-07-01).
GPS_MINUS_UTC_S = 15


def make_drive(hours):
    """The drive's rover log and its NMEA truth (made once: seeded), and the truth as .pos."""
    stem = os.path.join(common.OUT, f"drive_{hours:g}h")
    log, nmea, pos = f"{stem}_{RATE_HZ}hz.nmea", f"{stem}_truth_{TRUTH_HZ}hz.nmea", f"{stem}_truth_{TRUTH_HZ}hz.pos"
    if not all(os.path.exists(p) for p in (log, nmea, pos)):
        subprocess.run([common.CLI, "simulate", "--drive", "--hours", str(hours), "--rate", str(RATE_HZ),
                        "--truth-rate", str(TRUTH_HZ), "--seed", "1", "--out", log, "--truth-out", nmea], check=True)
        write_pos(nmea, pos)
    return log, nmea, pos


def write_pos(nmea, pos):
    """The NMEA truth's GGA positions as an RTKLIB .pos in GPST, dated by each epoch's RMC."""
    header = ("%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)   sdu(m)"
              "  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio\n")
    gga = None
    with open(nmea, encoding="ascii") as f, open(pos, "w", encoding="ascii") as out:
        out.write(header)
        for line in f:
            fields = line.split("*")[0].split(",")
            if fields[0].endswith("GGA"):
                t, lat, ns, lon, ew = fields[1:6]
                deg = lambda v, d, neg: (int(v[:d]) + float(v[d:]) / 60) * (-1 if neg else 1)
                gga = (t, deg(lat, 2, ns == "S"), deg(lon, 3, ew == "W"), float(fields[9]) + float(fields[11]), fields[6])
            elif fields[0].endswith("RMC") and gga and gga[0] == fields[1]:
                d, t = fields[9], gga[0]
                utc = datetime.datetime(2000 + int(d[4:]), int(d[2:4]), int(d[:2])) + datetime.timedelta(
                    hours=int(t[:2]), minutes=int(t[2:4]), seconds=float(t[4:]))
                assert utc < datetime.datetime(2012, 7, 1), "GPS_MINUS_UTC_S holds before 2012-07-01 only"
                g = utc + datetime.timedelta(seconds=GPS_MINUS_UTC_S)
                q = {"4": 1, "5": 2, "2": 4, "1": 5}.get(gga[4], 5)
                out.write(f"{g:%Y/%m/%d %H:%M:%S}.{g.microsecond // 1000:03d} {gga[1]:14.9f} {gga[2]:14.9f} {gga[3]:10.4f}"
                          f" {q:3d} {10:3d} {0.01:8.4f} {0.01:8.4f} {0.02:8.4f} {0:8.4f} {0:8.4f} {0:8.4f} {0:6.2f} {0:6.1f}\n")
                gga = None


def main():
    a = common.arguments(__doc__)
    hours = 1 if a.quick else HOURS
    runs = 1 if a.quick else 5
    log, nmea, pos = make_drive(hours)
    native = common.native("truth", log, runs, nmea, pos)
    wasm = common.wasm("truth", log, runs, nmea, pos)
    rows, lines = [], []
    for name, n, w in zip(("NMEA GGA+RMC", "RTKLIB .pos"), native["truths"], wasm["truths"]):
        assert n["matched"] == w["matched"] == native["truths"][0]["matched"] > 0, (n, w)
        assert n["truth_epochs"] == w["truth_epochs"], (n, w)
        mb = n["bytes"] / 1e6
        label = f"truth: {hours:g} h at {TRUTH_HZ} Hz, {name}, {mb:.0f} MB"
        rows += [common.row(f"{label}: read", None, None, w["read_s"], n["read_s"]),
                 common.row(f"{label}: align to {hours:g} h at {RATE_HZ} Hz", None, None, w["align_s"], n["align_s"]),
                 common.row(f"{label}: read + align", None, None, w["read_s"] + w["align_s"], n["read_s"] + n["align_s"])]
        lines.append(f"| {name} ({mb:.0f} MB, {n['truth_epochs']:,} epochs) | {w['read_s'] * 1e3:.0f} ms | "
                     f"{w['align_s'] * 1e3:.0f} ms | {(w['read_s'] + w['align_s']) * 1e3:.0f} ms | "
                     f"{n['read_s'] * 1e3:.0f} ms | {n['align_s'] * 1e3:.0f} ms | {n['matched']:,} |")
    machine = common.machine()
    if a.json:
        common.emit("truth", rows, machine, native=native, wasm=wasm)
        return 0
    print(f"Log: {hours:g} h at {RATE_HZ} Hz ({native['log_fixed_epochs']:,} fixed epochs); median of {runs} runs. {machine}.\n")
    print("| truth | wasm read | wasm align | wasm read + align | native read | native align | matched |")
    print("|---|---|---|---|---|---|---|")
    print("\n".join(lines))
    print(f"\nwasm align = truth.summarize(log) − summarize(log) (an upper bound: it also holds the error "
          f"statistics); summarize(log) alone {wasm['log_summary_s'] * 1e3:.0f} ms in wasm, reading the log "
          f"natively {native['log_read_s'] * 1e3:.0f} ms. Goals (wasm): read + align < 1 s, align < 200 ms.")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
