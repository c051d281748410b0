#!/usr/bin/env python3
"""Identification of the real static logs in ../shared/data/nmea/static (issue 4, item 7).

Runs `gpsnoise analyze --json` on each SIM33 roof session (and the other static logs) and
prints a Markdown table: record, runs between gaps, segment length, the fitted first-order
sigma and beta with standard errors, the warnings, and what the planners say the record can
support (the Cramer-Rao bound of sd(beta)/beta for this record, and the record a 10 % beta and
the paper's eps_b = 0.01, eps_r = 0.2 would need). The logs are not committed (no licence), so
this is a check a developer runs; it says so and exits 0 when ../shared is absent.

    cargo build --release && python3 scripts/static-results.py [--psd-nperseg N]
"""
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STATIC = os.path.join(ROOT, "..", "shared", "data", "nmea", "static")
BIN = os.path.join(ROOT, "target", "release", "gpsnoise")


# The warning codes (src/codes.rs) the table shows, by the kind it names.
KINDS = {
    "beta_at_lower_bound": "bound",
    "beta_at_upper_bound": "bound",
    "plateau_not_seen": "plateau not seen",
    "model_explains_little": "slow part not described",
    "beta_not_determined": "β undetermined",
    "too_few_bins": "too few bins",
    "poor_chi2": "poor χ²",
    "position_held": "position held",
    "record_too_short": "1/β > record/10",
}


def run(args):
    return json.loads(subprocess.run([BIN] + args, check=True, capture_output=True, text=True).stdout)


def hours(s):
    return f"{s / 3600:.1f} h" if s >= 3600 else f"{s / 60:.0f} min"


def main():
    if not os.path.isdir(STATIC):
        print(f"SKIPPED: {STATIC} is absent (the SIM33 logs are not committed: no licence)")
        return 0
    extra = sys.argv[1:]
    files = sorted(f for f in os.listdir(STATIC) if not f.startswith("."))
    print("| log | record (fixed) | runs / longest | segment | axis | σ (m) | β (1/s) | CR sd(β̂)/β | 10 % β needs | PSD plan T_r | warnings |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name in files:
        a = run(["analyze", os.path.join(STATIC, name), "--json"] + extra)
        s = a["summary"]
        for axis in ("north", "east", "up"):
            f = a["fits"].get(axis)
            if f is None:
                err = a["errors"].get(axis, "no data")
                print(f"| {name} | | | | {axis} | – | – | – | – | – | {err} |")
                continue
            sp = f["spectrum"]
            g = f.get("gm1")
            longest = s["gaps"]["longest_s"]
            rec = f"{hours(f['record_s'])} ({s['fixed_epochs']})"
            runs = f"{sp['n_runs']}"
            seg = f"{sp['nperseg'] * a['dt_s']:.0f} s × {sp['n_segments']}"
            if g:
                beta = g["beta_per_s"]
                need = run(["plan", "--model", "gm1", "--beta", str(beta), "--beta-accuracy", "0.1", "--json"])["record_s"]
                tr = run(["plan", "--model", "gm1", "--beta", str(beta), "--eps-b", "0.01", "--eps-r", "0.2", "--json"])["record_s"]
                bound = f.get("beta_rel_sd_bound")
                fmt = lambda v: "–" if v is None else f"{v:.2g}"
                sig = f"{g['sigma_m']:.3g} ± {fmt(g['sigma_m_se'])}"
                bet = f"{beta:.3g} ± {fmt(g['beta_per_s_se'])}"
                cr = f"{100 * bound:.0f} %" if bound is not None else "–"
                needs, trs = hours(need), hours(tr)
            else:
                sig = bet = cr = needs = trs = "–"
            kinds = sorted({KINDS[w["code"]] for w in f["warnings"] if w["code"] in KINDS})
            print(f"| {name} | {rec} | {runs} | {seg} | {axis} | {sig} | {bet} | {cr} | {needs} | {trs} | {', '.join(kinds) or 'none'} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
