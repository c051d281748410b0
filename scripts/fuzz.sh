#!/usr/bin/env bash
# Fuzzes every target of fuzz/ (docs/fuzzing.md) for SECONDS each (default 60), one after the
# other, in one process each (the machine is shared), rss capped at 2 GB:
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]
# Needs the nightly toolchain and cargo-fuzz (`cargo install cargo-fuzz`); setup.sh does not
# install them, as CI does not fuzz (it replays the corpora: tests/fuzz_replay.rs). New inputs
# that reach new code go to fuzz/corpus/<target>/; a crash is written to fuzz/artifacts/<target>/
# and stops that target: minimise it (`cargo +nightly fuzz tmin TARGET FILE`), copy it to
# tests/data/fuzz/, add a named test to tests/fuzz_regressions.rs, fix. Logs whose licence does
# not allow copying them into the corpus are read as extra seeds from ../shared when present
# (GPSNOISE_SHARED overrides the path, as for scripts/check-shared.py).
# Each target's last libFuzzer status line (executions, coverage) is printed at the end.
set -uo pipefail
source "$(dirname "$0")/env.sh"
cd "$ROOT/fuzz"
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(read series kalman options)
shared="${GPSNOISE_SHARED:-$ROOT/../shared/data/nmea}"
cargo +nightly fuzz build || exit 1
mkdir -p "$ROOT/fuzz/logs"
status=0
for t in "${targets[@]}"; do
  seeds=()
  if [ "$t" = read ] && [ -d "$shared" ]; then
    seeds=("$shared/static" "$shared/moving" "$shared/robustness/gpsd")
  fi
  say "fuzz $t for $seconds s"
  cargo +nightly fuzz run "$t" "corpus/$t" "${seeds[@]}" -- \
    -max_total_time="$seconds" -rss_limit_mb=2048 -max_len=16384 -timeout=20 -print_final_stats=1 \
    > "logs/$t.log" 2>&1 || { echo "FAILED: $t (fuzz/logs/$t.log, fuzz/artifacts/$t/)" >&2; status=1; }
  grep -E '^#[0-9]+' "logs/$t.log" | tail -1
  grep -E '^stat::(number_of_executed_units|peak_rss_mb)' "logs/$t.log"
done
exit $status
