"""What the benchmark drivers (benches/<name>.py) share: paths, the native and wasm sides, the
machine line, the command-line flags and the one JSON line each prints for benches/run.py.

Every driver times the same work three ways on the same data in the same run: its peer (pynmea2,
scipy.signal.welch, the Python pipeline, FilterPy) in Python, the wasm side
(`node benches/<name>.mjs`, pkg/ as the page loads it) and the native side
(`cargo bench --bench <name>` or the CLI); each side prints one JSON line that the driver reads.
"""
import argparse
import json
import os
import platform
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "bench-out")
CLI = os.path.join(ROOT, "target", "release", "gpsnoise")


def sh(*args):
    """Runs a command from the repository root and returns its standard output (bytes)."""
    return subprocess.run([str(a) for a in args], check=True, capture_output=True, cwd=ROOT).stdout


def cargo_bench(bench, *args):
    """Runs `cargo bench --bench BENCH -- ARGS` (benches/BENCH.rs); returns its standard output."""
    return sh("cargo", "bench", "--quiet", "--locked", "--bench", bench, "--", *args)


def native(bench, *args):
    """The native side: benches/BENCH.rs run with ARGS, which prints one JSON line."""
    return json.loads(cargo_bench(bench, *args))


def wasm(bench, *args):
    """The wasm side: `node benches/BENCH.mjs ARGS` (pkg/ as the page loads it), one JSON line."""
    return json.loads(sh("node", os.path.join("benches", bench + ".mjs"), *args))


def simulate(path, hours, rate_hz):
    """Writes `gpsnoise simulate --hours H --rate R --seed 1` (GGA+RMC) to PATH."""
    with open(path, "wb") as f:
        subprocess.run([CLI, "simulate", "--hours", str(hours), "--rate", str(rate_hz), "--seed", "1"],
                       check=True, stdout=f)


def machine(*versions):
    """One line naming the machine and the versions that the timings depend on."""
    node = sh("node", "--version").decode().strip()
    return ", ".join([f"{platform.machine()}", f"{os.cpu_count()} cores",
                      f"{platform.python_implementation()} {platform.python_version()}",
                      *versions, f"node {node}"])


def arguments(doc, positional=()):
    """The drivers' command line: POSITIONAL (name, default, help) integers, --quick and --json."""
    ap = argparse.ArgumentParser(description=doc.split("\n")[0])
    for name, default, text in positional:
        ap.add_argument(name, type=int, nargs="?", default=default, help=f"{text} (default {default})")
    ap.add_argument("--quick", action="store_true",
                    help="small inputs and few runs: proves that the benchmark works, measures nothing")
    ap.add_argument("--json", action="store_true",
                    help="print one JSON line for benches/run.py instead of the Markdown table")
    a = ap.parse_args()
    os.makedirs(OUT, exist_ok=True)
    return a


def row(name, peer, peer_s, wasm_s, native_s, peer_share=1.0):
    """One line of the runner's table: median times of one round. PEER_SHARE is the part of the
    work the peer did (FilterPy runs fewer steps): the ratios compare time per unit of work."""
    return {"name": name, "peer": peer, "peer_s": peer_s, "wasm_s": wasm_s, "native_s": native_s,
            "peer_share": peer_share}


def emit(benchmark, rows, machine_line, **details):
    """The one JSON line for benches/run.py: the rows, the machine and what else was measured."""
    print(json.dumps({"benchmark": benchmark, "rows": rows, "machine": machine_line, "details": details}))
    sys.stdout.flush()
