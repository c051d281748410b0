#!/usr/bin/env python3
"""Robustness check on every real log in ../shared/data/nmea (not committed: some have no
licence or a GPL one).

For each log: `gpsnoise summary --json` must exit 0 (usable) or 2 (nothing usable), never panic
or die on a signal, and its counts and statistics must agree with the independent reference
(tests/reference/summary_ref.py: pynmea2 + pyproj + numpy). The receiver-measured facts in
MANIFEST.tsv are printed beside ours for the reader; they were counted with other definitions
(see tests/data/README.md), so they are shown, not asserted.

Says clearly, and exits 0, when ../shared is absent (GPSNOISE_SHARED overrides the path).
"""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests", "reference"))
import summary_ref  # noqa: E402

SHARED = os.environ.get("GPSNOISE_SHARED", os.path.join(ROOT, "..", "shared", "data", "nmea"))
CLI = os.path.join(ROOT, "target", "release", "gpsnoise")
EXACT_MAPS = ("sentences", "rejected", "not_used")


def close(key, want, got):
    if key.endswith("_deg"):
        return abs(want - got) <= 1e-10
    return abs(want - got) <= max(1e-6, 1e-9 * abs(want))


def compare(path, want, got, out):
    if isinstance(want, dict):
        if not isinstance(got, dict):
            out.append(f"{path}: want object, got {got!r}")
            return
        key = path.rsplit(".", 1)[-1]
        if key in EXACT_MAPS and sorted(want) != sorted(got):
            out.append(f"{path}: keys {sorted(want)} != {sorted(got)}")
        for k, v in want.items():
            if path == "" and k == "file":
                continue
            p = f"{path}.{k}" if path else k
            if k not in got:
                out.append(f"{p}: missing")
            else:
                compare(p, v, got[k], out)
    elif isinstance(want, bool) or want is None or isinstance(want, str):
        if want != got:
            out.append(f"{path}: want {want!r}, got {got!r}")
    elif isinstance(want, (int, float)):
        if not isinstance(got, (int, float)) or isinstance(got, bool) or not close(path.rsplit(".", 1)[-1], want, got):
            out.append(f"{path}: want {want!r}, got {got!r}")


def manifest():
    rows = {}
    try:
        with open(os.path.join(SHARED, "MANIFEST.tsv")) as f:
            head = f.readline().rstrip("\n").split("\t")
            for line in f:
                r = dict(zip(head, line.rstrip("\n").split("\t")))
                rows[r["file"]] = r
    except OSError:
        pass
    return rows


def main():
    if not os.path.isdir(SHARED):
        print(f"SKIPPED: robustness check not run: {SHARED} is absent (it holds real logs that are not in the repo)")
        return 0
    if not os.access(CLI, os.X_OK):
        print(f"FAILED: {CLI} missing: run scripts/build.sh first")
        return 1
    man = manifest()
    files = sorted(
        os.path.relpath(os.path.join(d, f), SHARED)
        for d, _, fs in os.walk(SHARED)
        for f in fs
        if f.endswith((".log", ".txt", ".nmea", ".gga")) and "licences" not in d
    )
    passed = failed = 0
    print(f"{'file':58} {'exit':>4} {'lines':>7} {'epochs':>7} {'fixed':>7} {'manifest':>8} {'badcs':>6}  agreement")
    for rel in files:
        path = os.path.join(SHARED, rel)
        p = subprocess.run([CLI, "summary", path, "--json"], capture_output=True)
        problems = []
        if p.returncode not in (0, 2):
            problems.append(f"exit {p.returncode} (panic or signal): {p.stderr.decode(errors='replace')[-300:]}")
            got = {}
        else:
            try:
                got = json.loads(p.stdout)
            except ValueError as e:
                problems.append(f"output is not JSON: {e}")
                got = {}
            usable = got.get("fixed_epochs", 0) > 0
            if (p.returncode == 0) != usable:
                problems.append(f"exit {p.returncode} but fixed_epochs {got.get('fixed_epochs')}")
            if p.returncode == 2 and len(p.stderr.decode(errors="replace").strip().splitlines()) != 1:
                problems.append("exit 2 without exactly one line on stderr")
        if got:
            compare("", summary_ref.summarise(path), got, problems)
        m = man.get(rel, {})
        print(
            f"{rel[:58]:58} {p.returncode:>4} {got.get('lines', '-'):>7} {got.get('epochs', '-'):>7} "
            f"{got.get('fixed_epochs', '-'):>7} {m.get('fixed_epochs', '-'):>8} "
            f"{got.get('rejected', {}).get('bad_checksum', 0):>6}  {'ok' if not problems else 'DIFFERS'}"
        )
        for pr in problems[:8]:
            print(f"    {pr}")
        if problems:
            failed += 1
        else:
            passed += 1
    print(f"robustness: {passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
