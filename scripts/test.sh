#!/usr/bin/env bash
# One command from a fresh machine to every test: installs what is missing, builds, then runs
#   1. native cargo test (unit tests; golden tests on real logs against the independent
#      reference; simulator checks against Monte Carlo bounds)
#   2. the reference scripts' --check (tests/reference/: the golden files are what the independent
#      references compute)
#   3. wasm-bindgen-test in headless Node (the same golden logs, through the core and the binding)
#   4. the browser end-to-end test (Debian's Chromium via playwright-core, node --test), offline
#      use through the service worker among it; then pkg/ as an npm package (npm pack, installed
#      offline into an empty project, run under Node; its types checked by tsc)
#   5. the robustness check on ../shared/data/nmea (skipped, saying so, when absent)
#   6. the benchmarks' quick mode (benches/run.py --quick: small inputs, one round; it proves that
#      every benchmark still runs against its peer, and measures nothing)
set -uo pipefail
source "$(dirname "$0")/env.sh"
cd "$ROOT"
set -e
bash scripts/setup.sh test
bash scripts/build.sh
set +e
status=0
run() { say "$*"; "$@" || { echo "FAILED: $*" >&2; status=1; }; }
run cargo test --release --locked
run python3 tests/reference/summary_ref.py --check
run python3 tests/reference/spectra_ref.py --check
run python3 tests/reference/fit_ref.py --check
run python3 tests/reference/kalman_ref.py --check
run python3 tests/reference/ml_ref.py --check
run python3 tests/reference/series_ref.py --check
run python3 tests/reference/truth_ref.py --drive
run python3 tests/reference/filter_truth_ref.py --check
run python3 tests/reference/compare_ref.py --check
run python3 tests/reference/truth_span_ref.py --check
run python3 tests/reference/ensemble_ref.py --check
run cargo test --release --locked --target wasm32-unknown-unknown --test wasm --test wasm_spectra --test wasm_fit --test wasm_kalman --test wasm_errors --test wasm_truth
run node --test tests/e2e/
run node --test tests/npm/
run python3 scripts/check-shared.py
run python3 benches/run.py --quick --no-build
if [ $status -eq 0 ]; then say "all test layers passed"; else say "some test layer FAILED"; fi
exit $status
