#!/usr/bin/env python3
"""Every benchmark against its peer, in interleaved rounds, as one table.

    .venv/bin/python benches/run.py [--rounds N] [--quick] [--only NAME,...] [--no-build]

Builds what the benchmarks use (scripts/build.sh: the CLI, pkg/ and site/, unless --no-build;
the cargo benches of benches/*.rs), then runs N rounds (default 3). Each round runs every
benchmark once, in the order read, psd, analyze, kalman, batch, truth, ml, page, so that a slow spell of the shared
machine falls on all of them alike. A driver (benches/<name>.py --json) times its peer, the wasm
side and the native side on the same data (seeded, so the same in every round) and prints one
JSON line (truth has no peer: its goals are absolute); the page benchmark (benches/page.mjs, no peer) times the page in Chromium on the
reading benchmark's log. The table gives, per benchmark, the peer's, the wasm and the native
time (each the median of the driver's runs within a round) as the median over the rounds with
the spread (min-max), the speed-ups wasm vs peer and native vs peer (peer time / our time
for the same work, computed per round), and beside them issue 14's goal for the wasm side
(GOALS) and whether the median meets it.

--quick runs small inputs once each (one round unless --rounds is given): it proves that every
benchmark and the runner work, in 10–25 s once built; its numbers measure nothing.
Writes every round's JSON lines to bench-out/run.json.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

import common

DRIVERS = ["read", "psd", "analyze", "kalman", "batch", "truth"]
ALL = DRIVERS + ["ml", "page"]
CARGO_BENCHES = ["read", "psd", "kalman", "ml", "truth"]  # benches/*.rs, the native sides
# Issue 14's goals for the wasm side: at least the speed-up X over the peer (median of the
# rounds), or for the benchmarks without a peer at most T seconds.
GOALS = {"read": ("speedup", 60), "psd": ("speedup", 4), "analyze": ("speedup", 40), "kalman": ("speedup", 300),
         "ml": ("seconds", 4), "page": ("seconds", 1)}
ML_HOURS = {False: (24, 3), True: (1, 1)}      # --quick: (hours of the ML records, repeats)
PAGE_LOG = {False: (1, 5), True: (0.1, 1)}     # --quick: (hours of the 20 Hz log, runs)


def say(msg):
    print(f"== {msg}", file=sys.stderr, flush=True)


def build(everything):
    if everything:
        say("bash scripts/build.sh (CLI, pkg/, site/)")
        subprocess.run(["bash", "scripts/build.sh"], check=True, cwd=common.ROOT)
    say("cargo bench --no-run (benches/*.rs)")
    benches = [a for name in CARGO_BENCHES for a in ("--bench", name)]
    subprocess.run(["cargo", "bench", "--quiet", "--locked", "--no-run", *benches], check=True, cwd=common.ROOT)


def run_driver(name, quick):
    """One round of benches/NAME.py: its JSON line."""
    cmd = [sys.executable, os.path.join("benches", name + ".py"), "--json"] + (["--quick"] if quick else [])
    out = subprocess.run(cmd, check=True, stdout=subprocess.PIPE, text=True, cwd=common.ROOT).stdout
    return json.loads(out.strip().splitlines()[-1])


def run_page(quick):
    hours, runs = PAGE_LOG[quick]
    path = os.path.join(common.OUT, f"sim_{hours:g}h_20hz.nmea")
    common.simulate(path, hours, 20)
    r = json.loads(common.sh("node", "benches/page.mjs", path, runs))
    name = f"page: a {os.path.getsize(path) / 1e6:.1f} MB log to the results shown (Chromium)"
    return {"benchmark": "page", "rows": [common.row(name, None, None, r["median_s"], None)], "details": r}


def run_ml(quick):
    """benches/ml.rs (native) writes its gap-riddled 1 Hz records and times ml::fit_ml on them;
    benches/ml.mjs times the wasm fitMl on the same files (no peer). Both must have fitted the
    same samples and selected the same model."""
    hours, repeats = ML_HOURS[quick]
    n = common.native("ml", repeats, hours, common.OUT)
    names = [k for k in n if isinstance(n[k], dict)]
    w = common.wasm("ml", *[os.path.join(common.OUT, f"ml_{k}.f64") for k in names], "--repeats", repeats)
    rows = []
    for k in names:
        assert (w[k]["n_used"], w[k]["n_gaps"], w[k]["selected"]) == (n[k]["n_used"], n[k]["n_gaps"], n[k]["selected"]), f"ml {k}: the sides differ"
        rows.append(common.row(f"ml: fit_ml, all four models, {hours:g} h at 1 Hz, {k} ({n[k]['n_gaps']} gaps)", None, None, w[k]["median_s"], n[k]["median_s"]))
    return {"benchmark": "ml", "rows": rows, "details": {"native": n, "wasm": w}}


def spread(values, unit):
    """'median (min–max)' of VALUES in the unit UNIT(median) gives as (scale, suffix); just the
    value for one round, '—' for none."""
    values = [v for v in values if v is not None]
    if not values:
        return "—"
    med = statistics.median(values)
    scale, suffix = unit(med)
    text = f"{med * scale:.3g}{suffix}"
    return text if len(values) == 1 else f"{text} ({min(values) * scale:.3g}–{max(values) * scale:.3g})"


def seconds(v):
    return (1, " s") if v >= 1 else (1e3, " ms")


def times(_):
    return (1, "×")


def goal(benchmark, wasm_s, speedups):
    """The goal cell and whether the wasm side's median meets it ('—' without a goal)."""
    kind, target = GOALS.get(benchmark, (None, None))
    values = [v for v in (speedups if kind == "speedup" else wasm_s) if v is not None]
    if kind is None or not values:
        return ["—", "—"]
    med = statistics.median(values)
    if kind == "speedup":
        return [f"≥ {target}×", "yes" if med >= target else "no"]
    return [f"≤ {target} s", "yes" if med <= target else "no"]


def table(rounds):
    """The Markdown table: one line per row of a benchmark, over the rounds."""
    lines = ["| benchmark | peer | peer time | wasm time | native time | wasm vs peer | native vs peer | goal (wasm) | met |",
             "|---|---|---|---|---|---|---|---|---|"]
    for i, first in enumerate(rounds[0]):
        for j, row in enumerate(first["rows"]):
            rs = [rnd[i]["rows"][j] for rnd in rounds]
            assert all(r["name"] == row["name"] for r in rs), "a benchmark changed its rows between rounds"

            def speedup(side):
                return [r["peer_s"] / r["peer_share"] / r[side] if r["peer_s"] and r[side] else None for r in rs]
            cells = [row["name"], row["peer"] or "—"] + \
                [spread([r[k] for r in rs], seconds) for k in ("peer_s", "wasm_s", "native_s")] + \
                [spread(speedup("wasm_s"), times), spread(speedup("native_s"), times)] + \
                goal(first["benchmark"], [r["wasm_s"] for r in rs], speedup("wasm_s"))
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, help="interleaved rounds (default 3; 1 with --quick)")
    ap.add_argument("--quick", action="store_true", help="small inputs, one round: proves it works, measures nothing")
    ap.add_argument("--only", help=f"comma-separated subset of {','.join(ALL)}")
    ap.add_argument("--no-build", action="store_true", help="skip scripts/build.sh: the CLI, pkg/ and site/ are built")
    a = ap.parse_args()
    rounds_n = a.rounds or (1 if a.quick else 3)
    names = a.only.split(",") if a.only else ALL
    unknown = set(names) - set(ALL)
    if unknown or rounds_n < 1:
        ap.error(f"unknown benchmark {', '.join(sorted(unknown))}" if unknown else "--rounds must be at least 1")
    os.makedirs(common.OUT, exist_ok=True)
    build(not a.no_build)
    t0 = time.perf_counter()
    rounds = []
    for k in range(rounds_n):
        results = []
        for name in names:
            say(f"round {k + 1}/{rounds_n}: {name} ({time.perf_counter() - t0:.0f} s so far)")
            results.append(run_page(a.quick) if name == "page" else run_ml(a.quick) if name == "ml" else run_driver(name, a.quick))
        rounds.append(results)
    with open(os.path.join(common.OUT, "run.json"), "w") as fh:
        json.dump({"quick": a.quick, "rounds": rounds}, fh, indent=1)
    print(f"{rounds_n} round{'s' if rounds_n > 1 else ''}"
          f"{' of the QUICK mode (small inputs: not a measurement)' if a.quick else ''}, "
          f"{time.perf_counter() - t0:.0f} s; {common.machine()}.\n")
    print(table(rounds))
    print("\nTimes: median over the rounds of each round's median, (min–max) over the rounds; "
          "speed-ups: peer time ÷ our time for the same work, per round; met: whether the median "
          "meets issue 14's goal for the wasm side.")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
